"""Double-wishbone kinematics from hard points against closed forms and independent
constructions, the swing-arm model as its special case, and the one-line build errors."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from baja_control.errors import BajaError, ConfigError
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.buildable import build_problems, static_figures
from baja_sim.vehicle.hardpoints import AxlePoints, HardPointError, axle_points, solve_axle
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams

R = 0.257


def _parallel(z_lo=0.17, z_up=0.36, length=0.40) -> AxlePoints:
    """Equal, parallel, horizontal wishbones (a parallelogram in front view)."""
    return AxlePoints(
        name="hp",
        lower_inner=(0.0, 0.2, z_lo),
        lower_outer=(0.0, 0.2 + length, z_lo),
        upper_inner=(0.0, 0.2, z_up),
        upper_outer=(0.0, 0.2 + length, z_up),
        tie_inner=(-0.07, 0.2, 0.25),
        tie_outer=(-0.07, 0.2 + length, 0.25),
        wheel_centre=(0.0, 0.675, R),
        unit_body=(0.0, 0.25, 0.75),
        unit_arm=(0.0, 0.45, z_up),
        unit_on_upper=True,
        mr_body=(0.0, 0.22, 0.40),
        mr_arm=(0.0, 0.30, z_lo),
        mr_on_upper=False,
        unit_extended_length=math.dist((0.25, 0.75), (0.45, z_up)) + 0.06,
        unit_stroke=0.18,
        mr_extended_length=math.dist((0.22, 0.40), (0.30, z_lo)) + 0.025,
        mr_stroke=0.073,
    )


def _base(axle: str = "front") -> AxlePoints:
    p = VehicleParams()
    hp = p.hard_points_front if axle == "front" else p.hard_points_rear
    return axle_points(hp, f"hard_points_{axle}", p.spring.stroke_m, p.suspension.mr_stroke_m)


def _design_s(tab) -> float:
    """Travel of the design pose (the wheel centre at its given height)."""
    return float(np.interp(R, tab.z, tab.s))


def test_parallel_equal_wishbones_keep_camber_and_put_the_roll_centre_on_the_ground():
    tab = solve_axle(_parallel(), R)
    # a parallelogram translates the upright: no camber change anywhere in the travel
    assert np.max(np.abs(tab.camber)) < 1e-9
    assert np.max(np.abs(tab.dcamber_ds)) < 1e-7
    # horizontal arms at the design pose: the contact point moves straight up there, so the
    # roll centre sits on the ground; the instant centre is at infinity (parallel lines)
    s0 = _design_s(tab)
    assert abs(tab.roll_centre_height(s0)) < 1e-4
    assert not math.isfinite(tab.at("ic_y", s0)) or abs(tab.at("ic_y", s0)) > 1e3
    # the wheel centre moves on a circle of the arm length about the pivots' height: track
    # change y(s) = y0 - L (1 - cos(asin(dz / L))) (closed form)
    dz = tab.z - R
    ok = np.abs(dz) < 0.35
    y_cf = 0.675 - 0.40 * (1.0 - np.cos(np.arcsin(dz[ok] / 0.40)))
    assert np.max(np.abs(tab.y[ok] - y_cf)) < 2e-4


def _ic_by_lines(pts: AxlePoints) -> tuple[float, float]:
    """Front-view instant centre at the design pose: intersection of the wishbone lines."""
    (y1, z1), (y2, z2) = pts.lower_inner[1:], pts.lower_outer[1:]
    (y3, z3), (y4, z4) = pts.upper_inner[1:], pts.upper_outer[1:]
    m1 = (z2 - z1) / (y2 - y1)
    m2 = (z4 - z3) / (y4 - y3)
    y = (z3 - z1 + m1 * y1 - m2 * y3) / (m1 - m2)
    return y, z1 + m1 * (y - y1)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_instant_centre_roll_centre_and_camber_rate_follow_the_line_intersection(axle):
    pts = _base(axle)
    tab = solve_axle(pts, R)
    s0 = _design_s(tab)
    icy, icz = _ic_by_lines(pts)
    assert tab.at("ic_y", s0) == pytest.approx(icy, abs=2e-3)
    assert tab.at("ic_z", s0) == pytest.approx(icz, abs=2e-3)
    # the contact point (on the ground below the wheel centre) turns about the IC: the line
    # contact -> IC meets the centre line at the roll centre
    yc, zc = 0.675, R - R
    rc_lines = zc + (icz - zc) * (0 - yc) / (icy - yc)
    assert tab.roll_centre_height(s0) == pytest.approx(rc_lines, abs=3e-3)
    # the upright turns about the IC: camber rate = 1 / (horizontal distance wheel centre - IC)
    assert tab.at("dcamber_ds", s0) == pytest.approx(1.0 / (0.675 - icy), rel=0.02)
    # and its figures are in the limits the defaults were laid out for: the instant centre
    # inside the track (at most 1.35 m inboard), a swing arm of at least 0.5 m
    assert 0.05 < rc_lines < 0.25
    assert 0.5 < 0.675 - icy < 1.35


def test_installation_ratios_are_the_derivative_of_the_unit_lengths():
    pts = _base("front")
    tab = solve_axle(pts, R)
    ds = np.diff(tab.s)
    ru_fd = np.diff(tab.unit_compression) / ds
    assert np.max(np.abs(ru_fd - 0.5 * (tab.unit_ratio[1:] + tab.unit_ratio[:-1]))) < 2e-3
    # full droop is where the unit is fully extended, the table spans the full stroke
    # (linear interpolation between 5 mm knots: the chord error of the curved length)
    assert tab.at("unit_compression", 0.0) == pytest.approx(0.0, abs=1e-5)
    assert np.interp(pts.unit_stroke, tab.unit_compression, tab.s) < tab.s[-1]


def test_the_swing_arm_model_is_the_special_case_at_the_static_position():
    """Swing-arm parameters set to the hard-point car's static roll centre and camber gain
    give the same wheel path tangent, rotation rate and contact motion at rest."""
    hp = VehicleParams()
    hp = hp.replace(suspension=hp.suspension.replace(kinematics_model="hard_points"))
    mh = build_model(hp)
    fig = static_figures(hp)
    gains = []
    for i in (0, 2):
        gains.append(math.degrees(abs(K.swing_rate(i, mh.static_travel_m[i], mh.P))))
    sw = hp.replace(
        suspension=hp.suspension.replace(
            kinematics_model="swing_arm",
            roll_centre_height_front_m=float(fig.roll_centre_m[0]),
            roll_centre_height_rear_m=float(fig.roll_centre_m[2]),
            camber_gain_front_deg_per_m=gains[0],
            camber_gain_rear_deg_per_m=gains[1],
        )
    )
    ms = build_model(sw)
    rload = mh.P[K.P_R0] - mh.static_corner_load_n / mh.P[K.P_KT]
    for i in range(4):
        _, _, eyh, ezh, *_ = K.wheel_point(i, mh.static_travel_m[i], mh.P)
        _, _, eys, ezs, *_ = K.wheel_point(i, ms.static_travel_m[i], ms.P)
        # tangent direction (the swing arm's is a unit vector along the arc, the table's
        # has a vertical component of 1)
        assert eyh / ezh == pytest.approx(eys / ezs, abs=2e-3)
        kh = K.swing_rate(i, mh.static_travel_m[i], mh.P)
        ks = K.swing_rate(i, ms.static_travel_m[i], ms.P) / ezs
        assert kh == pytest.approx(ks, rel=1e-6)
        # the contact point's lateral motion per unit vertical travel (the roll centre)
        assert eyh + kh * rload[i] == pytest.approx((eys + K.swing_rate(i, 0, ms.P) * rload[i]) / ezs, abs=3e-3)


def test_the_hard_point_base_car_stands_with_sensible_figures():
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    # the rack acts on the points' tie-rod arm (70 mm), as config/vehicle.yaml sets it
    p = p.replace(steering=p.steering.replace(steering_arm_m=0.07))
    assert build_problems(p) == []
    fig = static_figures(p)
    assert np.all((fig.sag > 0.25) & (fig.sag < 0.40))
    m = build_model(p)
    # the MR damper sits inside its 73 mm stroke with a droop near the seed's ~24 mm (Ch. 5.3.1)
    mc = m.P[K.P_MCSTAT : K.P_MCSTAT + 4]
    assert np.all((mc > 0.012) & (mc < 0.036))
    # the ratios at rest are the swing-arm car's within 5 % (the upper pivots 31 mm lower than
    # that layout's: the instant centre inside the track; the wheel path per stroke changes)
    ratios = np.array(p.installation.ratios())
    assert m.P[K.P_RU] == pytest.approx(ratios[0], rel=0.05)
    assert m.P[K.P_RU + 2] == pytest.approx(ratios[1], rel=0.05)
    # the MR mounts sit 3-4 mm lower than the swing-arm car's layout (the 73 mm stroke spans
    # the unit's whole travel), so its ratio at rest is within 6 %
    assert m.P[K.P_RM] == pytest.approx(ratios[2], rel=0.06)
    assert m.P[K.P_RM + 2] == pytest.approx(ratios[3], rel=0.06)


def test_mr_stops_resist_beyond_either_end_of_the_stroke():
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    P = build_model(p).P
    mc = P[K.P_MCSTAT]
    stroke = P[K.P_MRSTROKE]
    assert K.mr_stop_force(0.0, P, 0) == 0.0
    assert K.mr_stop_force(mc - 0.5 * stroke, P, 0) == 0.0  # inside
    d = 0.005
    k, r = P[K.P_KMRSTOP], P[K.P_MRSTOPR]
    # beyond full compression (stroke from static = mc - stroke - d): pushes to extend
    assert K.mr_stop_force(mc - stroke - d, P, 0) == pytest.approx(k * d * (1 + (d / r) ** 2))
    # beyond full extension: pulls to compress
    assert K.mr_stop_force(mc + d, P, 0) == pytest.approx(-k * d * (1 + (d / r) ** 2))


def _with(pts: AxlePoints, **kw) -> AxlePoints:
    return dataclasses.replace(pts, **kw)


@pytest.mark.parametrize(
    ("change", "names"),
    [
        ({"upper_outer": (0.0, 0.58, 0.18)}, "hard_points_front.upper_outer_m"),
        ({"lower_outer": (0.0, 0.22, 0.17)}, "hard_points_front.lower_outer_m"),
        ({"unit_extended_length": 0.9}, "hard_points_front.unit_body_m"),
        ({"upper_inner": (0.0, 0.52, 0.36)}, "hard_points_front."),  # 60 mm arm: locks before full stroke
    ],
)
def test_bad_geometry_is_one_line_naming_the_parameter(change, names):
    with pytest.raises(HardPointError) as exc:
        solve_axle(_with(_base("front"), **change), R)
    msg = str(exc.value)
    assert "\n" not in msg and names in msg and "expected" in msg


def test_track_mismatch_and_mr_outside_its_stroke_name_the_parameters():
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    wide = p.replace(geometry=p.geometry.replace(track_front_m=1.45))
    with pytest.raises(HardPointError, match=r"hard_points_front\.wheel_centre_m.*track_front_m.*5 mm"):
        build_model(wide)
    hp = p.hard_points_rear
    short_mr = p.replace(hard_points_rear=hp.replace(mr_body_m=(0.0, 0.2007, 0.33)))
    problems = build_problems(short_mr)
    assert len(problems) >= 1 and "hard_points_rear." in problems[0] and "\n" not in problems[0]


def test_a_wheel_that_cannot_reach_the_ground_and_out_of_range_sag_are_reported():
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    stiff = p.replace(spring=p.spring.replace(precharge_front_pa=9.0e6))
    problems = build_problems(stiff)
    assert problems and "precharge_front_pa" in problems[0] and "\n" not in problems[0]
    soft = p.replace(spring=p.spring.replace(precharge_rear_pa=3.5e5))
    problems = build_problems(soft)
    assert any("rear axle: static sag" in s for s in problems)
    with pytest.raises(BajaError):
        from baja_sim.vehicle.buildable import check_buildable

        check_buildable(soft)


def test_a_point_of_the_wrong_length_is_a_config_error():
    with pytest.raises(ConfigError, match="lower_inner_m"):
        VehicleParams.from_mapping({"hard_points_front": {"lower_inner_m": [0.0, 0.2]}})


def test_the_buildability_check_finds_what_the_review_of_the_identified_car_found():
    """data/swing_arm_fit.yaml (the earlier identification with free swing arms, over the
    defaults it was fitted on: swing-arm kinematics, wheelbase 1.6 m): the front unit 59 %
    compressed at rest and the rear instant centre about 3 m up (the review's figures); the
    base car passes."""
    from baja_control.params import load_params_files
    from baja_control.params.paths import resolve_config

    files = [resolve_config("vehicle.yaml", "vehicle"), Path(__file__).with_name("data") / "swing_arm_fit.yaml"]
    ident = load_params_files(files, VehicleParams, "vehicle_simulator")
    m = ident.to_mapping()
    m["suspension"]["kinematics_model"] = "swing_arm"
    m["geometry"]["wheelbase_m"] = 1.6
    ident = VehicleParams.from_mapping(m)
    problems = build_problems(ident)
    assert any(s.startswith("front axle: static sag 59.") for s in problems)
    assert any(s.startswith("rear axle: front-view instant centre") for s in problems)
    assert all("\n" not in s for s in problems)
    fig = static_figures(ident)
    assert 2.5 < fig.ic_height_m[2] < 4.0
    assert build_problems(VehicleParams()) == []


def test_a_drop_onto_the_road_ends_on_the_mr_dampers_stops():
    """The car dropped 0.5 m: each wheel hangs on the first of its stops (the front on the
    MR damper's extension stop: its 21 mm droop ends before the unit's), then lands; the MR
    stroke stays within its 73 mm but for the stops' few millimetres of compression."""
    from baja_sim.vehicle.model import RoadArrays, initial_state

    base = VehicleParams()
    p = base.replace(suspension=base.suspension.replace(kinematics_model="hard_points"))
    m = build_model(p)
    flat = RoadArrays.flat()
    x = initial_state(m, 0.0)
    x[2] += 0.5
    h, n = 0.0005, 3000
    aux = np.zeros((n + 1, K.N_AUX))
    K.integrate(
        x, np.zeros(8), 0.0, n + 1, h, 1, m.P, m.damper_v, m.damper_f, m.tyre, flat.z, flat.s0, flat.ds,
        m.bw_levels, m.bw_table, np.zeros(n + 1), np.zeros(n + 1), np.zeros(4), 0, np.zeros(2), 0.0, 1.0, 1.0,
        np.zeros(n + 1), np.zeros((n + 1, K.N_STATE)), aux, 0,
    )  # fmt: skip
    xm = aux[:, K.A_STROKE : K.A_STROKE + 4]  # MR stroke from static, extension positive
    mc = m.P[K.P_MCSTAT : K.P_MCSTAT + 4]
    stroke = m.P[K.P_MRSTROKE]
    unit = aux[:, K.A_UNIT_STROKE : K.A_UNIT_STROKE + 4]  # unit compression from full extension
    on_mr_stop = np.max(xm, axis=0) > mc
    on_unit_stop = np.min(unit, axis=0) < 0.0
    assert np.all(on_mr_stop | on_unit_stop)
    assert np.all(np.max(xm, axis=0) < mc + 0.006)
    assert np.all(np.min(xm, axis=0) > -(stroke - mc) - 0.006)
    assert np.all(np.isfinite(aux))


def test_bump_steer_vanishes_for_a_tie_rod_parallel_to_the_wishbones():
    """A tie rod of the wishbones' length, parallel to them with its inner joint on their
    pivots' line, moves as a third wishbone: no toe change over the travel; raised by
    20 mm at its inner joint it steers the wheel as it travels (bump steer)."""
    pts = _parallel()
    tab = solve_axle(pts, R)
    assert np.max(np.abs(tab.toe)) < 1e-9
    raised = _with(pts, tie_inner=(-0.07, 0.2, 0.27))
    tab2 = solve_axle(raised, R)
    s0 = _design_s(tab2)
    assert abs(tab2.at("toe", s0 + 0.05) - tab2.at("toe", s0 - 0.05)) > math.radians(0.2)
