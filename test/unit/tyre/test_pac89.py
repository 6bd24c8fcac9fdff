"""PAC89 against an independent evaluation of the published formulas, and its properties."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim.tyre import load_tir
from baja_sim.tyre.pac89 import (
    IDX_A,
    IDX_B,
    IDX_C,
    pac89_forces,
    pac89_kernel,
    peak_slips,
    rolling_resistance_kernel,
    slip_kernel,
    vertical_force_kernel,
)

PROPS = load_tir()


def reference_pac89(a, b, c, fz_n, kappa, alpha_rad, gamma_rad):
    """Pure-slip PAC89 written directly from Bakker, Nyborg & Pacejka (1987) / Bakker,
    Pacejka & Lidner (1989): Fz in kN, alpha and gamma in degrees, kappa in percent."""
    Fz = fz_n / 1000.0
    al = math.degrees(alpha_rad)
    ga = math.degrees(gamma_rad)
    k = 100.0 * kappa

    def magic(B, C, D, E, X):
        return D * math.sin(C * math.atan(B * X - E * (B * X - math.atan(B * X))))

    # side force
    C = a[0]
    D = a[1] * Fz**2 + a[2] * Fz
    B = a[3] * math.sin(2 * math.atan(Fz / a[4])) * (1 - a[5] * abs(ga)) / (C * D)
    E = a[6] * Fz + a[7]
    Sh = a[8] * ga + a[9] * Fz + a[10]
    Sv = a[11] * Fz * ga + a[12] * Fz + a[13]
    Fy = magic(B, C, D, E, al + Sh) + Sv
    # brake/drive force
    C = b[0]
    D = b[1] * Fz**2 + b[2] * Fz
    B = (b[3] * Fz**2 + b[4] * Fz) * math.exp(-b[5] * Fz) / (C * D)
    E = b[6] * Fz**2 + b[7] * Fz + b[8]
    Sh = b[9] * Fz + b[10]
    Fx = magic(B, C, D, E, k + Sh)
    # self-aligning torque
    C = c[0]
    D = c[1] * Fz**2 + c[2] * Fz
    B = (c[3] * Fz**2 + c[4] * Fz) * (1 - c[6] * abs(ga)) * math.exp(-c[5] * Fz) / (C * D)
    E = (c[7] * Fz**2 + c[8] * Fz + c[9]) * (1 - c[10] * abs(ga))
    Sh = c[11] * ga + c[12] * Fz + c[13]
    Sv = (c[14] * Fz**2 + c[15] * Fz) * ga + c[16] * Fz + c[17]
    Mz = magic(B, C, D, E, al + Sh) + Sv
    return Fx, Fy, Mz


def _coeffs(combined=False, guard=False, symmetric=False):
    co = PROPS.coefficient_array(combined=combined, large_slip_guard=guard)
    if symmetric:  # remove every shift (ply steer, conicity, offsets)
        for i in (8, 9, 10, 12, 13):
            co[IDX_A + i] = 0.0
        for i in (9, 10):
            co[IDX_B + i] = 0.0
        for i in (11, 12, 13, 16, 17):
            co[IDX_C + i] = 0.0
    return co


GRID = [
    (fz, k, a, g)
    for fz in (200.0, 735.8, 1500.0, 3000.0)
    for k in (-0.5, -0.1, -0.02, 0.0, 0.03, 0.15, 0.6)
    for a in (-0.3, -0.05, 0.0, 0.01, 0.12, 0.5)
    for g in (-0.05, 0.0, 0.035)
]


def test_pure_slip_matches_independent_formulas():
    co = _coeffs(combined=False)
    a, b, c = PROPS.lateral_coefficients, PROPS.longitudinal_coefficients, PROPS.aligning_coefficients
    for fz, k, al, g in GRID:
        ref = reference_pac89(a, b, c, fz, k, al, g)
        got = pac89_kernel(co, fz, k, al, g)
        np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-9, err_msg=str((fz, k, al, g)))


def test_operating_point_of_seed_ch_4_2_4():
    # 0.7358 kN per tyre (300 kg car): peak side force = D + Sv, at the peak slip angle
    co = _coeffs(combined=False, symmetric=False)
    fz = 735.8
    _, alpha_pk = peak_slips(co, fz)
    Fz = fz / 1000
    a = PROPS.lateral_coefficients
    sh = a[9] * Fz + a[10]
    sv = a[12] * Fz + a[13]
    d = (a[1] * Fz + a[2]) * Fz
    _, fy_pk, _ = pac89_kernel(co, fz, 0.0, alpha_pk - math.radians(sh), 0.0)
    assert fy_pk == pytest.approx(d + sv, rel=1e-9)
    for delta in (-1e-3, 1e-3):
        assert pac89_kernel(co, fz, 0.0, alpha_pk - math.radians(sh) + delta, 0.0)[1] < fy_pk


@pytest.mark.parametrize("combined", [False, True])
def test_lift_off_gives_zero(combined):
    co = _coeffs(combined=combined)
    for fz in (0.0, -1.0, -500.0, float("nan")):
        assert pac89_kernel(co, fz, 0.2, 0.1, 0.02) == (0.0, 0.0, 0.0)
    fx, fy, mz = pac89_forces(co, np.array([-10.0, 0.0, 500.0]), 0.2, 0.1, 0.02)
    assert fx[0] == fy[0] == mz[0] == 0.0 and fx[1] == fy[1] == mz[1] == 0.0
    assert abs(fy[2]) > 100.0
    assert rolling_resistance_kernel(co, 0.0, 5.0, 0.1) == 0.0


@pytest.mark.parametrize("combined", [False, True])
def test_odd_symmetry_without_shifts(combined):
    co = _coeffs(combined=combined, symmetric=True)
    for fz, k, al, g in GRID:
        fx, fy, mz = pac89_kernel(co, fz, k, al, g)
        fx2, fy2, mz2 = pac89_kernel(co, fz, -k, -al, -g)
        assert fx2 == pytest.approx(-fx, abs=1e-9)
        assert fy2 == pytest.approx(-fy, abs=1e-9)
        assert mz2 == pytest.approx(-mz, abs=1e-9)
        # a mirrored (left/right) tyre: lateral quantities flip, longitudinal stays
        fx3, fy3, _mz3 = pac89_kernel(co, fz, k, -al, -g)
        assert fx3 == pytest.approx(fx, abs=1e-9)
        assert fy3 == pytest.approx(-fy, abs=1e-9)


def test_sign_conventions():
    co = _coeffs(combined=False, symmetric=True)
    fx, fy, mz = pac89_kernel(co, 735.8, 0.0, math.radians(3.0), 0.0)
    assert fy > 0 and mz < 0  # positive slip angle: force to the left, aligning torque
    fx, _, _ = pac89_kernel(co, 735.8, 0.05, 0.0, 0.0)
    assert fx > 0  # driving slip
    _, fy, _ = pac89_kernel(co, 735.8, 0.0, 0.0, math.radians(5.0))
    assert fy > 0  # camber thrust towards the lean
    kappa, alpha = slip_kernel(10.0, -0.5, 10.0 * 1.1 / 0.26, 0.26, 0.5)
    assert kappa == pytest.approx(0.1) and alpha == pytest.approx(math.atan(0.05))
    # contact point sliding right (vy < 0) -> alpha > 0 -> Fy > 0 opposes the sliding
    assert rolling_resistance_kernel(co, 1000.0, 8.0, 0.1) == pytest.approx(-0.02 * 1000.0, rel=1e-6)
    assert rolling_resistance_kernel(co, 1000.0, -8.0, 0.1) == pytest.approx(0.02 * 1000.0, rel=1e-6)


def test_combined_reduces_to_pure_when_other_shifted_slip_is_zero():
    pure, comb = _coeffs(combined=False), _coeffs(combined=True)
    a, b = PROPS.lateral_coefficients, PROPS.longitudinal_coefficients
    for fz in (300.0, 735.8, 2000.0):
        Fz = fz / 1000
        kappa0 = -(b[9] * Fz + b[10]) / 100.0  # slip ratio where kappa + Sh_x = 0
        alpha0 = -math.radians(a[9] * Fz + a[10])  # slip angle where alpha + Sh_y = 0 (gamma = 0)
        for al in (-0.2, 0.02, 0.1, 0.4):
            fy_p = pac89_kernel(pure, fz, kappa0, al, 0.0)[1]
            assert pac89_kernel(comb, fz, kappa0, al, 0.0)[1] == pytest.approx(fy_p, rel=1e-9)
        for k in (-0.3, 0.05, 0.2):
            fx_p = pac89_kernel(pure, fz, k, alpha0, 0.0)[0]
            assert pac89_kernel(comb, fz, k, alpha0, 0.0)[0] == pytest.approx(fx_p, rel=1e-9)


def test_combined_slip_reduces_each_force_and_stays_in_ellipse():
    co = _coeffs(combined=True, symmetric=True, guard=True)
    fz = 735.8
    Fz = fz / 1000
    a, b = PROPS.lateral_coefficients, PROPS.longitudinal_coefficients
    dy = (a[1] * Fz + a[2]) * Fz
    dx = (b[1] * Fz + b[2]) * Fz
    alpha = math.radians(4.0)
    fy_prev = pac89_kernel(co, fz, 0.0, alpha, 0.0)[1]
    for k in (0.02, 0.05, 0.1, 0.2, 0.5):
        fx, fy, _ = pac89_kernel(co, fz, k, alpha, 0.0)
        assert 0 < fy < fy_prev  # longitudinal slip takes lateral grip away
        fy_prev = fy
        assert (fx / dx) ** 2 + (fy / dy) ** 2 <= 1.0 + 1e-9


def test_guard_holds_peak_beyond_peak_slip():
    co = _coeffs(combined=False, guard=True, symmetric=True)
    fz = 735.8
    k_pk, a_pk = peak_slips(co, fz)
    fx_pk = pac89_kernel(co, fz, k_pk, 0.0, 0.0)[0]
    fy_pk = pac89_kernel(co, fz, 0.0, a_pk, 0.0)[1]
    for m in (1.5, 3.0, 8.0):
        assert pac89_kernel(co, fz, m * k_pk, 0.0, 0.0)[0] == pytest.approx(fx_pk, rel=1e-12)
        assert pac89_kernel(co, fz, 0.0, m * a_pk, 0.0)[1] == pytest.approx(fy_pk, rel=1e-12)
    # without the guard this file's fit (E_x = 1.16 > 1) reverses Fx beyond ~110 % slip
    raw = _coeffs(combined=False, guard=False, symmetric=True)
    assert pac89_kernel(raw, fz, 1.5, 0.0, 0.0)[0] < 0.0


@pytest.mark.parametrize("combined", [False, True])
@pytest.mark.parametrize("guard", [False, True])
def test_kernel_equals_numpy_path(combined, guard):
    co = _coeffs(combined=combined, guard=guard)
    rng = np.random.default_rng(4)
    n = 400
    fz = rng.uniform(-200.0, 4000.0, n)
    k = rng.uniform(-0.9, 1.0, n)
    al = rng.uniform(-1.2, 1.2, n)
    g = rng.uniform(-0.1, 0.1, n)
    fx, fy, mz = pac89_forces(co, fz, k, al, g)
    for i in range(n):
        np.testing.assert_allclose(
            pac89_kernel(co, fz[i], k[i], al[i], g[i]), (fx[i], fy[i], mz[i]), rtol=1e-9, atol=1e-8
        )


def test_vertical_force_spring_damper_and_lift_off():
    co = _coeffs()
    kz, cz = PROPS.vertical_stiffness_npm, PROPS.vertical_damping_nspm
    assert vertical_force_kernel(co, 0.01, 0.0) == pytest.approx(kz * 0.01)
    assert vertical_force_kernel(co, 0.01, 0.1) == pytest.approx(kz * 0.01 + cz * 0.1)
    assert vertical_force_kernel(co, 0.001, -1.0) == 0.0  # damper cannot pull
    assert vertical_force_kernel(co, -0.001, 5.0) == 0.0  # airborne
