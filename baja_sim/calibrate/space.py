"""The fitted parameters: a table read from YAML, one line per parameter.

Each entry names a key, its plausible range and the source of that range::

    parameters:
      - {key: geometry.wheelbase_m, lo: 1.40, hi: 1.75, source: "SAE Baja 1.4-1.7 m"}

A key is either a leaf of :class:`baja_sim.vehicle_params.VehicleParams` (dotted, as in
``config/vehicle.yaml``: its unit and hard limits come from the parameter class, so a new
model parameter needs no code here, only a line in the table) or one of the derived keys
of :data:`DERIVED`, which set several leaves consistently (the passive curve shape, the
gas exponent with the measured static spring point kept), or one coordinate of a point leaf
(``hard_points_front.upper_inner_m[2]``: the z of the front upper wishbone's inner pivot
axis; x, y, z = 0, 1, 2 in the frame of :mod:`baja_sim.vehicle.hardpoints`).

:meth:`ParameterSpace.apply` maps a vector in the unit cube (0 = ``lo``, 1 = ``hi``) to a
validated ``VehicleParams``; the optimiser works in that cube so every parameter has the
same scale.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.control.passive import curve_row
from baja_control.errors import ConfigError
from baja_control.params import read_yaml
from baja_sim.calibrate.tables import finite_number, table_entries
from baja_sim.vehicle_params import VehicleParams

#: Velocity at which the passive curve's shape parameters pivot [m/s] (a typical ride
#: damper velocity on the Belgian block).
SHAPE_PIVOT_MPS = 0.25

#: Seed Ch. 4.2.3.3: the rear unit carries about 1330 N at 0.08 m compression (measured
#: quasi-statically); kept when the gas exponent changes.
STATIC_POINT_COMPRESSION_M = 0.08
STATIC_POINT_FORCE_N = 1330.0


#: ``leaf[k]``: coordinate k of a point (tuple) leaf.
_COMPONENT = re.compile(r"^(?P<leaf>[A-Za-z_][A-Za-z0-9_.]*)\[(?P<index>[0-9])\]$")


def split_component(key: str) -> tuple[str, int | None]:
    """(leaf, index) of ``leaf[index]``; (key, None) for a plain key."""
    m = _COMPONENT.match(key)
    return (m.group("leaf"), int(m.group("index"))) if m else (key, None)


def _get(mapping: Mapping[str, Any], dotted: str) -> Any:
    dotted, index = split_component(dotted)
    node: Any = mapping
    for part in dotted.split("."):
        node = node[part]
    return node if index is None else node[index]


def _set(mapping: dict, dotted: str, value: Any) -> None:
    dotted, index = split_component(dotted)
    parts = dotted.split(".")
    node = mapping
    for part in parts[:-1]:
        node = node[part]
    if index is None:
        node[parts[-1]] = value
    else:
        point = list(node[parts[-1]])
        point[index] = value
        node[parts[-1]] = point


def _curve_force(v: Sequence[float], f: Sequence[float], speed: float) -> float:
    """Force [N] of the passive curve (breakpoints ``v`` [m/s], forces ``f`` [N]) at ``speed``
    [m/s], interpolated as the plant does (:func:`baja_control.control.passive.curve_row`)."""
    return curve_row(float(speed), np.asarray(v, dtype=float), np.asarray(f, dtype=float).reshape(1, -1), 0)


def _curve_ratio(v: Sequence[float], f: Sequence[float], speed: float) -> float:
    """Tension / compression force ratio of a curve at +-``speed``."""
    return _curve_force(v, f, speed) / -_curve_force(v, f, -speed)


def _apply_rebound_ratio(m: dict, value: float) -> None:
    pd = m["passive_damper"]
    v = pd["velocities_mps"]
    for key in ("forces_front_n", "forces_rear_n"):
        f = list(pd[key])
        k = math.sqrt(value / _curve_ratio(v, f, SHAPE_PIVOT_MPS))
        # tension side x k, compression side / k: the geometric mean of the two sides stays
        pd[key] = [x * k if vi > 0 else (x / k if vi < 0 else x) for vi, x in zip(v, f)]


def _apply_digressivity(m: dict, value: float) -> None:
    pd = m["passive_damper"]
    v = pd["velocities_mps"]
    for key in ("forces_front_n", "forces_rear_n"):
        pd[key] = [x * (abs(vi) / SHAPE_PIVOT_MPS) ** value if vi != 0 else x for vi, x in zip(v, pd[key])]


def _apply_rear_scale(m: dict, value: float) -> None:
    pd = m["passive_damper"]
    pd["forces_rear_n"] = [x * value for x in pd["forces_rear_n"]]


def gas_column_for_static_point(
    preload_n: float,
    exponent: float,
    compression_m: float = STATIC_POINT_COMPRESSION_M,
    force_n: float = STATIC_POINT_FORCE_N,
) -> float:
    """Gas column L0 [m] such that F = preload (L0 / (L0 - x))^n passes through (x, F)."""
    r = force_n / preload_n
    return compression_m / (1.0 - r ** (-1.0 / exponent))


def _apply_gas_exponent(m: dict, value: float) -> None:
    sp = m["spring"]
    sp["polytropic_exponent"] = value
    area = math.pi * (sp["piston_diameter_m"] / 2.0) ** 2
    l0 = gas_column_for_static_point(sp["precharge_rear_pa"] * area, value)
    front_over_rear = sp["gas_column_front_m"] / sp["gas_column_rear_m"]  # kept (front_gas_column_ratio)
    sp["gas_column_rear_m"] = l0
    sp["gas_column_front_m"] = l0 * front_over_rear


def _apply_front_gas_column_ratio(m: dict, value: float) -> None:
    sp = m["spring"]
    sp["gas_column_front_m"] = value * sp["gas_column_rear_m"]


@dataclass(frozen=True)
class Derived:
    """A fitted quantity that is not one leaf: how it changes the parameter mapping."""

    unit: str
    meaning: str
    apply: Callable[[dict, float], None]
    limits: tuple[float, float]


#: Derived keys (applied after the plain leaves, in table order).
DERIVED: dict[str, Derived] = {
    "passive_damper.rebound_ratio": Derived(
        "1",
        f"tension / compression force of both passive curves at +-{SHAPE_PIVOT_MPS} m/s (their geometric mean kept)",
        _apply_rebound_ratio,
        (0.2, 10.0),
    ),
    "passive_damper.digressivity": Derived(
        "1",
        f"exponent q: every curve point x (|v| / {SHAPE_PIVOT_MPS} m/s)^q (q < 0 more low-speed "
        "force, q > 0 more progressive)",
        _apply_digressivity,
        (-1.0, 1.0),
    ),
    "passive_damper.rear_scale": Derived(
        "1", "rear passive curve / front passive curve", _apply_rear_scale, (0.2, 5.0)
    ),
    "spring.polytropic_exponent": Derived(
        "1",
        "gas exponent n; both gas columns re-derived so the rear unit keeps the measured "
        "1330 N at 0.08 m (seed Ch. 4.2.3.3), their ratio kept",
        _apply_gas_exponent,
        (1.0, 1.67),
    ),
    "spring.front_gas_column_ratio": Derived(
        "1",
        "front gas column / rear gas column (the front unit's gas volume is not measured; "
        "seed Ch. 4.2.3.2: front and rear differ in oil and gas volume)",
        _apply_front_gas_column_ratio,
        (0.5, 4.0),
    ),
}


def _leaf_specs() -> dict[str, Any]:
    return {leaf.name: leaf for leaf in VehicleParams.leaves()}


@dataclass(frozen=True)
class FittedParameter:
    """One row of the table: key, plausible range [lo, hi] in the key's unit, source."""

    key: str
    lo: float
    hi: float
    unit: str
    source: str
    derived: bool = False

    def value(self, u: float) -> float:
        return self.lo + float(u) * (self.hi - self.lo)

    def unit_coordinate(self, value: float) -> float:
        return (float(value) - self.lo) / (self.hi - self.lo)


