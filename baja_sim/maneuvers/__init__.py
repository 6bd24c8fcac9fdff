"""Manoeuvres of the seed (Ch. 4.4, 4.5, 5.2.2, 5.3.2) as :class:`Scenario` builders.

- :func:`ride`: straight over a road (default the measured Belgian block) at constant
  prescribed speed (the seed drove 23-26 km/h), steering fixed (Ch. 5.2.2).
- :func:`bump_test`: two parallel bumps one track width apart, driven straight (Ch. 4.4.2;
  the bump geometry of Fig. 4-28 is not in the text: helper road default bump).
- :func:`single_lane_change`: open-loop rack sine, 20 mm amplitude, 1.80 s period, flat
  road (Ch. 5.3.2; ISO 3888-1 4 m offset).
- :func:`slalom`: 5 cones 7.5 m apart, sinusoidal path through the cone positions, followed
  by the pure-pursuit driver (Ch. 4.5.2, Simulation 2: constant 27 rad/s rear wheel speed).
- :func:`double_lane_change`: ISO 3888-1 track (sections 15/30/25/25/15 m, lateral offset
  from the lane widths for the 1.51 m vehicle width), path following (seed: future work).

Speeds are prescribed as the forward speed [m/s] from which the rear axle spin follows.
Every manoeuvre starts in static equilibrium at its initial speed (no ramp).
"""

from __future__ import annotations

import numpy as np

from baja_control.errors import ModelInputError
from baja_control.names import Scenario as ScenarioName
from baja_sim.maneuvers.scenario import Course, Path, Scenario, constant

__all__ = [
    "Course",
    "Path",
    "Scenario",
    "constant",
    "ride",
    "bump_test",
    "single_lane_change",
    "slalom",
    "double_lane_change",
    "handling",
    "MANEUVERS",
    "VEHICLE_WIDTH_M",
]

#: Seed Ch. 5.3.2: vehicle width used for the ISO 3888-1 lanes.
VEHICLE_WIDTH_M = 1.51
#: Seed Ch. 5.3.2: lateral offset of the single lane change, from ISO 3888-1 [m].
LANE_OFFSET_M = 4.0
#: Lane length drawn before and after the single lane change (ISO 3888-1 section length) [m].
LANE_LENGTH_M = 15.0


def _gate(x_m: float, y_centre_m: float, width_m: float) -> list[tuple[float, float]]:
    """The two cones of a lane gate at ``x_m``: the lane's edges either side of its centre."""
    return [(x_m, y_centre_m - 0.5 * width_m), (x_m, y_centre_m + 0.5 * width_m)]


def _lanes(sections: list[tuple[float, float, float, float]]) -> tuple[tuple[float, float], ...]:
    """Cones at the start and end of each lane section (x start, x end, y centre, width) [m]."""
    cones: list[tuple[float, float]] = []
    for x0, x1, y, w in sections:
        cones += _gate(x0, y, w) + _gate(x1, y, w)
    return tuple(cones)


def path_course(path: Path, cones: tuple[tuple[float, float], ...], description: str) -> Course:
    """The course of a path-following manoeuvre: its cones and the path as the reference line."""
    x = path.x0_m + path.dx_m * np.arange(path.y_m.size)
    return Course(cones, x, path.y_m.copy(), description)


MANEUVERS = ("single_lane_change", "slalom", "double_lane_change")


def _kmh(v: float) -> float:
    if not (np.isfinite(v) and 0.5 <= v <= 100.0):
        raise ModelInputError(f"speed_kmh = {v!r}; expected 0.5..100 km/h")
    return v / 3.6


def ride(
    road: str = "belgian_block",
    speed_kmh: float = 25.0,
    duration_s: float = 20.0,
    seed: int = 0,
    output_rate_hz: float = 1000.0,
) -> Scenario:
    """Straight run over ``road`` (spec as :func:`baja_sim.road.road_from_spec`)."""
    from baja_sim.road import road_from_spec

    v = _kmh(speed_kmh)
    if not (np.isfinite(duration_s) and duration_s > 0):
        raise ModelInputError(f"duration_s = {duration_s!r}; expected > 0 s")
    length = v * duration_s + 10.0
    profile = road_from_spec(road, length, seed=seed)
    return Scenario(
        name=f"ride:{road}",
        duration_s=duration_s,
        speed_mps=constant(v),
        road=profile,
        output_rate_hz=output_rate_hz,
        seed=seed,
        description=f"straight, {speed_kmh:g} km/h, steering fixed, road {road}",
    )


