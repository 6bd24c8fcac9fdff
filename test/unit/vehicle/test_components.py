"""Suspension, steering and drive components of the 12-DOF model against the seed's numbers
and closed-form geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_control.control.passive import curve_row
from baja_sim import maneuvers as M
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle import simulate
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams


def _spring(p: VehicleParams, x: float, rear: bool) -> float:
    s = p.spring
    area = math.pi * (s.piston_diameter_m / 2) ** 2
    pre = (s.precharge_rear_pa if rear else s.precharge_front_pa) * area
    l0 = s.gas_column_rear_m if rear else s.gas_column_front_m
    return K.gas_spring_force(
        x,
        pre,
        l0,
        s.polytropic_exponent,
        s.rebound_stop_stiffness_n_per_m,
        s.bump_stop_stiffness_n_per_m,
        s.bump_stop_onset_m,
        s.stroke_m,
    )


def test_gas_spring_reproduces_seed_preloads_and_rear_half_stroke_force() -> None:
    p = VehicleParams()
    assert _spring(p, 0.0, rear=False) == pytest.approx(950.0, abs=0.1)  # eq. 57
    assert _spring(p, 0.0, rear=True) == pytest.approx(791.7, abs=0.1)  # eq. 58
    assert _spring(p, 0.08, rear=True) == pytest.approx(1330.0, rel=0.002)  # Ch. 4.2.3.3
    # rebound stop: the extension force collapses within a few mm past full extension
    assert _spring(p, -0.003, rear=True) < 0.0
    # steep rise beyond 0.16 m: the bump stop at least doubles the local stiffness
    k_before = (_spring(p, 0.159, True) - _spring(p, 0.158, True)) / 0.001
    k_after = (_spring(p, 0.175, True) - _spring(p, 0.174, True)) / 0.001
    assert k_after > 3.0 * k_before


def test_damper_curve_interpolates_and_extrapolates_linearly() -> None:
    dv = np.array([-1.0, 0.0, 1.0])
    df = np.array([[0.0, 0.0, 0.0], [-500.0, 0.0, 1000.0]])  # row 1 is the curve
    assert curve_row(0.5, dv, df, 1) == pytest.approx(500.0)
    assert curve_row(2.0, dv, df, 1) == pytest.approx(2000.0)
    assert curve_row(-3.0, dv, df, 1) == pytest.approx(-1500.0)


def test_passive_force_scales_with_c_fac() -> None:
    from baja_sim.vehicle_params import PassiveDamperParams

    sc = M.ride("iso8608:C", 20.0, 0.5, seed=2, output_rate_hz=500.0)
    # the swing-arm special case: constant installation ratios turn the MR stroke velocity
    # into the unit's by one fixed factor (the hard points' ratios vary over the travel)
    p1 = VehicleParams()
    p1 = p1.replace(suspension=p1.suspension.replace(kinematics_model="swing_arm"))
    p2 = p1.replace(passive_damper=PassiveDamperParams(c_fac=0.5))
    m1, m2 = build_model(p1), build_model(p2)
    assert m2.P[K.P_DSCALE] == pytest.approx(0.5 * m1.P[K.P_DSCALE])
    tr = simulate(sc, p2)
    v = tr.damper_velocity_mps[:, 0] / m1.P[K.P_RM] * m1.P[K.P_RU]  # MR stroke -> unit stroke velocity
    expect = [m2.P[K.P_DSCALE] * curve_row(x, m2.damper_v, m2.damper_f, 0) for x in v]
    assert np.allclose(tr.passive_damper_force_n[:, 0], expect, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("rack", [0.01, -0.02])
def test_full_ackermann_puts_both_turn_centres_together(rack: float) -> None:
    P = build_model(VehicleParams()).P.copy()
    P[K.P_ACK] = 1.0
    dl, dr = K.road_wheel_angles(rack, P)
    L, t = P[K.P_WB], P[K.P_TRACKF]
    # turn centre on the rear axle line: lateral distances from each front wheel differ by t
    assert L / math.tan(dr) - L / math.tan(dl) == pytest.approx(t, rel=1e-9)
    assert (abs(dl) > abs(dr)) == (rack > 0)  # the inner wheel turns more
    P[K.P_ACK] = 0.0
    dl0, dr0 = K.road_wheel_angles(rack, P)
    assert dl0 == dr0 == pytest.approx(rack / P[K.P_ARM])


def test_prescribed_rear_axle_drives_at_the_set_speed_without_differential() -> None:
    v = 20.0 / 3.6
    sc = M.Scenario("turn", duration_s=6.0, speed_mps=M.constant(v), rack_m=M.constant(0.008), output_rate_hz=100.0)
    tr = simulate(sc)
    late = tr.time_s > 4.0
    # one rear axle: both rear wheels spin at the same prescribed rate
    assert np.array_equal(tr.wheel_spin_radps[:, 2], tr.wheel_spin_radps[:, 3])
    # in a left turn the outer (right) rear wheel is dragged, the inner pushes: yaw-resisting
    fx = tr.tyre_longitudinal_force_n[late]
    assert np.mean(fx[:, 2]) > np.mean(fx[:, 3]) + 20.0
    # the car still runs close to the prescribed speed (small drive slip)
    straight = simulate(M.ride("flat", 20.0, 2.0, output_rate_hz=100.0))
    assert np.mean(straight.velocity_body_mps[100:, 0]) == pytest.approx(v, rel=0.01)
