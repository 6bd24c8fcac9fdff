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
undecided), :class:`Measurement` names the test on the car that decides it (sensor, test, the
figure and its threshold, the ensemble's prediction) and the fitted parameter whose value
moves the figure most across the members (rank correlation), where its verdict flips and how
to measure it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from baja_sim.studies.report.dissertation import value
from baja_sim.studies.report.member_runs import SubGrid
from baja_sim.studies.report.records import Record, Results, at, best, fmt, has, spearman

#: A heading change above this [deg] in the lane change is a spin (the dissertation's softest
#: setting, 20 %, turns the car 50 deg).
SPIN_YAW_DEG = 90.0
CORNERS = ("FL", "FR", "RL", "RR")
#: Members needed before a rank correlation names a deciding parameter.
MIN_MEMBERS_FOR_PARAMETER = 4

_SLC = "single_lane_change"
#: The grid the conclusions and the held-out table read, per member (44 runs: 35 rides, 9 lane changes).
CONCLUSION_GRID: tuple[SubGrid, ...] = (
    SubGrid("ride_passive", "ride", "skyhook", (0.0,), (0.0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)),
    SubGrid("ride_skyhook", "ride", "skyhook", (200.0, 400.0, 800.0, 1200.0, 1600.0, 2400.0, 4000.0), (0.0, 0.075)),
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


@dataclass(frozen=True)
class DecidingParameter:
    """The fitted parameter whose member values go with the figure most (Spearman ``rank_correlation``
    over ``n_members``); ``flips_at``: where a straight line through (value, figure) crosses the
    threshold, None if outside the plausible range; ``holds_when``: 'above' / 'below' that value;
    ``line_holds_in_range``: with no crossing in the range, whether the line holds all over it."""

    key: str
    unit: str
    rank_correlation: float
    n_members: int
    flips_at: float | None
    holds_when: str
    plausible_range: tuple[float, float]
    how_to_measure: str
    line_holds_in_range: bool | None = None


@dataclass(frozen=True)
class Measurement:
    """What settles a conclusion on the car: the direct ``test`` and the ``parameter`` that decides it."""

    test: str
    parameter: DecidingParameter | None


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
class HeldOutRow:
    """One figure of the dissertation beside the identified car's and the ensemble's spread."""

    quantity: str
    controlled: bool  # a controlled result (held out of the fit); False: a passive reference
    dissertation: float
    identified: float
    spread: Spread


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
    s = best(res["ride_skyhook"], where=lambda r: r["gain"] > 0.0)
    ratio = s["weighted_rms_wb"] / p["weighted_rms_wb"]
    return MemberVerdict(
        label,
        bool(ratio < 1.0),
        float(ratio),
        f"skyhook G {s['gain']:g} N s/m @ {s['c_fac'] * 100:g} %: Wb {fmt(s['weighted_rms_wb'])} vs best passive "
        f"{p['c_fac'] * 100:g} %: {fmt(p['weighted_rms_wb'])} m/s^2",
    )


def groundhook_ratios(gnd: Sequence[Record]) -> list[tuple[float, int, float, float]]:
    """(c_fac, wheel, RMS at G = 0, RMS at the highest gain) for every passive level and wheel [m/s^2]."""
    gmax = max(r["gain"] for r in gnd)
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
        f"falls for {falls} of {len(rows)} (wheel, passive level) pairs at G {max(r['gain'] for r in gnd):g} N s/m; "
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


# ----------------------------------------------------------------------------- what settles it

#: How a fitted parameter is measured on the car, by the first key fragment that matches.
HOW_TO_MEASURE: tuple[tuple[str, str], ...] = (
    (
        "unsprung_mass",
        (
            "weigh one corner's unsprung parts (wheel, tyre, upright, hub, brake, half the wishbones, "
            "unit and MR damper) on a scale"
        ),
    ),
    ("wheelbase", "tape between the front and rear wheel centres, wheels straight"),
    ("front_axle_from_front_pivot", "axle loads on four corner scales with the driver aboard (the CoM's position)"),
    (
        "lever_ratio",
        (
            "jack the wheel through its travel with the spring unit's valve open and read wheel travel "
            "against the string pot on the damper (ratio = damper stroke / wheel travel)"
        ),
    ),
    ("ratio_gradient", "the same jacking test, the slope of the stroke/travel ratio over the travel"),
    ("inclination", "inclinometer on the unit's body at ride height, angle to the vertical"),
    (
        "roll_centre",
        (
            "the wishbones' pivot and ball-joint points from the chassis datum (tape and plumb line or a "
            "measuring arm); the roll centre follows from them"
        ),
    ),
    ("camber_gain", "inclinometer on the wheel while jacking it 50 mm up and down from ride height"),
    ("hard_point", "the point's coordinates from the chassis datum (tape and plumb line or a measuring arm)"),
    (
        "passive_damper",
        (
            "the passive damper on a damper dynamometer: 0.08 m sinusoids, 0.01-2 Hz (the dissertation's "
            "Ch. 4 characterisation), force against velocity"
        ),
    ),
    ("gas_column", "the spring unit on a press: force against compression at the 6 / 5 bar pre-charge"),
    ("polytropic", "the spring unit on a press, slow and fast strokes: the exponent from the force-compression loops"),
    ("spring", "the spring unit on a press: force against compression"),
    ("steering", "road-wheel angle (turntable or angle gauge) against rack travel (the rack string pot)"),
    ("tyre", "tyre drop test and a press test of the tyre: vertical stiffness and decay"),
    ("mass", "corner scales"),
)


def how_to_measure(key: str) -> str:
    for fragment, text in HOW_TO_MEASURE:
        if fragment in key:
            return text
    return f"measure {key} on the car"


def deciding_parameter(
    figures: Sequence[float],
    values: Sequence[Mapping[str, float]],
    units: Mapping[str, str],
    ranges: Mapping[str, tuple[float, float]],
    threshold: float,
    holds_below: bool,
) -> DecidingParameter | None:
    """The fitted key whose member values rank-correlate most with the members' figures (None with
    fewer than :data:`MIN_MEMBERS_FOR_PARAMETER` finite figures or no parameter that varies)."""
    ok = [i for i, f in enumerate(figures) if math.isfinite(f)]
    if len(ok) < MIN_MEMBERS_FOR_PARAMETER or not units:
        return None
    y = np.array([figures[i] for i in ok])
    scored = []
    for key in units:
        x = np.array([values[i][key] for i in ok])
        if np.ptp(x) > 0:
            scored.append((abs(spearman(list(x), list(y))), spearman(list(x), list(y)), key, x))
    if not scored:
        return None
    _, rho, key, x = max(scored, key=lambda s: s[0])
    slope, icpt = np.polyfit(x, y, 1)
    lo, hi = ranges[key]
    flips = (threshold - icpt) / slope if slope != 0 else math.nan
    # holds below the threshold: with a rising line the figure is below it for values under the crossing
    when = "below" if (slope > 0) == holds_below else "above"
    inside = bool(lo <= flips <= hi)
    mid = slope * 0.5 * (lo + hi) + icpt
    return DecidingParameter(
        key,
        units[key],
        float(rho),
        len(ok),
        float(flips) if inside else None,
        when,
        (float(lo), float(hi)),
        how_to_measure(key),
        None if inside else bool(mid < threshold if holds_below else mid > threshold),
    )


_TESTS = {
    "skyhook": (
        "ride test on the Belgian paving at 23-26 km/h, steering fixed (Ch. 4); BS 6841 Wb from the body's vertical "
        "accelerometer at the centre of mass, 20 Hz low-pass; one run at the best passive c_fac, one with skyhook on "
        "the MR dampers at the best gain; it holds if Wb(skyhook) / Wb(best passive) < 1 by more than the "
        "run-to-run scatter"
    ),
    "groundhook": (
        "the same ride test with the four wheels' vertical accelerometers (RMS, 20 Hz low-pass), groundhook at "
        "G 0 and 4000 N s/m at each passive level; it holds if every wheel's RMS falls (ratio < 1 on all four)"
    ),
    "yaw": (
        "the single lane change (rack sine 20 mm, 1.80 s, 25 km/h, flat; the rack string pot checks the input), the "
        "gyroscope's peak yaw rate with the passive damping at 100 % and at 20 %; it holds if the 20 % peak is the "
        "higher without the car spinning"
    ),
}


def _measurement(kind: str, c: Conclusion, ens_values: Sequence[Mapping[str, float]], units, ranges) -> Measurement:
    sp = c.spread
    test = (
        f"{_TESTS[kind]} (the dissertation: {c.dissertation_figure:.3g}; this ensemble predicts "
        f"{fmt(sp.low)}..{fmt(sp.high)}, threshold {c.threshold:g})"
    )
    figs = [m.figure for m in c.members]
    return Measurement(test, deciding_parameter(figs, ens_values, units, ranges, c.threshold, c.holds_below))


def evaluate(
    labels: Sequence[str],
    results: Sequence[Results],
    values: Sequence[Mapping[str, float]],
    units: Mapping[str, str],
    ranges: Mapping[str, tuple[float, float]],
    members_in_file: int,
    duration_s: float,
) -> ConclusionsReport:
    """The three conclusions and the held-out table from each member's :data:`CONCLUSION_GRID` results
    (the first member: the identified set)."""
    specs = (
        (
            "skyhook",
            "skyhook beats the best passive setting",
            "Ch. 5.2.2.1: best skyhook (G 1200, c_fac 0) Wb 0.8827 vs best passive (7.5 %) 0.9533 m/s^2",
            "Wb best skyhook / Wb best passive [1]",
            1.0,
            True,
            value("skyhook_opt_wb") / value("passive_opt_wb"),
            skyhook_verdict,
        ),
        (
            "groundhook",
            "groundhook lowers every wheel's acceleration at every passive level",
            (
                "Ch. 5.2.2.2: 'for all passive damping levels, introduction of more damping by addition of groundhook "
                "control results in less vertical motion of the wheels'; rear right 31.25 -> 29 m/s^2 at full passive"
            ),
            "largest wheel RMS ratio, G 4000 / G 0, over wheels and passive levels [1]",
            1.0,
            True,
            value("groundhook_full_4000_wheel_rr") / value("wheel_rr_baseline"),
            groundhook_verdict,
        ),
        (
            "yaw",
            "less passive damping, more yaw rate in the lane change",
            (
                "Ch. 5.3.2.1: peak yaw rate 62 deg/s at 100 % c_fac, 88 deg/s at 20 % (no differential: rear lift-off "
                "gives oversteer)"
            ),
            "peak yaw rate 20 % / 100 % [1]",
            1.0,
            False,
            value("slc_20_yaw_rate") / value("slc_baseline_yaw_rate"),
            yaw_verdict,
        ),
    )
    out = []
    for kind, name, statement, fig_name, thr, below, diss, verdict in specs:
        mv = tuple(verdict(r, lab) for lab, r in zip(labels, results))
        c = Conclusion(
            name, statement, fig_name, thr, below, diss, mv, Spread.of([m.figure for m in mv]), status(mv), None
        )
        if c.status != "holds":
            c = _replace_measurement(c, _measurement(kind, c, values, units, ranges))
        out.append(c)
    return ConclusionsReport(tuple(out), held_out_rows(results), tuple(labels), members_in_file, duration_s)


def _replace_measurement(c: Conclusion, m: Measurement) -> Conclusion:
    from dataclasses import replace

    return replace(c, measurement=m)


# ----------------------------------------------------------------------------- held-out table


def _held_out_defs() -> list[tuple[str, bool, float, Any]]:
    def sky(r: Results) -> Record:
        return best(r["ride_skyhook"], where=lambda x: x["gain"] > 0.0)

    def gnd0(r: Results) -> Record:
        return best(r["ride_groundhook"], where=lambda x: x["gain"] > 0.0 and x["c_fac"] == 0.0)

    return [
        ("best skyhook Wb [m/s^2]", True, value("skyhook_opt_wb"), lambda r: sky(r)["weighted_rms_wb"]),
        ("best skyhook gain [N s/m]", True, value("skyhook_opt_gain"), lambda r: sky(r)["gain"]),
        ("best skyhook c_fac [%]", True, 100 * value("skyhook_opt_c_fac"), lambda r: 100 * sky(r)["c_fac"]),
        (
            "skyhook 1200 @ 0 % Wb [m/s^2]",
            True,
            value("skyhook_opt_wb"),
            lambda r: at(r["ride_skyhook"], 0.0, 1200.0)["weighted_rms_wb"],
        ),
        (
            "RR wheel RMS at the best skyhook [m/s^2]",
            True,
            value("wheel_rr_skyhook_opt"),
            lambda r: sky(r)["wheel_rms_lp20hz"][3],
        ),
        ("groundhook optimum @ 0 % Wb [m/s^2]", True, value("groundhook_opt_wb"), lambda r: gnd0(r)["weighted_rms_wb"]),
        ("groundhook optimum @ 0 % G [N s/m]", True, value("groundhook_opt_gain"), lambda r: gnd0(r)["gain"]),
        (
            "full passive + groundhook 4000: body Wb [m/s^2]",
            True,
            value("groundhook_full_4000_wb"),
            lambda r: at(r["ride_groundhook"], 1.0, 4000.0)["weighted_rms_wb"],
        ),
        (
            "full passive + groundhook 4000: RR wheel RMS [m/s^2]",
            True,
            value("groundhook_full_4000_wheel_rr"),
            lambda r: at(r["ride_groundhook"], 1.0, 4000.0)["wheel_rms_lp20hz"][3],
        ),
        (
            "lane change 50 % + skyhook 8000: contact loss, sum of 4 [%]",
            True,
            6.0,
            lambda r: float(sum(at(r["slc_skyhook"], 0.5, 8000.0)["contact_loss_pct"])),
        ),
        (
            "best passive Wb [m/s^2]",
            False,
            value("passive_opt_wb"),
            lambda r: best(r["ride_passive"])["weighted_rms_wb"],
        ),
        (
            "best passive c_fac [%]",
            False,
            100 * value("passive_opt_c_fac"),
            lambda r: 100 * best(r["ride_passive"])["c_fac"],
        ),
        (
            "lane change 100 %: peak yaw rate [deg/s]",
            False,
            value("slc_baseline_yaw_rate"),
            lambda r: at(r["slc_skyhook"], 1.0, 0.0)["yaw_rate_max_deg_s"],
        ),
        (
            "lane change 20 %: peak yaw rate [deg/s]",
            False,
            value("slc_20_yaw_rate"),
            lambda r: at(r["slc_skyhook"], 0.2, 0.0)["yaw_rate_max_deg_s"],
        ),
    ]


def held_out_rows(results: Sequence[Results]) -> tuple[HeldOutRow, ...]:
    rows = []
    for quantity, controlled, diss, f in _held_out_defs():
        vals = [float(f(r)) for r in results]
        rows.append(HeldOutRow(quantity, controlled, float(diss), vals[0], Spread.of(vals)))
    return tuple(rows)


def run_conclusions(ensemble: Any, duration_s: float = 20.0, progress: Any = None) -> ConclusionsReport:
    """:data:`CONCLUSION_GRID` for every member of ``ensemble`` (an :class:`~.ensemble.Ensemble`),
    then :func:`evaluate`."""
    from baja_sim.studies.report.member_runs import run_grid

    results = run_grid(ensemble.params, CONCLUSION_GRID, duration_s=duration_s, progress=progress)
    return evaluate(
        [m.label for m in ensemble.members],
        results,
        [m.values for m in ensemble.members],
        ensemble.units,
        ensemble.ranges,
        ensemble.size_in_file,
        duration_s,
    )