def bump_test(speed_kmh: float = 15.0, duration_s: float = 6.0, output_rate_hz: float = 1000.0) -> Scenario:
    """Two parallel bumps (both tracks) driven straight, seed Ch. 4.4.2."""
    from baja_sim.road import bump_road

    v = _kmh(speed_kmh)
    profile = bump_road(positions_m=(5.0,), road_length_m=max(v * duration_s + 10.0, 20.0), tracks="both")
    return Scenario(
        name="bump",
        duration_s=duration_s,
        speed_mps=constant(v),
        road=profile,
        output_rate_hz=output_rate_hz,
        description=f"bump test at {speed_kmh:g} km/h",
    )


def single_lane_change(
    speed_kmh: float = 25.0,
    amplitude_m: float = 0.020,
    period_s: float = 1.80,
    start_s: float = 1.0,
    duration_s: float = 6.0,
    output_rate_hz: float = 1000.0,
) -> Scenario:
    """One full rack sine (left first), seed Ch. 5.3.2, flat road, open loop.

    Its course (drawn, not followed: the steering is open loop) is the seed's 4 m lane offset
    (ISO 3888-1, vehicle width 1.51 m): an entry lane ending where the steer begins and a
    target lane 4 m to the left starting where it ends, each :data:`LANE_LENGTH_M` long (the
    entry lane no further back than the car's start), with
    the ISO 3888-1 widths of sections 1 (1.1 b + 0.25) and 3 (b + 1); the reference line
    runs from the entry lane's centre to the target lane's. The lanes' positions along x are
    this drawing's (the seed states the offset only).
    """
    v = _kmh(speed_kmh)
    b = VEHICLE_WIDTH_M
    x_in, x_out = v * start_s, v * (start_s + period_s)
    x_entry = max(0.0, x_in - LANE_LENGTH_M)  # the car starts at x = 0
    course = Course(
        _lanes([(x_entry, x_in, 0.0, 1.1 * b + 0.25), (x_out, x_out + LANE_LENGTH_M, LANE_OFFSET_M, b + 1)]),
        np.array([x_entry, x_in, x_out, x_out + LANE_LENGTH_M]),
        np.array([0.0, 0.0, LANE_OFFSET_M, LANE_OFFSET_M]),
        f"ISO 3888-1 lanes, {LANE_OFFSET_M:g} m offset",
    )

    def rack(t: np.ndarray) -> np.ndarray:
        tau = (np.asarray(t) - start_s) / period_s
        on = (tau >= 0.0) & (tau <= 1.0)
        return np.where(on, amplitude_m * np.sin(2.0 * np.pi * tau), 0.0)

    return Scenario(
        name="single_lane_change",
        duration_s=duration_s,
        speed_mps=constant(v),
        rack_m=rack,
        output_rate_hz=output_rate_hz,
        description=f"rack sine {amplitude_m * 1e3:g} mm, {period_s:g} s, {speed_kmh:g} km/h",
        course=course,
    )


def _smoothstep(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * u)


#: The slalom's cones (seed Ch. 4.5.2): count, spacing [m], x of the first [m], on y = 0.
SLALOM_CONES = 5
SLALOM_SPACING_M = 7.5
SLALOM_FIRST_CONE_M = 15.0


def slalom_cones(
    n_cones: int = SLALOM_CONES, spacing_m: float = SLALOM_SPACING_M, first_cone_m: float = SLALOM_FIRST_CONE_M
) -> tuple[tuple[float, float], ...]:
    """The cone line of the slalom in odom (x, y) [m]."""
    return tuple((first_cone_m + k * spacing_m, 0.0) for k in range(n_cones))


def slalom_path(
    n_cones: int = SLALOM_CONES,
    spacing_m: float = SLALOM_SPACING_M,
    first_cone_m: float = SLALOM_FIRST_CONE_M,
    amplitude_m: float = 1.0,
    lookahead_m: float = 2.5,
) -> Path:
    """Sine through the cone line, extreme beside each cone, eased in and out over half a
    spacing (seed Ch. 4.5.2: 'a sinusoidal curve through the cone locations')."""
    ds = 0.05
    x = np.arange(0.0, first_cone_m + (n_cones + 3) * spacing_m, ds)
    phase = (x - first_cone_m) / spacing_m  # cones at integer phase
    y = amplitude_m * np.cos(np.pi * phase)
    start = first_cone_m - spacing_m
    end = first_cone_m + (n_cones - 1) * spacing_m + spacing_m
    w = _smoothstep((x - start) / (0.5 * spacing_m)) * (
        1.0 - _smoothstep((x - (end - 0.5 * spacing_m)) / (0.5 * spacing_m))
    )
    return Path(0.0, ds, y * w, lookahead_m)


