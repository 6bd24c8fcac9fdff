"""Quarter car against closed-form transmissibility and the random-road variance integral."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.quarter_car import QuarterCarParams, f, linear_system, simulate_quarter_car

P = QuarterCarParams()


def closed_form_body_accel(p: QuarterCarParams, w: np.ndarray) -> np.ndarray:
    """|z_s''| / |z_r| from the two equations of motion solved by hand (c_t = 0):
    H = k_t (k_s + j w c_s) / [(k_s + j w c_s - m_s w^2)(k_s + k_t + j w c_s - m_u w^2) - (k_s + j w c_s)^2]."""
    ms, mu, ks, kt, cs = (
        p.sprung_mass_kg,
        p.unsprung_mass_kg,
        p.spring_stiffness_npm,
        p.tyre_stiffness_npm,
        p.damping_nspm,
    )
    s = ks + 1j * w * cs
    H = kt * s / ((s - ms * w**2) * (s + kt - mu * w**2) - s**2)
    return np.abs(-(w**2) * H)


@pytest.mark.parametrize("freq", [0.7, 1.3, 4.0, 10.0])
def test_sine_response_matches_closed_form_transmissibility(freq: float) -> None:
    amp = 0.002
    v = 10.0
    wavelength = v / freq
    ds = 0.001
    s = np.arange(0, v * 12.0 + 1.0, ds)
    z = amp * np.sin(2 * np.pi * s / wavelength)
    res = simulate_quarter_car(P, z, ds, v, 12.0)
    sel = res.time_s > 6.0
    t = res.time_s[sel]
    a = res.body_accel_mps2[sel]
    w = 2 * np.pi * freq
    n_per = int(np.floor((t[-1] - t[0]) * freq))
    t_end = t[0] + n_per / freq
    m = t < t_end
    # lock-in amplitude over whole periods
    c = 2 * np.mean(a[m] * np.cos(w * t[m]))
    si = 2 * np.mean(a[m] * np.sin(w * t[m]))
    assert np.hypot(c, si) / amp == pytest.approx(closed_form_body_accel(P, np.array([w]))[0], rel=0.01)


def test_random_road_variance_matches_psd_integral() -> None:
    from scipy import signal

    from baja_sim.road.iso8608 import GD_N0

    # ISO 8608 class C, w = 2: G_d(n) = G_d(n0) (n / n0)^-2 (road velocity white in time),
    # synthesised as random-phase lines on an FFT grid; the variance of each output is the
    # sum over the lines of |H(j 2 pi n v)|^2 amp^2 / 2.
    v, N, length = 20.0, 2**19, 4096.0
    ds = length / N
    dn = 1.0 / length
    k = np.arange(N // 2 + 1)
    n = k * dn
    band = (n >= 0.011) & (n <= 10.0)
    amp = np.where(band, np.sqrt(2 * GD_N0["C"] * (np.maximum(n, dn) / 0.1) ** -2.0 * dn), 0.0)
    rng = np.random.default_rng(7)
    X = amp * N / 2 * np.exp(1j * rng.uniform(0, 2 * np.pi, k.size))
    z = np.fft.irfft(X, n=N)
    dur = (length - 5.0) / v
    res = simulate_quarter_car(P, z, ds, v, dur)
    sel = res.time_s > 5.0
    w = 2 * np.pi * n[band] * v
    a = amp[band]
    expected = np.sqrt(np.sum(closed_form_body_accel(P, w) ** 2 * a**2 / 2))
    assert res.body_accel_mps2[sel].std() == pytest.approx(expected, rel=0.05)
    # suspension travel and dynamic tyre load through the linear state space (scipy.signal)
    A, B, C, D = linear_system(P)
    out = []
    for row in (1, 3):
        num, den = signal.ss2tf(A, B[:, [0]], C[[row]], D[[row]][:, [0]])
        _, h = signal.freqs(num[0], den, worN=w)
        out.append(np.sqrt(np.sum(np.abs(h) ** 2 * a**2 / 2)))
    assert res.suspension_travel_m[sel].std() == pytest.approx(out[0], rel=0.05)
    assert res.dynamic_tyre_load_n[sel].std() == pytest.approx(out[1], rel=0.05)


def test_model_function_is_the_integrated_one() -> None:
    x = np.array([0.01, -0.2, 0.002, 0.5])
    u = np.array([0.003, 0.1, 50.0])
    dx = f(0.0, x, u, P)
    A, B, _, _ = linear_system(P)
    assert np.allclose(dx, A @ x + B @ u)


def test_tyre_cannot_pull_lift_off() -> None:
    x = np.array([0.0, 0.0, 0.2, 0.0])  # wheel 0.2 m above the road level
    dx = f(0.0, x, np.array([0.0, 0.0, 0.0]), P)
    # tyre force floored at minus the static load: wheel + body fall at g in total
    total = P.sprung_mass_kg * dx[1] + P.unsprung_mass_kg * dx[3]
    assert total == pytest.approx(-(P.sprung_mass_kg + P.unsprung_mass_kg) * 9.80665)


def test_controller_force_reduces_body_motion_skyhook() -> None:
    class Sky:
        period_s = 0.01

        def step(self, s):
            vs, vrel = s["sprung_velocity_mps"], s["stroke_velocity_mps"]
            return [2000.0 * vs if vs * vrel > 0 else 0.0]

    ds = 0.01
    rng = np.random.default_rng(0)
    z = np.cumsum(rng.normal(0, 0.002, 30000))
    z -= np.linspace(z[0], z[-1], z.size)
    soft = QuarterCarParams(damping_nspm=200.0)
    off = simulate_quarter_car(soft, z, ds, 10.0, 25.0)
    on = simulate_quarter_car(soft, z, ds, 10.0, 25.0, controller=Sky())
    assert on.sprung_velocity_mps.std() < 0.8 * off.sprung_velocity_mps.std()
    assert np.any(on.force_command_n != 0.0)


def test_baja_corner_static_load_and_wheel_rate() -> None:
    import math

    from baja_sim.quarter_car import baja_corner
    from baja_sim.vehicle_params import VehicleParams

    vp = VehicleParams()
    q = baja_corner(vp, "rear")
    a = vp.mass.cg_from_front_pivot_m - vp.geometry.front_axle_from_front_pivot_m
    assert q.sprung_mass_kg == pytest.approx(vp.mass.sprung_mass_kg * a / vp.geometry.wheelbase_m / 2)
    # isothermal column: dF/dx = F / (L0 - x); at the static point ratio * F = sprung corner weight
    ru = vp.installation.ratios()[1]
    w = q.sprung_mass_kg * 9.80665
    F = w / ru
    area = math.pi * (vp.spring.piston_diameter_m / 2) ** 2
    x = vp.spring.gas_column_rear_m * (1 - vp.spring.precharge_rear_pa * area / F)
    assert q.spring_stiffness_npm == pytest.approx(ru**2 * F / (vp.spring.gas_column_rear_m - x), rel=1e-4)
    assert q.tyre_stiffness_npm == 80000.0 and q.tyre_damping_nspm == 3100.0
