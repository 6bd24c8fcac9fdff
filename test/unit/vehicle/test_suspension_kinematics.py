"""Equivalent swing-arm kinematics: geometry against the closed forms of the swing arm,
energy conservation without damping (Kane's generalised forces consistent with the
potentials along the curved wheel paths), momentum balance, and the prismatic special case
(test_kernel_reference.py runs it against the stored prismatic trace)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import RoadArrays, build_model, initial_state, outputs
from baja_sim.vehicle_params import GRAVITY_MPS2, PassiveDamperParams, SuspensionKinematicsParams, VehicleParams

G = GRAVITY_MPS2
FLAT = RoadArrays.flat()
KIN = SuspensionKinematicsParams(
    roll_centre_height_front_m=0.12,
    roll_centre_height_rear_m=0.20,
    camber_gain_front_deg_per_m=30.0,
    camber_gain_rear_deg_per_m=20.0,
    unit_ratio_gradient_front_per_m=1.5,
    unit_ratio_gradient_rear_per_m=-0.8,
    mr_ratio_gradient_front_per_m=0.5,
    mr_ratio_gradient_rear_per_m=0.3,
)


def _params(kin=KIN, **kw):
    return VehicleParams(suspension=kin, **kw)


def test_swing_arm_geometry_matches_roll_centre_and_camber_gain() -> None:
    p = _params()
    m = build_model(p)
    P = m.P
    for i in range(4):
        front = i < 2
        h_rc = KIN.roll_centre_height_front_m if front else KIN.roll_centre_height_rear_m
        gain = math.radians(KIN.camber_gain_front_deg_per_m if front else KIN.camber_gain_rear_deg_per_m)
        side = 1.0 if i % 2 == 0 else -1.0
        t2 = abs(P[K.P_HY + i])
        s0 = P[K.P_SSTAT + i]
        ry, rz, ey, ez, _cy, _cz, th = K.wheel_point(i, s0, P)
        # at rest: the static position of the prismatic model, vertical rate 1, no rotation
        assert (ry, rz, th) == pytest.approx((P[K.P_HY + i], P[K.P_HZ + i] + s0, 0.0), abs=1e-12)
        assert ez == pytest.approx(1.0, rel=1e-12)
        # the contact point (rload below the centre, turning with the arm) moves sideways
        # h_rc / (t/2) per unit of travel: the line from it to the IC meets the centre line
        # at the roll-centre height
        rload = P[K.P_R0] - m.static_corner_load_n[i] / P[K.P_KT]
        dyc = ey + P[K.P_KTH + i] * rload
        assert dyc == pytest.approx(side * h_rc / t2, rel=1e-9)
        # camber: the wheel turns by gain x travel, top inboard in bump (negative camber)
        ds = 0.03
        *_, th1 = K.wheel_point(i, s0 + ds, P)
        assert th1 == pytest.approx(side * gain * ds, rel=1e-12)
        # the wheel centre stays on the circle about the IC
        ry1, rz1, *_ = K.wheel_point(i, s0 + ds, P)
        icy, icz = P[K.P_ICY + i], P[K.P_ICZ + i]
        assert math.hypot(ry1 - icy, rz1 - icz) == pytest.approx(math.hypot(ry - icy, rz - icz), rel=1e-12)
        assert abs(icy - P[K.P_HY + i]) == pytest.approx(1.0 / gain, rel=1e-12)  # swing-arm length
        # installation ratio varies linearly about its static value; compression is its integral
        ru0, xu0, rm0, xm0 = K.installation(i, s0, P)
        ru1, xu1, rm1, xm1 = K.installation(i, s0 + ds, P)
        g_u = KIN.unit_ratio_gradient_front_per_m if front else KIN.unit_ratio_gradient_rear_per_m
        assert ru1 - ru0 == pytest.approx(g_u * ds, rel=1e-9)
        assert xu1 - xu0 == pytest.approx(0.5 * (ru0 + ru1) * ds, rel=1e-9)
        assert xm0 == 0.0 and xm1 == pytest.approx(-0.5 * (rm0 + rm1) * ds, rel=1e-9)


def test_static_equilibrium_is_unchanged_by_the_kinematics() -> None:
    """At rest the wheel positions, the loads and the body state equal the prismatic
    model's (only the travel from full droop differs, by the ratio gradients)."""
    m0 = build_model(VehicleParams())
    m1 = build_model(_params())
    x = initial_state(m1, 0.0)
    np.testing.assert_allclose(m1.static_state[:12], m0.static_state[:12], rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        m1.P[K.P_HZ : K.P_HZ + 4] + m1.static_travel_m,
        m0.P[K.P_HZ : K.P_HZ + 4] + m0.static_travel_m,
        rtol=0,
        atol=1e-12,
    )
    aux = outputs(0.0, x, np.zeros(6), (m1, FLAT))
    np.testing.assert_allclose(aux[K.A_FZ : K.A_FZ + 4], m0.static_corner_load_n, rtol=1e-9)
    dx = np.empty(K.N_STATE)
    K.derivatives(
        0.0,
        x,
        np.zeros(6),
        m1.P,
        m1.damper_v,
        m1.damper_f,
        m1.tyre,
        FLAT.z,
        FLAT.s0,
        FLAT.ds,
        np.zeros(8),
        m1.bw_levels,
        m1.bw_table,
        dx,
        np.zeros(K.N_AUX),
        False,
    )
    assert np.max(np.abs(dx[6:20])) < 1e-9


