"""Whether a parameter set describes a car that could be built and stand on its wheels.

:func:`build_problems` returns one line per violated limit (the parameter and the limit),
an empty list for a buildable car; :func:`check_buildable` raises the first as
:class:`~baja_sim.vehicle.hardpoints.HardPointError`. The geometric checks (wishbones that
assemble over the travel, a wheel path the kernel can use, the track, the MR damper inside
its stroke at rest, a wheel that reaches the ground) are the model's own build errors; the
limits of :class:`BuildLimits` add the ranges a Baja-class car keeps (static sag, roll
centre, front-view instant centre inside the car's track, the MR damper's 73 mm stroke over
the unit's whole travel, the steering arm the rack acts on), for identification to reject
what cannot be built. :func:`limit_violations` gives each violated limit with its excess in
units of a tolerance (a measure of how far the set is from buildable, for an optimiser to
rank the unbuildable ones).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import BajaError
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.hardpoints import HardPointError
from baja_sim.vehicle_params import VehicleParams


@dataclass(frozen=True)
class BuildLimits:
    """Ranges a buildable Baja-class corner keeps (per axle, at rest)."""

    sag_min: float = 0.20  # static unit compression / stroke [1]: ride practice 20-45 %
    sag_max: float = 0.45
    roll_centre_min_m: float = -0.10  # static roll-centre height above the ground [m]
    roll_centre_max_m: float = 0.40
    ic_height_max_m: float = 1.0  # front-view instant centre above the ground [m]
    swing_arm_min_m: float = 0.5  # lateral distance wheel centre -> instant centre [m]
    #: the front-view instant centre inside the car's track: at most this many track widths
    #: inboard of its wheel (1.0: not beyond the opposite wheel; parallel wishbones fail)
    swing_arm_max_tracks: float = 1.0
    #: hard points: the MR damper's ends within this of its stroke's ends while the unit
    #: travels its whole stroke (the unit's stops, not the MR damper's, end the travel) [m]
    mr_stroke_margin_m: float = 0.002
    #: hard points: |steering.steering_arm_m - the tie-rod arm of hard_points_front| [m]
    steering_arm_tolerance_m: float = 0.005


@dataclass(frozen=True)
class Violation:
    """One violated limit: the one-line message and its excess in units of ``scale`` (> 0)."""

    line: str
    excess: float


@dataclass(frozen=True)
class StaticFigures:
    """The figures the limits are checked on, per corner [FL, FR, RL, RR]."""

    sag: np.ndarray  # [1]
    roll_centre_m: np.ndarray  # [m]; swing-arm model: the configured values
    ic_height_m: np.ndarray  # [m]; nan where the wishbones are parallel or not modelled
    swing_arm_m: np.ndarray  # [m]; inf where the wishbones are parallel


def static_figures(params: VehicleParams) -> StaticFigures:
    """Build the model (its errors propagate) and read the static figures."""
    from baja_sim.vehicle.model import build_model

    m = build_model(params)
    P = m.P
    s = m.static_travel_m
    sag = np.array([K.installation(i, s[i], P)[1] for i in range(4)]) / params.spring.stroke_m
    if P[K.P_KINTAB] > 0.5:
        rc = P[K.P_RCSTAT : K.P_RCSTAT + 4].copy()
        ic_h = np.full(4, math.nan)
        arm = np.full(4, math.inf)
        from baja_sim.vehicle.model import pack_hard_points

        centre = P[K.P_R0] - m.static_corner_load_n / P[K.P_KT]
        tables = pack_hard_points(np.zeros(K.N_PARAM), params, centre)
        for i, tab in enumerate(tables):
            ground = tab.at("z", s[i]) - centre[i]  # design-frame height of the ground at rest
            icy, icz = tab.at("ic_y", s[i]), tab.at("ic_z", s[i])
            if math.isfinite(icy):
                ic_h[i] = icz - ground
                arm[i] = abs(tab.at("y", s[i]) - icy)
    else:
        kin = params.suspension
        rc = np.array([kin.roll_centre_height_front_m] * 2 + [kin.roll_centre_height_rear_m] * 2)
        gains = np.radians([kin.camber_gain_front_deg_per_m] * 2 + [kin.camber_gain_rear_deg_per_m] * 2)
        arm = np.where(gains > 0, 1.0 / np.where(gains > 0, gains, 1.0), math.inf)
        half = np.abs(P[K.P_HY : K.P_HY + 4])
        finite = np.isfinite(arm)
        ic_h = np.full(4, math.nan)
        ic_h[finite] = rc[finite] * arm[finite] / half[finite]
    return StaticFigures(sag, rc, ic_h, arm)


def _excess(value: float, lo: float, hi: float, scale: float) -> float:
    return max(lo - value, value - hi, 0.0) / scale


def limit_violations(params: VehicleParams, limits: BuildLimits | None = None) -> list[Violation]:
    """Every violated limit with its excess; [] for a buildable car. A set the model cannot
    build at all (linkage that does not assemble, no static position) is one violation of
    excess 100 with the model's own message."""
    lim = limits or BuildLimits()
    try:
        fig = static_figures(params)
    except BajaError as exc:
        return [Violation(str(exc), 100.0)]
    hard = params.suspension.kinematics_model == "hard_points"
    out = []
    for k, axle in ((0, "front"), (2, "rear")):
        where = f"{axle} axle"
        hp = f"hard_points_{axle}"
        track = params.geometry.track_front_m if k == 0 else params.geometry.track_rear_m
        sag_fix = (
            f"{hp}.unit_arm_m / unit_body_m, spring.precharge_{axle}_pa"
            if hard
            else (f"spring.precharge_{axle}_pa, installation")
        )
        e = _excess(fig.sag[k], lim.sag_min, lim.sag_max, 0.05)
        if e > 0:
            out.append(
                Violation(
                    f"{where}: static sag {fig.sag[k] * 100:.1f} % of the unit stroke; expected "
                    f"{lim.sag_min * 100:.0f}-{lim.sag_max * 100:.0f} % ({sag_fix})",
                    e,
                )
            )
        rc_fix = f" ({hp}.upper_inner_m / lower_inner_m)" if hard else " (suspension.roll_centre_height_" + axle + "_m)"
        e = _excess(fig.roll_centre_m[k], lim.roll_centre_min_m, lim.roll_centre_max_m, 0.05)
        if e > 0:
            out.append(
                Violation(
                    f"{where}: static roll centre {fig.roll_centre_m[k]:.3f} m above the ground; expected "
                    f"{lim.roll_centre_min_m}..{lim.roll_centre_max_m} m{rc_fix}",
                    e,
                )
            )
        if math.isfinite(fig.ic_height_m[k]) and fig.ic_height_m[k] > lim.ic_height_max_m:
            out.append(
                Violation(
                    f"{where}: front-view instant centre {fig.ic_height_m[k]:.2f} m above the ground; expected "
                    f"at most {lim.ic_height_max_m} m{rc_fix}",
                    (fig.ic_height_m[k] - lim.ic_height_max_m) / 0.1,
                )
            )
        if fig.swing_arm_m[k] < lim.swing_arm_min_m:
            out.append(
                Violation(
                    f"{where}: front-view swing arm {fig.swing_arm_m[k]:.2f} m; expected at least "
                    f"{lim.swing_arm_min_m} m (camber gain at most {math.degrees(1.0 / lim.swing_arm_min_m):.0f} "
                    f"deg/m){rc_fix}",
                    (lim.swing_arm_min_m - fig.swing_arm_m[k]) / 0.1,
                )
            )
        arm_max = lim.swing_arm_max_tracks * track
        if hard and not fig.swing_arm_m[k] <= arm_max:
            arm = fig.swing_arm_m[k]
            out.append(
                Violation(
                    f"{where}: front-view instant centre {arm:.2f} m inboard of the wheel; expected inside the "
                    f"car's track, at most {arm_max:.2f} m (geometry.track_{axle}_m){rc_fix}",
                    (min(arm, 10.0 * arm_max) - arm_max) / 0.1,
                )
            )
    if hard:
        out += _mr_stroke_violations(params, lim) + _steering_arm_violations(params, lim)
    return out


