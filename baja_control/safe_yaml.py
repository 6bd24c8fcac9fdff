"""The one YAML reader of the project: bounded in size, depth and alias expansion.

Every YAML file the tools read (parameter files, channel maps, bag metadata, run
records) goes through :func:`load_file` / :func:`load_text`. Before anything is built,
the event stream is scanned (an iterative pass, no recursion) and the document is
refused when it is larger than :class:`YamlLimits` allows:

- ``max_bytes``: the file size, checked before it is read;
- ``max_depth``: nesting of sequences and mappings (the composer recurses per level);
- ``max_nodes``: nodes after alias expansion. An alias repeats its anchor's whole
  subtree, so ten levels of ten aliases ("billion laughs") describe 10^10 nodes in a few
  hundred bytes; counting each alias as the size of its anchor bounds what any consumer
  that walks or copies the result can meet.

Scalars are resolved with a strict grammar that agrees with ROS 2's parameter parser:
decimal integers and floats in ASCII digits only (:mod:`baja_control.numbers`), so
``1_0``, ``0x10``, ``1:30`` and ``2024-01-01`` stay strings (YAML 1.1 would make them
10, 16, 90 and a date). The text must be UTF-8 (a leading BOM is allowed).

Errors are one :class:`~baja_control.errors.ConfigError` (or the class the caller names)
with the file, the line and what was expected; no value is ever printed expanded.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import yaml

from baja_control.errors import BajaError, ConfigError, brief
from baja_control.infile import open_regular
from baja_control.numbers import FLOAT_RE, INT_RE

# libyaml when built with it (~10x faster); Any: the base class is chosen at import time
_BASE_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_DROPPED_TAGS = {_INT_TAG, _FLOAT_TAG, "tag:yaml.org,2002:timestamp"}
_SPECIAL_FLOAT_RE = re.compile(r"[-+]?\.(?:inf|Inf|INF)\Z|\.(?:nan|NaN|NAN)\Z")
_SPECIAL_FLOATS = {".inf": float("inf"), ".nan": float("nan")}


@dataclass(frozen=True)
class YamlLimits:
    """Upper bounds on one YAML document (see the module docstring)."""

    max_bytes: int = 4 * 1024 * 1024  # the largest config is a few kB; bag metadata a few tens of kB
    max_depth: int = 64  # parameter files nest 4-5 levels
    max_nodes: int = 200_000  # after alias expansion; a parameter file has a few hundred


DEFAULT_LIMITS = YamlLimits()
#: Most digits of an integer in a parameter file: no parameter is near 10^100 (an int64 has
#: 19 digits), and Python refuses to convert more than 4300 digits at all.
MAX_INT_DIGITS = 100


class StrictLoader(_BASE_LOADER):  # type: ignore[misc]  # subclass of a base chosen at import time (Any)
    """Safe loader with the strict ASCII number grammar and no implicit timestamps."""

    yaml_implicit_resolvers: ClassVar[dict[str, list[tuple[str, Any]]]] = {
        first: [(tag, rx) for tag, rx in resolvers if tag not in _DROPPED_TAGS]
        for first, resolvers in _BASE_LOADER.yaml_implicit_resolvers.items()
    }

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        text = self.construct_scalar(node)
        if INT_RE.match(text) is None:
            raise yaml.constructor.ConstructorError(
                None, None, f"{brief(text)} is not a decimal integer (ASCII digits)", node.start_mark
            )
        digits = len(text.lstrip("+-").replace("_", ""))
        if digits > MAX_INT_DIGITS:
            raise yaml.constructor.ConstructorError(
                None, None, f"an integer of {digits} digits; expected at most {MAX_INT_DIGITS}", node.start_mark
            )
        return int(text)

    def construct_yaml_float(self, node: yaml.ScalarNode) -> float:
        text = self.construct_scalar(node)
        if _SPECIAL_FLOAT_RE.match(text):
            sign = -1.0 if text.startswith("-") else 1.0
            return sign * _SPECIAL_FLOATS[text.lstrip("+-").lower()]
        if FLOAT_RE.match(text) is None:
            raise yaml.constructor.ConstructorError(
                None, None, f"{brief(text)} is not a decimal number (ASCII digits)", node.start_mark
            )
        return float(text)


StrictLoader.add_constructor(_INT_TAG, StrictLoader.construct_yaml_int)
StrictLoader.add_constructor(_FLOAT_TAG, StrictLoader.construct_yaml_float)
StrictLoader.add_implicit_resolver(_INT_TAG, INT_RE, list("-+0123456789"))
StrictLoader.add_implicit_resolver(
    _FLOAT_TAG, re.compile(f"(?:{FLOAT_RE.pattern})|(?:{_SPECIAL_FLOAT_RE.pattern})"), list("-+0123456789.")
)


def _where(origin: str, mark: Any) -> str:
    return f"{origin}: line {mark.line + 1}" if mark is not None else origin


def _scan(text: str, origin: str, limits: YamlLimits, error: type[BajaError]) -> None:
    """Refuse a document deeper or (after alias expansion) larger than ``limits``."""
    depth = 0
    total = 0
    sizes: dict[str, int] = {}  # anchor -> expanded node count of its subtree
    open_: list[tuple[str | None, int]] = []  # (anchor, total when the collection opened)
    for event in yaml.parse(text, Loader=StrictLoader):
        if isinstance(event, yaml.AliasEvent):
            if any(event.anchor == a for a, _ in open_):
                raise error(
                    f"{_where(origin, event.start_mark)}: alias *{brief(event.anchor, 40)} refers to a "
                    "node that contains it; expected a document without cycles"
                )
            total += sizes.get(event.anchor or "", 1)  # an unknown anchor is the composer's error
        elif isinstance(event, (yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            total += 1
            if isinstance(event, yaml.ScalarEvent):
                if event.anchor is not None:
                    sizes[event.anchor] = 1
            else:
                depth += 1
                if depth > limits.max_depth:
                    raise error(
                        f"{_where(origin, event.start_mark)}: nesting deeper than {limits.max_depth} "
                        "levels; expected a flat configuration (at most a few levels of mappings)"
                    )
                open_.append((event.anchor, total - 1))
        elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            depth -= 1
            anchor, before = open_.pop()
            if anchor is not None:
                sizes[anchor] = total - before
        else:
            continue
        if total > limits.max_nodes:
            raise error(
                f"{_where(origin, event.start_mark)}: more than {limits.max_nodes} YAML nodes "
                "(counting each alias as the nodes it repeats); expected a small configuration "
                "document (an alias bomb?)"
            )


def load_text(
    text: str | bytes, origin: str, limits: YamlLimits = DEFAULT_LIMITS, error: type[BajaError] = ConfigError
) -> Any:
    """Parse one YAML document within ``limits``; ``origin`` names it in errors."""
    if isinstance(text, (bytes, bytearray)):
        if len(text) > limits.max_bytes:
            raise error(f"{origin}: {len(text)} bytes; expected a YAML file of at most {limits.max_bytes} bytes")
        raw = bytes(text)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = raw[: exc.start].count(b"\n") + 1
            raise error(
                f"{origin}: line {line}: byte {exc.start} (0x{raw[exc.start]:02x}) is not UTF-8; "
                "expected a UTF-8 text file"
            ) from None
    elif len(text) > limits.max_bytes:
        raise error(f"{origin}: {len(text)} characters; expected a YAML text of at most {limits.max_bytes}")
    text = text.removeprefix("\ufeff")
    try:
        _scan(text, origin, limits, error)
        return yaml.load(text, Loader=StrictLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or getattr(exc, "context", None) or type(exc).__name__
        raise error(f"{_where(origin, mark)} is not valid YAML: {brief(str(problem), 120).strip(chr(39))}") from None
    except RecursionError:  # not reached within max_depth; kept so no input gives a traceback
        raise error(f"{origin}: nesting too deep; expected at most {limits.max_depth} levels") from None


def load_file(
    path: str | Path,
    what: str = "YAML file",
    limits: YamlLimits = DEFAULT_LIMITS,
    error: type[BajaError] = ConfigError,
    origin: str | None = None,
) -> Any:
    """Read and parse ``path`` within ``limits``; errors start with ``origin``
    (default ``<what> '<path>'``)."""
    path = Path(path)
    origin = origin if origin is not None else f"{what} '{path}'"
    with open_regular(path, what, error, origin) as fh:  # a FIFO or a device is refused, not read
        try:
            size = os.fstat(fh.fileno()).st_size
            data = fh.read(min(size, limits.max_bytes) + 1)
        except OSError as exc:
            raise error(f"{origin}: cannot read {what}: {exc.strerror or exc}") from None
    if len(data) > limits.max_bytes:
        raise error(f"{origin}: larger than {limits.max_bytes} bytes; expected a small YAML file")
    return load_text(data, origin, limits, error)
