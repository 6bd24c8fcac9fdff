"""Calibration targets: measured figures of the car, each with a tolerance and its source.

Read from YAML (default ``config/calibration/targets.yaml``)::

    targets:
      - {name: ride_wb, experiment: ride, metric: weighted_rms_wb_lp20hz, value: 2.1,
         sigma: 0.1, unit: m/s^2, source: "seed Ch. 5.2.1, measured"}

``experiment`` is one of :data:`baja_sim.calibrate.experiments.EXPERIMENTS`, a ride with
its passive damping factor as ``ride@0.075`` (c_fac in 0..1); ``metric`` a
key of that experiment's summary, with ``[i]`` for one entry of a per-corner list
(``wheel_rms_lp20hz[0]`` = front left). ``sigma`` is the tolerance the residual is divided
by (the normalised residual is (model - value) / sigma).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError
from baja_control.params import read_yaml
from baja_sim.calibrate.tables import finite_number, table_entries

_METRIC = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$")
_KEYS = ("name", "experiment", "metric", "value", "sigma", "unit", "source")


@dataclass(frozen=True)
class Target:
    name: str
    experiment: str
    metric: str
    value: float
    sigma: float
    unit: str
    source: str

    @property
    def metric_key(self) -> str:
        return _METRIC.match(self.metric).group(1)  # type: ignore[union-attr]

    @property
    def metric_index(self) -> int | None:
        i = _METRIC.match(self.metric).group(2)  # type: ignore[union-attr]
        return None if i is None else int(i)

    def pick(self, summary: Mapping[str, Any]) -> float:
        """This target's model value from an experiment summary (KeyError if absent)."""
        v = summary[self.metric_key]
        if self.metric_index is not None:
            v = v[self.metric_index]
        return float(v)


def _known_experiment(name: Any, experiments: tuple[str, ...]) -> bool:
    if not isinstance(name, str):
        return False
    kind, at, c = name.partition("@")
    if not at:
        return kind in experiments
    try:
        value = float(c)
    except ValueError:
        return False
    return kind == "ride" and kind in experiments and 0.0 <= value <= 1.0 and c.strip() == c and c != ""


def parse_targets(data: Any, origin: str, experiments: tuple[str, ...]) -> tuple[Target, ...]:
    out: list[Target] = []
    names: set[str] = set()
    for i, row in table_entries(data, origin, "targets", _KEYS):
        where = f"{origin}: targets[{i}]"
        name = row["name"]
        if not isinstance(name, str) or not name:
            raise ConfigError(f"{where}: name {name!r}; expected a non-empty text")
        where = f"{origin}: targets[{i}] ('{name}')"
        if name in names:
            raise ConfigError(f"{where}: name given twice; expected unique target names")
        names.add(name)
        if not _known_experiment(row["experiment"], experiments):
            raise ConfigError(
                f"{where}: experiment {row['experiment']!r}; expected one of {list(experiments)} "
                "(a ride at a passive damping factor: 'ride@C', C in 0..1)"
            )
        if not isinstance(row["metric"], str) or not _METRIC.match(row["metric"]):
            raise ConfigError(f"{where}: metric {row['metric']!r}; expected a summary key, optionally with [index]")
        nums = {k: finite_number(row[k], where, k) for k in ("value", "sigma")}
        if not nums["sigma"] > 0:
            raise ConfigError(f"{where}: sigma = {nums['sigma']!r}; expected > 0 (the tolerance in {row['unit']})")
        for k in ("unit", "source"):
            if not isinstance(row[k], str) or not row[k].strip():
                raise ConfigError(f"{where}: '{k}' = {row[k]!r}; expected a non-empty text")
        out.append(
            Target(
                name, row["experiment"], row["metric"], nums["value"], nums["sigma"], row["unit"], row["source"].strip()
            )
        )
    return tuple(out)


def load_targets(path: str | Path, experiments: tuple[str, ...]) -> tuple[Target, ...]:
    return parse_targets(read_yaml(path), str(path), experiments)