_ENTRY_KEYS = ("key", "lo", "hi", "source")


def parse_parameters(data: Any, origin: str) -> tuple[FittedParameter, ...]:
    """Validate the ``parameters:`` table (see module doc); errors name origin and entry."""
    leaves = _leaf_specs()
    out: list[FittedParameter] = []
    seen: set[str] = set()
    for i, row in table_entries(data, origin, "parameters", _ENTRY_KEYS):
        where = f"{origin}: parameters[{i}]"
        key = row["key"]
        if not isinstance(key, str):
            raise ConfigError(f"{where}: key {key!r}; expected a dotted parameter name")
        where = f"{origin}: parameters[{i}] (key '{key}')"
        lo, hi = finite_number(row["lo"], where, "lo"), finite_number(row["hi"], where, "hi")
        if not lo < hi:
            raise ConfigError(f"{where}: lo = {lo!r}, hi = {hi!r}; expected lo < hi")
        source = row["source"]
        if not isinstance(source, str) or not source.strip():
            raise ConfigError(
                f"{where}: source {source!r}; expected a non-empty text saying where the range comes from"
            )
        if key in seen:
            raise ConfigError(f"{where}: key given twice; expected each parameter once")
        seen.add(key)
        leaf_name, index = split_component(key)
        if key in DERIVED:
            d = DERIVED[key]
            hard_lo, hard_hi, unit, derived = d.limits[0], d.limits[1], d.unit, True
        elif index is not None:
            leaf = leaves.get(leaf_name)
            default = getattr(leaf, "default", None)
            if leaf is None or not isinstance(default, tuple) or not index < len(default):
                raise ConfigError(
                    f"{where}: not a coordinate of a point parameter; expected e.g. "
                    "'hard_points_front.upper_inner_m[2]' (a point leaf of config/vehicle.yaml, index 0..2)"
                )
            hard_lo, hard_hi, unit, derived = leaf.spec.lo, leaf.spec.hi, leaf.spec.unit, False
        elif key in leaves:
            leaf = leaves[key]
            if leaf.type is not float:
                raise ConfigError(
                    f"{where}: the parameter is a {getattr(leaf.type, '__name__', leaf.type)}; "
                    "expected a scalar float parameter"
                )
            hard_lo, hard_hi, unit, derived = leaf.spec.lo, leaf.spec.hi, leaf.spec.unit, False
        else:
            raise ConfigError(
                f"{where}: unknown parameter; expected a float leaf of config/vehicle.yaml "
                f"(e.g. 'geometry.wheelbase_m') or one of {sorted(DERIVED)}"
            )
        if (hard_lo is not None and lo < hard_lo) or (hard_hi is not None and hi > hard_hi):
            raise ConfigError(
                f"{where}: range [{lo}, {hi}] leaves the parameter's limits [{hard_lo}, {hard_hi}] [{unit}]"
            )
        out.append(FittedParameter(key, lo, hi, unit, source.strip(), derived))
    return tuple(out)


