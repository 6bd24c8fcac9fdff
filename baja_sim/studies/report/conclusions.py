"""The conclusions of the dissertation's Ch. 5 a user acts on, across the calibration ensemble.

Three conclusions of "Controllable suspension design using magnetorheological fluid"
(University of Pretoria), each reduced to one figure and the threshold where its verdict flips:

- **skyhook beats the best passive setting** (Ch. 5.2.2.1): figure = Wb of the best skyhook
  setting / Wb of the best passive c_fac; holds below 1 (the dissertation: 0.8827 / 0.9533);
- **groundhook lowers the acceleration of every wheel at every passive level** (Ch. 5.2.2.2;
  the text shows the rear right and says the others are similar): figure = the largest ratio,
  over the four wheels and the passive levels, of the wheel's RMS acceleration at the highest
  groundhook gain to that at G = 0; holds below 1 (the dissertation, rear right at full
  passive: 29 / 31.25);
- **less passive damping, more yaw rate in the lane change** (Ch. 5.3.2.1, 62 -> 88 deg/s
  from 100 to 20 % c_fac): figure = peak yaw rate at 20 % / at 100 %; holds above 1 if the
  car does not spin at 20 % (a heading change beyond :data:`SPIN_YAW_DEG` is loss of control,
  not directional response).

Each ensemble member gets its own verdict; the conclusion holds if every member says so,
does not hold if none does, and is undecided otherwise. For each one that does not hold (or is
undecided), :mod:`.settle` names the test on the car that decides it (sensor, test, the
figure and its threshold, the ensemble's prediction) and the fitted parameter whose value
moves the figure most across the members (rank correlation), where its verdict flips and how
to measure it; :mod:`.held_out` puts the controlled results beside the dissertation's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_sim.studies.report.dissertation import value
from baja_sim.studies.report.held_out import HeldOutRow, held_out_rows
from baja_sim.studies.report.member_runs import SubGrid
from baja_sim.studies.report.records import Record, Results, Spread, at, best, fmt, has
from baja_sim.studies.report.settle import Measurement, measurement

#: A heading change above this [deg] in the lane change is a spin (the dissertation's softest
#: setting, 20 %, turns the car 50 deg).
SPIN_YAW_DEG = 90.0
CORNERS = ("FL", "FR", "RL", "RR")
#: The ride Wb moves +-4 % over the ride test's 23-26 km/h (config/calibration/targets.yaml, ride_wb's
#: sigma): a skyhook margin inside it is one a measurement on the car could not tell from none.
RIDE_SPEED_SCATTER = 0.04

_SLC = "single_lane_change"
#: The grid the conclusions and the held-out table read, per member (46 runs: 37 rides, 9 lane changes).
CONCLUSION_GRID: tuple[SubGrid, ...] = (
    SubGrid("ride_passive", "ride", "skyhook", (0.0,), (0.0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)),
    SubGrid(
        "ride_skyhook", "ride", "skyhook", (100.0, 200.0, 400.0, 800.0, 1200.0, 1600.0, 2400.0, 4000.0), (0.0, 0.075)
    ),
    SubGrid("ride_groundhook", "ride", "groundhook", (0.0, 400.0, 800.0, 2000.0, 4000.0), (0.0,)),
    SubGrid("ride_groundhook", "ride", "groundhook", (0.0, 4000.0), (0.2, 0.5, 1.0)),
    SubGrid("slc_skyhook", _SLC, "skyhook", (0.0, 4000.0, 8000.0), (0.2, 0.5, 1.0)),
)


@dataclass(frozen=True)
class MemberVerdict:
    """One member's verdict: ``figure`` (NaN when the run has none, e.g. a spin) and what it rests on."""

    label: str
    holds: bool
    figure: float
    detail: str


@dataclass(frozen=True)
class Conclusion:
    name: str
    statement: str  # the dissertation's, with where it stands
    figure_name: str  # what the figure is, with its unit
    threshold: float  # the verdict flips here
    holds_below: bool  # True: holds when the figure < threshold
    dissertation_figure: float
    members: tuple[MemberVerdict, ...]
    spread: Spread
    status: str  # 'holds' | 'does not hold' | 'undecided'
    measurement: Measurement | None

    @property
    def n_holds(self) -> int:
        return sum(m.holds for m in self.members)


@dataclass(frozen=True)
class ConclusionsReport:
    conclusions: tuple[Conclusion, ...]
    held_out: tuple[HeldOutRow, ...]
    members: tuple[str, ...]
    members_in_file: int
    duration_s: float

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        for c, cj in zip(self.conclusions, d["conclusions"]):
            cj["n_holds"] = c.n_holds
        return d


# ----------------------------------------------------------------------------- verdicts