def _energy(m, p, X):
    """Kinetic + gravity + gas spring (isothermal, n = 1) + tyre energy along the curved paths."""
    P = m.P
    ms = p.mass.sprung_mass_kg
    I = np.array([p.mass.roll_inertia_kgm2, p.mass.pitch_inertia_kgm2, p.mass.yaw_inertia_kgm2])
    kt, r0 = P[K.P_KT], P[K.P_R0]
    out = []
    for x in X:
        A = np.empty((3, 3))
        K._rot(x[3], x[4], x[5], A)
        v, w = x[6:9], x[9:12]
        e = 0.5 * ms * v @ v + 0.5 * np.sum(I * w * w) + ms * G * x[2]
        for i in range(4):
            ry, rz, ey, ez, *_ = K.wheel_point(i, x[12 + i], P)
            rho = np.array([P[K.P_HX + i], ry, rz])
            vc = v + np.cross(w, rho) + x[16 + i] * np.array([0.0, ey, ez])
            zc = x[2] + (A @ rho)[2]
            xu = K.installation(i, x[12 + i], P)[1]
            assert 0.0 <= xu < p.spring.bump_stop_onset_m
            mu = P[K.P_MU + i]
            e += 0.5 * mu * vc @ vc + mu * G * zc
            fpre, l0 = P[K.P_FPRE + i], P[K.P_L0 + i]
            e += fpre * l0 * math.log(l0 / (l0 - xu))
            d = r0 - zc
            e += 0.5 * kt * d * d if d > 0 else 0.0
        out.append(e)
    return np.array(out)


def test_free_vibration_with_swing_arms_conserves_energy() -> None:
    p = _params(passive_damper=PassiveDamperParams(c_fac=0.0))
    m = build_model(p)
    m.P[K.P_CT] = 0.0
    m.P[K.P_TYREH] = 0.0  # no horizontal tyre forces: the contact slides sideways freely
    x = initial_state(m, 0.0)
    x[2] += 0.012
    x[3] += 0.012
    x[4] -= 0.008
    x[12] += 0.006
    x[15] -= 0.004
    h, n = 0.0005, 6000
    out_t = np.zeros(n + 1)
    out_x = np.zeros((n + 1, K.N_STATE))
    out_aux = np.zeros((n + 1, K.N_AUX))
    K.integrate(
        x,
        np.zeros(8),
        0.0,
        n + 1,
        h,
        1,
        m.P,
        m.damper_v,
        m.damper_f,
        m.tyre,
        FLAT.z,
        FLAT.s0,
        FLAT.ds,
        m.bw_levels,
        m.bw_table,
        np.zeros(n + 1),
        np.zeros(n + 1),
        np.zeros(4),
        0,
        np.zeros(2),
        0.0,
        1.0,
        1.0,
        out_t,
        out_x,
        out_aux,
        0,
    )
    E = _energy(m, p, out_x[::20])
    swing = 0.5 * 3000.0 * 0.012  # order of the oscillation energy [J]
    assert np.ptp(E) < 1e-3 * swing
    assert np.ptp(out_x[:, 3]) > 0.01  # it does roll
    # and the same start in the prismatic model moves differently (the kinematics act)
    m0 = build_model(VehicleParams(passive_damper=PassiveDamperParams(c_fac=0.0)))
    assert not np.allclose(m0.P[K.P_KTH : K.P_RMG + 4], m.P[K.P_KTH : K.P_RMG + 4])


