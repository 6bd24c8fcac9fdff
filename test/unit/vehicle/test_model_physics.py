"""Physics of the 12-DOF model checked against Newton-Euler balances and closed forms: the
tyre's normal force law, contact flags, the front wheels' spin coupling, a car at rest."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim.tyre.pac89 import IDX_ROLLING_RESISTANCE
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import RoadArrays, build_model, initial_state, outputs
from baja_sim.vehicle_params import GRAVITY_MPS2, VehicleParams

FLAT = RoadArrays.flat()


def _model():
    p = VehicleParams()
    return p, build_model(p)


def _front_deflection_state(m, deflection_m, wheel_rate_mps):
    """Static state raised so the front tyres are ``deflection_m`` deflected, the front wheels
    moving vertically (world) at ``wheel_rate_mps`` (up positive), the rest at rest."""
    x = initial_state(m, 0.0)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    d0 = aux[K.A_DEFL]
    x[2] += d0 - deflection_m
    x[16:18] = wheel_rate_mps
    return x


def test_tyre_damping_is_ramped_in_over_the_first_millimetres() -> None:
    p, m = _model()
    kt, ct, ramp = m.P[K.P_KT], m.P[K.P_CT], m.P[K.P_CTRAMP]
    assert ramp == pytest.approx(p.tyre.damping_ramp_deflection_m) and ramp > 0
    # touch-down at 1 m/s with 0.2 mm of deflection: the damping (3.1 kN at 1 m/s) must not
    # jump in; the cubic step 3u^2 - 2u^3 of u = 0.2 / 4 gives 0.725 % of it
    x = _front_deflection_state(m, 0.0002, -1.0)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    u = 0.0002 / ramp
    expect = kt * 0.0002 + ct * u * u * (3 - 2 * u) * 1.0
    assert aux[K.A_FZ] == pytest.approx(expect, rel=1e-6)
    assert aux[K.A_FZ] < 0.05 * ct * 1.0
    # beyond the ramp the .tir damping acts in full
    x = _front_deflection_state(m, 0.006, -0.5)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    assert aux[K.A_FZ] == pytest.approx(kt * 0.006 + ct * 0.5, rel=1e-6)


def test_no_tensile_tyre_force_and_contact_is_deflection() -> None:
    _, m = _model()
    # deflected 3 mm but the wheel leaves the road at 2 m/s: the damping would pull (kt d +
    # ct step(d) v < 0); the tyre gives no force, yet it still touches the road
    x = _front_deflection_state(m, 0.003, 2.0)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    assert aux[K.A_FZ] == 0.0 and aux[K.A_FZ + 1] == 0.0
    assert aux[K.A_DEFL] == pytest.approx(0.003, rel=1e-9)
    assert aux[K.A_CONTACT] == 1.0 and aux[K.A_CONTACT + 1] == 1.0
    # lifted: no deflection, no contact
    x = _front_deflection_state(m, -0.002, 0.0)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    assert aux[K.A_CONTACT] == 0.0 and aux[K.A_FZ] == 0.0


def _momentum_balance(m, x, u):
    """(d/dt linear momentum - external force, d/dt angular momentum about the sprung CoM -
    external moment) in base_link, from one derivative evaluation at a state with zero body
    rotation and zero wheel travel rates (all velocities of the points along one direction,
    so the balance about the instantaneous CoM position is that about a fixed point)."""
    P = m.P
    dx = np.empty(K.N_STATE)
    aux = np.zeros(K.N_AUX)
    K.derivatives(
        0.0,
        x,
        u,
        P,
        m.damper_v,
        m.damper_f,
        m.tyre,
        FLAT.z,
        FLAT.s0,
        FLAT.ds,
        np.zeros(8),
        m.bw_levels,
        m.bw_table,
        dx,
        aux,
        True,
    )
    assert np.all(x[9:12] == 0.0) and np.all(x[16:20] == 0.0) and np.all(x[3:6] == 0.0)
    ms, g = P[K.P_MS], P[K.P_G]
    I = np.diag([P[K.P_IXX], P[K.P_IYY], P[K.P_IZZ]])
    a0, alpha = dx[6:9], dx[9:12]
    dp = ms * a0
    dh = I @ alpha
    f_ext = np.array([0.0, 0.0, -ms * g])
    m_ext = np.zeros(3)
    rr_coeff = m.tyre[IDX_ROLLING_RESISTANCE]
    for i in range(4):
        mu = P[K.P_MU + i]
        ry, rz, ey, ez, *_ = K.wheel_point(i, x[12 + i], P)
        rho = np.array([P[K.P_HX + i], ry, rz])
        acc = a0 + np.cross(alpha, rho) + dx[16 + i] * np.array([0.0, ey, ez])
        dp += mu * acc
        dh += mu * np.cross(rho, acc)
        grav = np.array([0.0, 0.0, -mu * g])
        f_ext += grav
        m_ext += np.cross(rho, grav)
        # contact force (level body, straight wheels: heading x, lateral y), at the contact point
        defl = aux[K.A_DEFL + i]
        rload = P[K.P_R0] - defl
        F = np.array([aux[K.A_FX + i], aux[K.A_FY + i], aux[K.A_FZ + i]])
        rc = rho + np.array([0.0, 0.0, -rload])
        f_ext += F
        m_ext += np.cross(rc, F)
        if i < 2:
            # the free front wheel's spin angular momentum I_w Omega about its axle (y), and
            # the rolling-resistance couple the road puts on it (load offset ahead of the
            # contact centre): - f Fz tanh(v_contact / 0.5 m/s) R_loaded about y
            dh += np.array([0.0, P[K.P_IW] * dx[20 + i], 0.0])
            vlong = x[6]
            m_ext += np.array([0.0, -rr_coeff * aux[K.A_FZ + i] * math.tanh(vlong / 0.5) * rload, 0.0])
    # the aligning moments about z cancel between mirrored left and right tyres here
    return dp - f_ext, dh - m_ext, aux


@pytest.mark.parametrize("speed, swing_arms", [(0.0, False), (5.0, False), (5.0, True)])
def test_front_wheel_spin_coupling_balances_momentum(speed: float, swing_arms: bool) -> None:
    """Braking the free front wheels (spinning backwards at rest, or slower than the road
    at 5 m/s): the body must not get the moment Fx R_loaded that spins the wheel down as
    well (Kane: the spin speed's partial angular velocity is the axle), and the rolling
    resistance couple acts on the wheel. With swing arms the wheels' paths lean sideways:
    the balance checks their coupling terms in the mass matrix too."""
    if swing_arms:
        from baja_sim.vehicle_params import SuspensionKinematicsParams

        p = VehicleParams(
            suspension=SuspensionKinematicsParams(
                roll_centre_height_front_m=0.15,
                roll_centre_height_rear_m=0.25,
                camber_gain_front_deg_per_m=30.0,
                camber_gain_rear_deg_per_m=15.0,
            )
        )
        m = build_model(p)
    else:
        p, m = _model()
    m.P[K.P_TYREH] = 1.0
    x = initial_state(m, speed)
    x[20:22] = -10.0 if speed == 0.0 else 0.8 * speed / 0.26
    u = np.array([0.0, speed / 0.26, 0.0, 0.0, 0.0, 0.0])
    dpf, dhm, aux = _momentum_balance(m, x, u)
    fx = aux[K.A_FX : K.A_FX + 2]
    assert np.all(fx < -100.0)  # the fronts do brake
    scale_f = p.total_mass_kg * GRAVITY_MPS2
    assert np.max(np.abs(dpf)) < 1e-9 * scale_f
    assert np.max(np.abs(dhm)) < 1e-9 * scale_f * 1.0  # [N m], against the weight x 1 m


def test_a_car_at_rest_stays_at_rest() -> None:
    """Static equilibrium, tyre horizontal forces on, zero rear-axle spin: nothing moves
    (the PAC89 fit's zero-slip offsets, -39 N of Fx per tyre, used to push it)."""
    _, m = _model()
    x = initial_state(m, 0.0)
    h = 0.001
    n = 3000
    out_t = np.zeros(n + 1)
    out_x = np.zeros((n + 1, K.N_STATE))
    out_aux = np.zeros((n + 1, K.N_AUX))
    K.integrate(
        x,
        np.zeros(8),
        0.0,
        n + 1,
        h,
        100,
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
    assert np.max(np.abs(out_x[:, 0:2])) < 1e-9  # no creep [m]
    assert np.max(np.abs(out_x[:, 6:12])) < 1e-9  # no velocity, no rotation
    assert np.max(np.abs(out_x[:, 20:22])) < 1e-9  # front wheels do not spin up
    assert np.max(np.abs(out_aux[:, K.A_FX : K.A_FX + 4])) < 1e-9