def slalom(speed_kmh: float | None = None, output_rate_hz: float = 1000.0, lookahead_m: float = 2.5) -> Scenario:
    """5 cones 7.5 m apart, path-following driver; default speed 27 rad/s x 0.264 m (seed)."""
    v = _kmh(speed_kmh) if speed_kmh is not None else 27.0 * 0.2637
    path = slalom_path(lookahead_m=lookahead_m)
    length = path.x0_m + path.dx_m * (path.y_m.size - 1)
    return Scenario(
        name="slalom",
        duration_s=(length - 5.0) / v,
        speed_mps=constant(v),
        path=path,
        output_rate_hz=output_rate_hz,
        description=f"slalom 5 cones x 7.5 m at {v * 3.6:.1f} km/h",
        course=path_course(path, slalom_cones(), "5 cones, 7.5 m apart"),
    )


#: Where the double lane change's track begins on the path's x [m] (a lead-in before it).
DLC_LEAD_M = 10.0


def double_lane_change_cones(vehicle_width_m: float = VEHICLE_WIDTH_M) -> tuple[tuple[float, float], ...]:
    """ISO 3888-1 cone gates in odom (x, y) [m]: entry lane (15 m, width 1.1 b + 0.25), side lane
    (25 m from 45 m, width b + 1, at the lane offset of :func:`double_lane_change_path`), exit
    lane (15 m from 95 m, width 1.3 b + 0.25)."""
    b = vehicle_width_m
    offset = (1.1 * b + 0.25) / 2.0 + 1.0 + (b + 1.0) / 2.0
    lead = DLC_LEAD_M
    return _lanes(
        [
            (lead, lead + 15.0, 0.0, 1.1 * b + 0.25),
            (lead + 45.0, lead + 70.0, offset, b + 1.0),
            (lead + 95.0, lead + 110.0, 0.0, 1.3 * b + 0.25),
        ]
    )


def double_lane_change_path(vehicle_width_m: float = VEHICLE_WIDTH_M, lookahead_m: float = 5.0) -> Path:
    """ISO 3888-1 centre line: 15 m entry lane, 30 m offset transition, 25 m side lane,
    25 m transition back, 15 m exit (+ run-out). Offset between the lane centre lines =
    (1.1 b + 0.25)/2 + 1 + (b + 1)/2 (lane widths of sections 1 and 3, 1 m between them)."""
    b = vehicle_width_m
    offset = (1.1 * b + 0.25) / 2.0 + 1.0 + (b + 1.0) / 2.0
    ds = 0.05
    lead = DLC_LEAD_M
    x = np.arange(0.0, lead + 15 + 30 + 25 + 25 + 15 + 30.0, ds)
    xs = x - lead
    up = _smoothstep((xs - 15.0) / 30.0)
    down = _smoothstep((xs - 70.0) / 25.0)
    return Path(0.0, ds, offset * (up - down), lookahead_m)


def double_lane_change(speed_kmh: float = 25.0, output_rate_hz: float = 1000.0, lookahead_m: float = 5.0) -> Scenario:
    v = _kmh(speed_kmh)
    path = double_lane_change_path(lookahead_m=lookahead_m)
    length = path.dx_m * (path.y_m.size - 1)
    return Scenario(
        name="double_lane_change",
        duration_s=(length - 15.0) / v,
        speed_mps=constant(v),
        path=path,
        output_rate_hz=output_rate_hz,
        description=f"ISO 3888-1 double lane change at {speed_kmh:g} km/h",
        course=path_course(path, double_lane_change_cones(), "ISO 3888-1 double lane change"),
    )


def handling(maneuver: str, speed_kmh: float | None = None, output_rate_hz: float = 1000.0) -> Scenario:
    """Build a handling manoeuvre by name (one of MANEUVERS)."""
    if maneuver == ScenarioName.SINGLE_LANE_CHANGE:
        return single_lane_change(25.0 if speed_kmh is None else speed_kmh, output_rate_hz=output_rate_hz)
    if maneuver == ScenarioName.SLALOM:
        return slalom(speed_kmh, output_rate_hz=output_rate_hz)
    if maneuver == ScenarioName.DOUBLE_LANE_CHANGE:
        return double_lane_change(25.0 if speed_kmh is None else speed_kmh, output_rate_hz=output_rate_hz)
    raise ModelInputError(f"maneuver {maneuver!r}; expected one of {list(MANEUVERS)}")