def test_roll_centre_jacks_the_body_up_in_a_turn() -> None:
    """Steady cornering: with roll centres above the ground the lateral tyre forces push the
    body up (jacking) and it rolls less than on the prismatic slides."""
    from baja_sim import maneuvers as M
    from baja_sim.vehicle import simulate

    v = 15.0 / 3.6
    sc = M.Scenario("circle", duration_s=6.0, speed_mps=M.constant(v), rack_m=M.constant(0.02), output_rate_hz=100.0)
    rc = SuspensionKinematicsParams(roll_centre_height_front_m=0.2, roll_centre_height_rear_m=0.2)
    t0 = simulate(sc, VehicleParams())
    t1 = simulate(sc, VehicleParams(suspension=rc))
    sel = t0.time_s > 4.0
    roll0, roll1 = np.mean(t0.euler_rad[sel, 0]), np.mean(t1.euler_rad[sel, 0])
    z0, z1 = np.mean(t0.position_m[sel, 2]), np.mean(t1.position_m[sel, 2])
    assert abs(t0.accel_body_mps2[sel, 1].mean()) > 2.0  # a real turn
    assert abs(roll1) < 0.9 * abs(roll0)
    # roll moment arm: the CoM 0.385 m above ground, 0.2 m above the roll centre -> about half
    assert abs(roll1) / abs(roll0) == pytest.approx((0.3851 - 0.2) / 0.3851, rel=0.35)
    assert z1 > z0


def test_free_vibration_with_hard_points_conserves_energy() -> None:
    """The hard-point tables (wheel path, its curvature, rotation and the unit's ratio from
    one set of splines) keep the undamped car's energy: the generalised forces are the
    gradients of the energies the tables describe (to their interpolation error)."""
    base = VehicleParams(passive_damper=PassiveDamperParams(c_fac=0.0))
    p = base.replace(suspension=base.suspension.replace(kinematics_model="hard_points"))
    m = build_model(p)
    m.P[K.P_CT] = 0.0
    m.P[K.P_TYREH] = 0.0
    x = initial_state(m, 0.0)
    x[2] += 0.012
    x[3] += 0.012
    x[4] -= 0.008
    x[12] += 0.006
    x[15] -= 0.004
    h, n = 0.0005, 6000
    out_x = np.zeros((n + 1, K.N_STATE))
    K.integrate(
        x, np.zeros(8), 0.0, n + 1, h, 1, m.P, m.damper_v, m.damper_f, m.tyre, FLAT.z, FLAT.s0, FLAT.ds,
        m.bw_levels, m.bw_table, np.zeros(n + 1), np.zeros(n + 1), np.zeros(4), 0, np.zeros(2), 0.0, 1.0, 1.0,
        np.zeros(n + 1), out_x, np.zeros((n + 1, K.N_AUX)), 0,
    )  # fmt: skip
    E = _energy(m, p, out_x[::20])
    swing = 0.5 * 3000.0 * 0.012
    assert np.ptp(E) < 1e-3 * swing  # as the swing arm's (measured 0.7e-3)
    assert np.ptp(out_x[:, 3]) > 0.01