def skyhook_verdict(res: Results, label: str) -> MemberVerdict:
    """Best skyhook (G > 0) against the best passive setting on ride Wb."""
    p = best(res["ride_passive"])
    s = best(res["ride_skyhook"], where=lambda r: r["gain_nspm"] > 0.0)
    ratio = s["weighted_rms_wb"] / p["weighted_rms_wb"]
    edge = s["gain_nspm"] == min(r["gain_nspm"] for r in res["ride_skyhook"] if r["gain_nspm"] > 0.0)
    return MemberVerdict(
        label,
        bool(ratio < 1.0),
        float(ratio),
        f"skyhook G {s['gain_nspm']:g} N s/m @ {s['c_fac'] * 100:g} %: Wb {fmt(s['weighted_rms_wb'])} vs best passive "
        f"{p['c_fac'] * 100:g} %: {fmt(p['weighted_rms_wb'])} m/s^2"
        + (" (the grid's lowest gain: the less skyhook the better)" if edge else "")
        + (
            f"; margin {100 * abs(1 - ratio):.1f} %, inside the +-{100 * RIDE_SPEED_SCATTER:g} % the Wb moves over "
            "23-26 km/h"
            if abs(1 - ratio) < RIDE_SPEED_SCATTER
            else ""
        ),
    )


def groundhook_ratios(gnd: Sequence[Record]) -> list[tuple[float, int, float, float]]:
    """(c_fac, wheel, RMS at G = 0, RMS at the highest gain) for every passive level and wheel [m/s^2]."""
    gmax = max(r["gain_nspm"] for r in gnd)
    out = []
    for c in sorted({r["c_fac"] for r in gnd}):
        if not (has(gnd, c, 0.0) and has(gnd, c, gmax)):
            continue
        w0, wg = at(gnd, c, 0.0)["wheel_rms_lp20hz"], at(gnd, c, gmax)["wheel_rms_lp20hz"]
        out += [(c, i, float(w0[i]), float(wg[i])) for i in range(len(CORNERS))]
    return out


def groundhook_verdict(res: Results, label: str) -> MemberVerdict:
    """Every wheel's RMS acceleration at the highest groundhook gain against G = 0, at every passive level."""
    gnd = res["ride_groundhook"]
    rows = groundhook_ratios(gnd)
    if not rows:
        raise KeyError("groundhook grid without G = 0 and its highest gain at one passive level")
    ratios = [wg / w0 for _, _, w0, wg in rows]
    k = int(np.argmax(ratios))
    c, i, w0, wg = rows[k]
    falls = sum(r < 1.0 for r in ratios)
    return MemberVerdict(
        label,
        bool(max(ratios) < 1.0),
        float(max(ratios)),
        f"falls for {falls} of {len(rows)} (wheel, passive level) pairs at G "
        f"{max(r['gain_nspm'] for r in gnd):g} N s/m; "
        f"least: {CORNERS[i]} at {c * 100:g} %: {fmt(w0)} -> {fmt(wg)} m/s^2",
    )


def yaw_verdict(res: Results, label: str) -> MemberVerdict:
    """Peak yaw rate of the lane change at 20 % c_fac against 100 % (passive), no spin at 20 %."""
    ss = res["slc_skyhook"]
    y100, y20 = at(ss, 1.0, 0.0), at(ss, 0.2, 0.0)
    spun = [c for c, r in ((100, y100), (20, y20)) if r["yaw_max_deg"] > SPIN_YAW_DEG]
    ratio = y20["yaw_rate_max_deg_s"] / y100["yaw_rate_max_deg_s"]
    text = (
        f"{fmt(y100['yaw_rate_max_deg_s'])} -> {fmt(y20['yaw_rate_max_deg_s'])} deg/s (peak yaw "
        f"{fmt(y100['yaw_max_deg'])} -> {fmt(y20['yaw_max_deg'])} deg)"
    )
    if spun:
        return MemberVerdict(label, False, math.nan, f"spins at {'/'.join(f'{c} %' for c in spun)}: {text}")
    return MemberVerdict(label, bool(ratio > 1.0), float(ratio), text)


def status(verdicts: Sequence[MemberVerdict]) -> str:
    n = sum(v.holds for v in verdicts)
    return "holds" if n == len(verdicts) else ("does not hold" if n == 0 else "undecided")


@dataclass(frozen=True)
class ConclusionSpec:
    """One conclusion: ``kind`` (its test in :data:`baja_sim.studies.report.settle.TESTS`), its name,
    the dissertation's statement, the figure (what it is, threshold, on which side it holds, the
    dissertation's value) and the member verdict function."""

    kind: str
    name: str
    statement: str
    figure_name: str
    threshold: float
    holds_below: bool
    dissertation_figure: float
    verdict: Callable[[Results, str], MemberVerdict]


