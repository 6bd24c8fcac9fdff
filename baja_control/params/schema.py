"""Typed, frozen parameter objects with unit, range and source per field.

A parameter class is a frozen dataclass that inherits :class:`Params` and
declares every field with :func:`param` (a leaf value) or :func:`group`
(a nested parameter class)::

    @dataclass(frozen=True)
    class SpringParams(Params):
        piston_diameter_m: float = param(0.0449, unit="m", lo=0.01, hi=0.2,
                                         source="seed Ch. 4.2.3.2")

Construction validates every field (type, range, choices, length), so an
object that exists is valid. :meth:`Params.from_mapping` builds one from a
nested mapping (as parsed from YAML) and rejects unknown keys; every error
names the origin, the dotted key, the value and what was expected.

Types are strict in the same way ROS 2 parameters are: an ``int`` is not
accepted for a ``float`` field (write ``1.0``), and ``bool`` is never a number.
This keeps a file that works offline working as a ``--params-file``.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Self, TypeVar

from baja_control.errors import ConfigError, ConfigTypeError, brief


@dataclass(frozen=True)
class ParamSpec:
    """What a leaf parameter means: unit, allowed values and where it comes from.

    ``unit`` is an SI unit string ("m", "N/m", "1" for dimensionless);
    ``source`` cites the seed (section, table, equation) or states the
    assumption made where the seed gives nothing.
    """

    unit: str
    source: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple[Any, ...] | None = None
    length: int | None = None
    description: str = ""

    def expectation(self, type_name: str) -> str:
        """Human-readable statement of what a valid value looks like."""
        parts = [type_name]
        if self.length is not None:
            parts.append(f"of length {self.length}")
        if self.lo is not None and self.hi is not None:
            parts.append(f"with {self.lo} <= value <= {self.hi}")
        elif self.lo is not None:
            parts.append(f"with value >= {self.lo}")
        elif self.hi is not None:
            parts.append(f"with value <= {self.hi}")
        if self.choices is not None:
            parts.append(f"one of {list(self.choices)}")
        if self.unit and self.unit != "1":
            parts.append(f"[{self.unit}]")
        return " ".join(parts)


def param(
    default: Any,
    *,
    unit: str,
    source: str,
    lo: float | None = None,
    hi: float | None = None,
    choices: tuple[Any, ...] | None = None,
    length: int | None = None,
    description: str = "",
) -> Any:
    """Declare a leaf parameter field (see :class:`ParamSpec`)."""
    if isinstance(default, list):
        default = tuple(default)
    spec = ParamSpec(unit, source, lo, hi, choices, length, description)
    return field(default=default, metadata={"baja": spec})


def group(cls: type[Params]) -> Any:
    """Declare a nested parameter group whose defaults are ``cls()``."""
    return field(default_factory=cls, metadata={"baja_group": cls})


@dataclass(frozen=True)
class LeafInfo:
    """One flattened leaf parameter: dotted name, Python type, spec, default."""

    name: str
    type: Any
    spec: ParamSpec
    default: Any


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is tuple:
        (inner, *_rest) = typing.get_args(tp)
        return f"list of {inner.__name__}"
    return getattr(tp, "__name__", str(tp))


def _check_scalar(tp: type, value: Any, where: str, spec: ParamSpec, tname: str) -> Any:
    ok: bool
    if tp is float:
        ok = isinstance(value, float)
    elif tp is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif tp is bool:
        ok = isinstance(value, bool)
    elif tp is str:
        ok = isinstance(value, str)
    else:  # pragma: no cover - schema author error
        raise ConfigTypeError(f"{where}: unsupported parameter type {tp!r}")
    if not ok:
        hint = (
            " (write 1.0, not 1: ROS 2 parameters are typed)"
            if tp is float and isinstance(value, int) and not isinstance(value, bool)
            else ""
        )
        raise ConfigTypeError(
            f"{where}: value {brief(value)} has type {type(value).__name__}; expected {spec.expectation(tname)}{hint}"
        )
    if tp is float and not math.isfinite(value):
        raise ConfigError(f"{where}: value {brief(value)} is not finite; expected {spec.expectation(tname)}")
    if tp in (float, int):
        if (spec.lo is not None and value < spec.lo) or (spec.hi is not None and value > spec.hi):
            raise ConfigError(f"{where}: value {brief(value)} is out of range; expected {spec.expectation(tname)}")
    if spec.choices is not None and value not in spec.choices:
        raise ConfigError(f"{where}: value {brief(value)} is not allowed; expected {spec.expectation(tname)}")
    return value


def _indexed(where: str, index: int) -> str:
    """``"... key 'a'"`` -> ``"... key 'a[2]'"`` (the key stays one quoted name)."""
    return f"{where[:-1]}[{index}]'" if where.endswith("'") else f"{where}[{index}]"


def check_leaf(tp: Any, value: Any, where: str, spec: ParamSpec) -> Any:
    """Validate ``value`` against type ``tp`` and ``spec``; return it normalised.

    Lists become tuples. Raises :class:`ConfigError` / :class:`ConfigTypeError`
    whose message starts with ``where`` (origin and key).
    """
    tname = _type_name(tp)
    if typing.get_origin(tp) is tuple:
        inner = typing.get_args(tp)[0]
        if not isinstance(value, (list, tuple)):
            raise ConfigTypeError(
                f"{where}: value {brief(value)} has type {type(value).__name__}; expected {spec.expectation(tname)}"
            )
        if spec.length is not None and len(value) != spec.length:
            raise ConfigError(
                f"{where}: value {brief(list(value))} has length {len(value)}; expected {spec.expectation(tname)}"
            )
        return tuple(_check_scalar(inner, v, _indexed(where, i), spec, tname) for i, v in enumerate(value))
    return _check_scalar(tp, value, where, spec, tname)


P_ = TypeVar("P_", bound="Params")


class Params:
    """Mixin for frozen parameter dataclasses: validation, building, flattening."""

    _hints_cache: ClassVar[dict[type, dict[str, Any]]] = {}

    @classmethod
    def _hints(cls) -> dict[str, Any]:
        hints = Params._hints_cache.get(cls)
        if hints is None:
            hints = typing.get_type_hints(cls)
            Params._hints_cache[cls] = hints
        return hints

    def __post_init__(self) -> None:
        hints = self._hints()
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            where = f"{type(self).__name__}: key '{f.name}'"
            if "baja_group" in f.metadata:
                gcls = f.metadata["baja_group"]
                if not isinstance(value, gcls):
                    raise ConfigTypeError(f"{where}: value {brief(value)} is not a {gcls.__name__}")
                continue
            spec = f.metadata.get("baja")
            if spec is None:
                raise ConfigTypeError(f"{where}: field declared without param()/group()")
            object.__setattr__(self, f.name, check_leaf(hints[f.name], value, where, spec))
        self.validate()

    def validate(self) -> None:
        """Cross-field checks; override and raise :class:`ConfigError`."""

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any] | None, origin: str = "<mapping>", prefix: str = "") -> Self:
        """Build from a nested mapping; missing keys take their defaults.

        Dotted keys (``"spring.preload_n"``) are accepted like nested ones, as
        ROS 2 accepts both in a parameters file.
        """
        mapping = _unflatten(mapping or {}, origin, prefix)
        hints = cls._hints()
        fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        unknown = sorted(set(mapping) - set(fields))
        if unknown:
            key = prefix + unknown[0]
            raise ConfigError(
                f"{origin}: unknown key '{key}' (value {brief(mapping[unknown[0]])}); "
                f"expected one of {sorted(prefix + k for k in fields)}"
            )
        kwargs: dict[str, Any] = {}
        for name, value in mapping.items():
            f = fields[name]
            where = f"{origin}: key '{prefix}{name}'"
            if "baja_group" in f.metadata:
                if not isinstance(value, Mapping):
                    raise ConfigTypeError(
                        f"{where}: value {brief(value)} is not a mapping; expected a group of parameters"
                    )
                kwargs[name] = f.metadata["baja_group"].from_mapping(value, origin, f"{prefix}{name}.")
            else:
                kwargs[name] = check_leaf(hints[name], value, where, f.metadata["baja"])
        try:
            return cls(**kwargs)
        except ConfigError as exc:
            # Cross-field validation: re-raise naming the origin and group.
            raise type(exc)(f"{origin}: {prefix or '(top level)'}: {exc}") from None

    def to_mapping(self) -> dict[str, Any]:
        """Nested plain-data mapping (lists for tuples), the inverse of from_mapping."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if isinstance(value, Params):
                out[f.name] = value.to_mapping()
            elif isinstance(value, tuple):
                out[f.name] = list(value)
            else:
                out[f.name] = value
        return out

    @classmethod
    def leaves(cls, prefix: str = "") -> Iterator[LeafInfo]:
        """Every leaf parameter with its dotted name (for ROS declarations, docs)."""
        hints = cls._hints()
        defaults = cls()
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            if "baja_group" in f.metadata:
                yield from f.metadata["baja_group"].leaves(f"{prefix}{f.name}.")
            else:
                yield LeafInfo(prefix + f.name, hints[f.name], f.metadata["baja"], getattr(defaults, f.name))

    def narrow(self, cls: type[P_]) -> P_:
        """This object's values of the fields of base class ``cls``, as a ``cls``.

        A node's parameter class extends its core's class with node-only groups
        (``graph``, ``scenario``, ...); this gives the core its own object.
        """
        names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        return cls.from_mapping({k: v for k, v in self.to_mapping().items() if k in names})

    def replace(self, **changes: Any) -> Self:
        """Copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]


def _unflatten(mapping: Mapping[str, Any], origin: str, prefix: str) -> dict[str, Any]:
    if not isinstance(mapping, Mapping):
        raise ConfigTypeError(
            f"{origin}: key '{prefix.rstrip('.') or '(top level)'}': value {brief(mapping)} is not a mapping"
        )
    out: dict[str, Any] = {}
    for key, value in mapping.items():
        if not isinstance(key, str):
            raise ConfigTypeError(f"{origin}: key {prefix}{brief(key)} is not a string")
        head, dot, rest = key.partition(".")
        if dot:
            sub = out.setdefault(head, {})
            if not isinstance(sub, dict):
                raise ConfigError(f"{origin}: key '{prefix}{head}' given both as a value and as a group")
            sub[rest] = value
        elif head in out and isinstance(out[head], dict) and isinstance(value, Mapping):
            out[head].update(value)
        else:
            out[head] = value
    return out
