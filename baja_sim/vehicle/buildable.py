"""Whether a parameter set describes a car that could be built and stand on its wheels.

:func:`build_problems` returns one line per violated limit (the parameter and the limit),
an empty list for a buildable car; :func:`check_buildable` raises the first as
:class:`~baja_sim.vehicle.hardpoints.HardPointError`. The geometric checks (wishbones that
assemble over the travel, a wheel path the kernel can use, the track, the MR damper inside
its stroke at rest, a wheel that reaches the ground) are the model's own build errors; the
limits of :class:`BuildLimits` add the ranges a Baja-class car keeps (static sag, roll
centre, front-view instant centre), for identification to reject what cannot be built.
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


def build_problems(params: VehicleParams, limits: BuildLimits | None = None) -> list[str]:
    """One line per violated limit (parameter and limit); [] for a buildable car."""
    lim = limits or BuildLimits()
    try:
        fig = static_figures(params)
    except BajaError as exc:
        return [str(exc)]
    out = []
    for k, axle in ((0, "front"), (2, "rear")):
        where = f"{axle} axle"
        if not lim.sag_min <= fig.sag[k] <= lim.sag_max:
            out.append(
                f"{where}: static sag {fig.sag[k] * 100:.1f} % of the unit stroke; expected "
                f"{lim.sag_min * 100:.0f}-{lim.sag_max * 100:.0f} % (spring.precharge_{axle}_pa, installation)"
            )
        if not lim.roll_centre_min_m <= fig.roll_centre_m[k] <= lim.roll_centre_max_m:
            out.append(
                f"{where}: static roll centre {fig.roll_centre_m[k]:.3f} m above the ground; expected "
                f"{lim.roll_centre_min_m}..{lim.roll_centre_max_m} m"
            )
        if math.isfinite(fig.ic_height_m[k]) and fig.ic_height_m[k] > lim.ic_height_max_m:
            out.append(
                f"{where}: front-view instant centre {fig.ic_height_m[k]:.2f} m above the ground; expected "
                f"at most {lim.ic_height_max_m} m"
            )
        if fig.swing_arm_m[k] < lim.swing_arm_min_m:
            out.append(
                f"{where}: front-view swing arm {fig.swing_arm_m[k]:.2f} m; expected at least "
                f"{lim.swing_arm_min_m} m (camber gain at most {math.degrees(1.0 / lim.swing_arm_min_m):.0f} deg/m)"
            )
    return out


def check_buildable(params: VehicleParams, limits: BuildLimits | None = None) -> None:
    """Raise :class:`HardPointError` with the first problem of :func:`build_problems`."""
    problems = build_problems(params, limits)
    if problems:
        raise HardPointError(problems[0])
