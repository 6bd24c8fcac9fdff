"""Picking records out of a study grid, and the report's number format.

A record is one grid point's summary as :func:`baja_sim.studies.sweep.evaluate_points` gives
it (``c_fac`` [1], ``gain`` [N s/m], the ride or handling metrics); a study's results map a
study name (``ride_skyhook``, ``slc_passive``, ...) to its records.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

Record = Mapping[str, Any]
Results = Mapping[str, Any]

#: c_fac and gain of a record match a requested point within this (grid values are decimal).
_MATCH_TOL = 1e-9


def best(
    recs: Sequence[Record], metric: str = "weighted_rms_wb", where: Callable[[Record], bool] = lambda r: True
) -> Record:
    """The record with the lowest ``metric`` among those ``where`` accepts (KeyError if none)."""
    sel = [r for r in recs if where(r)]
    if not sel:
        raise KeyError(f"no record satisfies the selection for {metric}")
    return min(sel, key=lambda r: r[metric])


def at(recs: Sequence[Record], c_fac: float, gain: float) -> Record:
    """The record at (``c_fac`` [1], ``gain`` [N s/m]) (KeyError if the grid has no such point)."""
    for r in recs:
        if abs(r["c_fac"] - c_fac) < _MATCH_TOL and abs(r["gain_nspm"] - gain) < _MATCH_TOL:
            return r
    raise KeyError(f"no record at c_fac={c_fac}, gain={gain}")


def has(recs: Sequence[Record], c_fac: float, gain: float) -> bool:
    return any(abs(r["c_fac"] - c_fac) < _MATCH_TOL and abs(r["gain_nspm"] - gain) < _MATCH_TOL for r in recs)


def passive_line(recs: Sequence[Record]) -> list[Record]:
    """The G = 0 records, by rising c_fac."""
    return sorted((r for r in recs if r["gain_nspm"] == 0.0), key=lambda r: r["c_fac"])


def spearman(x: Sequence[float], y: Sequence[float]) -> float:
    """Spearman rank correlation of ``x`` and ``y`` (0 when either is constant)."""
    rx = np.argsort(np.argsort(x)).astype(float)
    ry = np.argsort(np.argsort(y)).astype(float)
    if np.std(rx) == 0 or np.std(ry) == 0:
        return 0.0
    return float(np.corrcoef(rx, ry)[0, 1])


def fmt(v: float, nd: int = 3) -> str:
    """``nd`` significant digits, whole numbers from 1000 on."""
    return f"{v:.{nd}g}" if abs(v) < 1000 else f"{v:.0f}"


@dataclass(frozen=True)
class Spread:
    """Of the members' finite figures: lowest, median, highest, how many."""

    low: float
    median: float
    high: float
    n: int

    @staticmethod
    def of(values: Sequence[float]) -> Spread:
        v = [float(x) for x in values if math.isfinite(x)]
        if not v:
            return Spread(math.nan, math.nan, math.nan, 0)
        return Spread(min(v), float(np.median(v)), max(v), len(v))
