"""What settles a conclusion on the car: the direct test, and the fitted parameter that decides it.

The test is the dissertation's own experiment on the car (its Ch. 4 instrumentation: body and
wheel accelerometers, gyroscope, string pots), with the figure to compute and its threshold.
The parameter is the fitted one whose values across the ensemble members go with the members'
figures most (Spearman rank correlation); a straight line through (value, figure) gives the value
where the verdict flips, the figure a measurement of that parameter must beat.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from baja_sim.studies.report.records import Spread, fmt, spearman

#: Members needed before a rank correlation names a deciding parameter.
MIN_MEMBERS_FOR_PARAMETER = 4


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
    (
        "unit_arm",
        (
            "the spring unit's mount on its wishbone: distance from the wishbone's inner pivot axis (tape), "
            "wheel at ride height"
        ),
    ),
    ("mr_arm", "the MR damper's mount on its wishbone: distance from the wishbone's inner pivot axis (tape)"),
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


_AXES = ("x, forward", "y, left", "z, up")


def how_to_measure(key: str) -> str:
    """How to measure the fitted ``key`` on the car; a point's coordinate ``key[i]`` names its axis (base_link)."""
    axis = ""
    if key.endswith("]") and "[" in key:
        i = key[key.rindex("[") + 1 : -1]
        if i.isdigit() and int(i) < len(_AXES):
            axis = f" (its {_AXES[int(i)]} coordinate)"
    for fragment, text in HOW_TO_MEASURE:
        if fragment in key:
            return text + axis
    return f"measure {key} on the car{axis}"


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


#: The direct test of each conclusion (by its kind) on the car.
TESTS = {
    "skyhook": (
        "ride test on the Belgian paving at 23-26 km/h, steering fixed (Ch. 4); BS 6841 Wb from the body's vertical "
        "accelerometer at the centre of mass, 20 Hz low-pass; one run at the best passive c_fac, one with skyhook on "
        "the MR dampers at the best gain; it holds if Wb(skyhook) / Wb(best passive) < 1 by more than the "
        "run-to-run scatter, and the model's Wb moves +-4 % over the test's 23-26 km/h"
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


def measurement(
    kind: str,
    figures: Sequence[float],
    dissertation_figure: float,
    threshold: float,
    holds_below: bool,
    values: Sequence[Mapping[str, float]],
    units: Mapping[str, str],
    ranges: Mapping[str, tuple[float, float]],
) -> Measurement:
    """The direct test of conclusion ``kind`` with the ensemble's prediction, and its deciding parameter."""
    sp = Spread.of(figures)
    test = (
        f"{TESTS[kind]} (the dissertation: {dissertation_figure:.3g}; this ensemble predicts "
        f"{fmt(sp.low)}..{fmt(sp.high)}, threshold {threshold:g})"
    )
    return Measurement(test, deciding_parameter(figures, values, units, ranges, threshold, holds_below))
