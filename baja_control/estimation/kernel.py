"""Numba kernel of one StateEstimator period (the equations of
:mod:`baja_control.estimation.estimator`, for 4 corners without allocations; the filter
sections are :mod:`baja_control.estimation.filters`).

State vector ``s`` (float64, length ``STATE_SIZE``), zero = not started:
[0] started flag, [1:4] heave (last accel, high-passed accel, velocity), [4:8] last pot,
[8:12] pot rate (filtered), [12:16] last pot rate, [16:20] pot acceleration (filtered),
[20:24] wheel velocity, [24:28] last wheel accel, [28] last rack, [29] rack rate.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

from baja_control.estimation.filters import complementary_velocity, drift_free_integral, filtered_derivative

STATE_SIZE = 30

_F64 = npt.NDArray[np.float64]


@njit(cache=True)
def estimator_step(
    body_accel: _F64,
    gyro: _F64,
    euler: _F64,
    wheel_accel: _F64,
    pots: _F64,
    rack: float,
    pinv: _F64,
    positions: _F64,
    s_corners: _F64,
    ratio: _F64,
    lam_heave: float,
    alpha_d: float,
    lam_wheel: float,
    tau: float,
    dt: float,
    g: float,
    s: _F64,
    zs_out: _F64,
    zu_out: _F64,
    xmr_out: _F64,
    xacc_out: _F64,
) -> tuple[float, float]:
    """Advance ``s`` by one period; fill the (4,) outputs; return (lateral specific force, rack rate)."""
    wx, wy, wz = gyro[0], gyro[1], gyro[2]
    w2 = wx * wx + wy * wy + wz * wz
    # rigid body: f_i - w x (w x r_i) = f_cg + alpha x r_i, solved by the fixed pseudo-inverse
    b = np.empty(9)
    for i in range(3):
        rx, ry, rz = positions[i, 0], positions[i, 1], positions[i, 2]
        wr = wx * rx + wy * ry + wz * rz
        b[3 * i] = body_accel[i, 0] - (wx * wr - rx * w2)
        b[3 * i + 1] = body_accel[i, 1] - (wy * wr - ry * w2)
        b[3 * i + 2] = body_accel[i, 2] - (wz * wr - rz * w2)
    sol = pinv @ b
    roll, pitch = euler[0], euler[1]
    n0, n1, n2 = -math.sin(pitch), math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch)
    heave_a = n0 * sol[0] + n1 * sol[1] + n2 * sol[2] - g
    first = s[0] == 0.0
    if first:
        s[0] = 1.0
        s[1], s[2], s[3] = heave_a, 0.0, 0.0
        heave_v = 0.0
    else:
        hp, heave_v = drift_free_integral(heave_a, s[1], s[2], s[3], lam_heave, dt)
        s[1], s[2], s[3] = heave_a, hp, heave_v
    ax, ay, az = sol[3], sol[4], sol[5]
    tau_pot = tau + (0.5 * dt if tau > 0.0 else 0.0)
    for c in range(4):
        # world-vertical parts of omega x r_c and alpha x r_c
        k = 3 * c
        rot_w = 0.0
        rot_a = 0.0
        for j in range(3):
            nj = n0 if j == 0 else (n1 if j == 1 else n2)
            rot_w += nj * (s_corners[k + j, 0] * wx + s_corners[k + j, 1] * wy + s_corners[k + j, 2] * wz)
            rot_a += nj * (s_corners[k + j, 0] * ax + s_corners[k + j, 1] * ay + s_corners[k + j, 2] * az)
        zs = heave_v + rot_w
        a_s = heave_a + rot_a
        # pot rate and its derivative (backward differences + first-order low-pass)
        if first:
            rate = 0.0
            acc = 0.0
        else:
            rate = filtered_derivative(s[8 + c], pots[c], s[4 + c], dt, alpha_d)
            acc = filtered_derivative(s[16 + c], rate, s[12 + c], dt, alpha_d)
        s[4 + c], s[8 + c], s[12 + c], s[16 + c] = pots[c], rate, rate, acc
        # wheel: complementary filter, integrated accelerometer above the crossover
        aw = wheel_accel[c] - g
        low = zs - rate / ratio[c]
        if first:
            s[20 + c], s[24 + c] = low, aw
        zu = complementary_velocity(s[20 + c], aw, s[24 + c], low, lam_wheel, dt)
        s[20 + c], s[24 + c] = zu, aw
        # delay compensation with the measured accelerations
        xmr_out[c] = rate + tau_pot * ratio[c] * (a_s - aw)
        zs_out[c] = zs + tau * a_s
        zu_out[c] = zu + tau * aw
        xacc_out[c] = acc
    if first:
        s[28], s[29] = rack, 0.0
    else:
        s[29] = filtered_derivative(s[29], rack, s[28], dt, alpha_d)
        s[28] = rack
    return sol[1], s[29]