CONCLUSIONS: tuple[ConclusionSpec, ...] = (
    ConclusionSpec(
        "skyhook",
        "skyhook beats the best passive setting",
        "Ch. 5.2.2.1: best skyhook (G 1200, c_fac 0) Wb 0.8827 vs best passive (7.5 %) 0.9533 m/s^2",
        "Wb best skyhook / Wb best passive [1]",
        1.0,
        True,
        value("skyhook_opt_wb") / value("passive_opt_wb"),
        skyhook_verdict,
    ),
    ConclusionSpec(
        "groundhook",
        "groundhook lowers every wheel's acceleration at every passive level",
        "Ch. 5.2.2.2: 'for all passive damping levels, introduction of more damping by addition of groundhook "
        "control results in less vertical motion of the wheels'; rear right 31.25 -> 29 m/s^2 at full passive",
        "largest wheel RMS ratio, G 4000 / G 0, over wheels and passive levels [1]",
        1.0,
        True,
        value("groundhook_full_4000_wheel_rr") / value("wheel_rr_baseline"),
        groundhook_verdict,
    ),
    ConclusionSpec(
        "yaw",
        "less passive damping, more yaw rate in the lane change",
        "Ch. 5.3.2.1: peak yaw rate 62 deg/s at 100 % c_fac, 88 deg/s at 20 % (no differential: rear lift-off "
        "gives oversteer)",
        "peak yaw rate 20 % / 100 % [1]",
        1.0,
        False,
        value("slc_20_yaw_rate") / value("slc_baseline_yaw_rate"),
        yaw_verdict,
    ),
)


def conclude(
    spec: ConclusionSpec,
    labels: Sequence[str],
    results: Sequence[Results],
    values: Sequence[Mapping[str, float]],
    units: Mapping[str, str],
    ranges: Mapping[str, tuple[float, float]],
) -> Conclusion:
    """``spec`` on every member: the verdicts, their spread and status, what settles it if it does not hold."""
    mv = tuple(spec.verdict(r, lab) for lab, r in zip(labels, results))
    figs = [m.figure for m in mv]
    st = status(mv)
    settle = None
    if st != "holds":
        settle = measurement(
            spec.kind, figs, spec.dissertation_figure, spec.threshold, spec.holds_below, values, units, ranges
        )
    return Conclusion(
        spec.name,
        spec.statement,
        spec.figure_name,
        spec.threshold,
        spec.holds_below,
        spec.dissertation_figure,
        mv,
        Spread.of(figs),
        st,
        settle,
    )


def evaluate(
    labels: Sequence[str],
    results: Sequence[Results],
    values: Sequence[Mapping[str, float]],
    units: Mapping[str, str],
    ranges: Mapping[str, tuple[float, float]],
    members_in_file: int,
    duration_s: float,
) -> ConclusionsReport:
    """The conclusions and the held-out table from each member's :data:`CONCLUSION_GRID` results
    (``labels``, ``values``: per member, the identified set first)."""
    out = tuple(conclude(spec, labels, results, values, units, ranges) for spec in CONCLUSIONS)
    return ConclusionsReport(out, held_out_rows(results), tuple(labels), members_in_file, duration_s)


def _member_cache(params: Any, duration_s: float, cache_dir: Path) -> Path:
    """The cache file of one member's grid results: named by the hash of its parameters, the grid and
    the ride duration, so a changed car, grid or duration is never served from the cache."""
    import hashlib
    import json

    from baja_sim.json_data import to_jsonable

    key = json.dumps(
        to_jsonable(
            {"vehicle": params.to_mapping(), "grid": [asdict(g) for g in CONCLUSION_GRID], "duration_s": duration_s}
        ),
        sort_keys=True,
    )
    return cache_dir / f"member-{hashlib.sha1(key.encode()).hexdigest()[:16]}.json"


def member_results(
    params: Sequence[Any], duration_s: float, progress: Any = None, cache_dir: Path | None = None
) -> list[Results]:
    """:data:`CONCLUSION_GRID` results of each parameter set; with ``cache_dir`` each member's results are
    kept there (written atomically) and a rerun runs only the members not yet cached."""
    import json

    from baja_sim.calibrate.fragment import atomic_write
    from baja_sim.json_data import to_jsonable
    from baja_sim.studies.report.member_runs import run_grid

    paths = [_member_cache(p, duration_s, cache_dir) if cache_dir is not None else None for p in params]
    results: list[Results | None] = [
        json.loads(p.read_text()) if p is not None and p.is_file() else None for p in paths
    ]
    todo = [i for i, r in enumerate(results) if r is None]
    if todo:
        fresh = run_grid([params[i] for i in todo], CONCLUSION_GRID, duration_s=duration_s, progress=progress)
        if cache_dir is not None:
            cache_dir.mkdir(parents=True, exist_ok=True)
        for i, r in zip(todo, fresh):
            results[i] = r
            path = paths[i]
            if path is not None:  # this tool's own cache file
                atomic_write(path, json.dumps(to_jsonable(r)), force=True)
    return [r for r in results if r is not None]


def run_conclusions(
    ensemble: Any, duration_s: float = 20.0, progress: Any = None, cache_dir: Path | None = None
) -> ConclusionsReport:
    """:data:`CONCLUSION_GRID` for every member of ``ensemble`` (an :class:`~.ensemble.Ensemble`; cached
    in ``cache_dir`` if given), then :func:`evaluate`."""
    results = member_results(ensemble.params, duration_s, progress, cache_dir)
    return evaluate(
        [m.label for m in ensemble.members],
        results,
        [m.values for m in ensemble.members],
        ensemble.units,
        ensemble.ranges,
        ensemble.size_in_file,
        duration_s,
    )