def load_parameters(path: str | Path) -> tuple[FittedParameter, ...]:
    return parse_parameters(read_yaml(path), str(path))


class ParameterSpace:
    """Maps unit-cube vectors to VehicleParams around a base parameter set."""

    def __init__(self, parameters: Sequence[FittedParameter], base: VehicleParams) -> None:
        self.parameters = tuple(parameters)
        self.base = base
        self._base_map = base.to_mapping()

    @property
    def names(self) -> list[str]:
        return [p.key for p in self.parameters]

    def __len__(self) -> int:
        return len(self.parameters)

    def values(self, u: Sequence[float] | np.ndarray) -> np.ndarray:
        return np.array([p.value(x) for p, x in zip(self.parameters, u)])

    def base_values(self) -> np.ndarray:
        """The base set's value of each fitted key (derived keys: measured on the base curves)."""
        out = []
        pd = self._base_map["passive_damper"]
        for p in self.parameters:
            if p.key == "passive_damper.rebound_ratio":
                out.append(_curve_ratio(pd["velocities_mps"], pd["forces_front_n"], SHAPE_PIVOT_MPS))
            elif p.key == "passive_damper.digressivity":
                out.append(0.0)
            elif p.key == "spring.front_gas_column_ratio":
                out.append(
                    float(
                        self._base_map["spring"]["gas_column_front_m"] / self._base_map["spring"]["gas_column_rear_m"]
                    )
                )
            elif p.key == "passive_damper.rear_scale":
                v = pd["velocities_mps"]
                out.append(
                    _curve_force(v, pd["forces_rear_n"], SHAPE_PIVOT_MPS)
                    / _curve_force(v, pd["forces_front_n"], SHAPE_PIVOT_MPS)
                )
            else:
                out.append(float(_get(self._base_map, p.key)))
        return np.array(out)

    def mapping(self, values: Sequence[float] | np.ndarray) -> dict[str, Any]:
        """The full parameter mapping with the fitted ``values`` (physical units) applied."""
        m = copy.deepcopy(self._base_map)
        for p, v in zip(self.parameters, values):
            if not p.derived:
                _set(m, p.key, float(v))
        for p, v in zip(self.parameters, values):
            if p.derived:
                DERIVED[p.key].apply(m, float(v))
        return m

    def params(self, values: Sequence[float] | np.ndarray) -> VehicleParams:
        """Validated VehicleParams for physical ``values`` (ConfigError if a leaf leaves its limits)."""
        return VehicleParams.from_mapping(self.mapping(values), origin="calibration candidate")

    def params_unit(self, u: Sequence[float] | np.ndarray) -> VehicleParams:
        return self.params(self.values(u))

    def changed_leaves(self, values: Sequence[float]) -> dict[str, Any]:
        """Dotted leaf -> value of every leaf the fitted values change against the base."""
        new = VehicleParams.from_mapping(self.mapping(values)).to_mapping()
        out: dict[str, Any] = {}
        for leaf in VehicleParams.leaves():
            a, b = _get(self._base_map, leaf.name), _get(new, leaf.name)
            if a != b or any(leaf.name == split_component(p.key)[0] for p in self.parameters):
                out[leaf.name] = b
        return out