def _mr_stroke_violations(params: VehicleParams, lim: BuildLimits) -> list[Violation]:
    """The MR damper inside its stroke while the unit travels from full droop to full bump."""
    from baja_sim.vehicle.model import build_model, pack_hard_points

    m = build_model(params)
    centre = m.P[K.P_R0] - m.static_corner_load_n / m.P[K.P_KT]
    tables = pack_hard_points(np.zeros(K.N_PARAM), params, centre)
    out = []
    for k, axle in ((0, "front"), (2, "rear")):
        tab = tables[k]
        s_bump = float(np.interp(tab.unit_stroke, tab.unit_compression, tab.s))
        lo, hi = tab.at("mr_compression", 0.0), tab.at("mr_compression", s_bump)
        stroke, tol = tab.mr_stroke, lim.mr_stroke_margin_m
        if lo < -tol or hi > stroke + tol:
            out.append(
                Violation(
                    f"hard_points_{axle}.mr_body_m / mr_arm_m: the MR damper runs from {lo * 1e3:.1f} to "
                    f"{hi * 1e3:.1f} mm compression over the unit's {tab.unit_stroke * 1e3:.0f} mm stroke; expected "
                    f"within its 0..{stroke * 1e3:.0f} mm (suspension.mr_stroke_m, {tol * 1e3:.0f} mm margin)",
                    (max(-tol - lo, hi - stroke - tol, 0.0)) / 0.005,
                )
            )
    return out


def _steering_arm_violations(params: VehicleParams, lim: BuildLimits) -> list[Violation]:
    """The rack acts on the tie-rod arm of the front hard points: steering_arm_m must be it."""
    hp = params.hard_points_front
    kingpin_x = 0.5 * (hp.upper_outer_m[0] + hp.lower_outer_m[0])
    arm = abs(hp.tie_outer_m[0] - kingpin_x)
    given = params.steering.steering_arm_m
    if abs(given - arm) > lim.steering_arm_tolerance_m:
        return [
            Violation(
                f"steering.steering_arm_m = {given:.4f} m; expected the front hard points' tie-rod arm "
                f"{arm:.4f} m (hard_points_front.tie_outer_m x from the ball joints) within "
                f"{lim.steering_arm_tolerance_m * 1e3:.0f} mm",
                (abs(given - arm) - lim.steering_arm_tolerance_m) / 0.005,
            )
        ]
    return []


def build_problems(params: VehicleParams, limits: BuildLimits | None = None) -> list[str]:
    """One line per violated limit (parameter and limit); [] for a buildable car."""
    return [v.line for v in limit_violations(params, limits)]


def check_buildable(params: VehicleParams, limits: BuildLimits | None = None) -> None:
    """Raise :class:`HardPointError` with the first problem of :func:`build_problems`."""
    problems = build_problems(params, limits)
    if problems:
        raise HardPointError(problems[0])
