"""The PAC89 kernel's fast paths against the plain computation: the peak solve started from
the root table ends on the root of the plain solve (started at T) to rounding, in one Newton
step where the table covers the load, and the kernel's forces with the table are those without
it to rounding; the tabled start falls back to the linear start outside the table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim.tyre import load_tir
from baja_sim.tyre import pac89 as T

EPS = np.finfo(float).eps
PROPS = load_tir()


def _coeffs(**overrides) -> np.ndarray:
    """The project's tyre, optionally with other curvature coefficients (b6..b8, a6, a7) and
    shape factors, its derived entries (peak starts and tables) rebuilt for them."""
    co = PROPS.coefficient_array()
    where = {"b0": T.IDX_B, "b6": T.IDX_B + 6, "b7": T.IDX_B + 7, "b8": T.IDX_B + 8, "a6": T.IDX_A + 6}
    where["a7"] = T.IDX_A + 7
    for key, value in overrides.items():
        co[where[key]] = value
    b, a = co[T.IDX_B : T.IDX_B + 11], co[T.IDX_A : T.IDX_A + 14]
    fz = T.PEAK_START_LOAD_N * 1e-3
    co[T.IDX_PEAK_X : T.IDX_PEAK_X + 4] = T.peak_start(b[0], b[6] * fz * fz + b[7] * fz + b[8])
    co[T.IDX_PEAK_Y : T.IDX_PEAK_Y + 4] = T.peak_start(a[0], a[6] * fz + a[7])
    n = 3 + 2 * T.N_START
    co[T.IDX_START_X : T.IDX_START_X + n] = T.start_table(b[0], *T.curvature_range((b[6], b[7], b[8])))
    co[T.IDX_START_Y : T.IDX_START_Y + n] = T.start_table(a[0], *T.curvature_range((0.0, a[6], a[7])))
    return co


def _without_tables(co: np.ndarray) -> np.ndarray:
    """The plain computation: the tables never answer (1/dE = NaN), the linear start is used."""
    out = co.copy()
    out[T.IDX_START_X + 2] = math.nan
    out[T.IDX_START_Y + 2] = math.nan
    return out


def _directions(co, fz_kn):
    """(peak index, table index, C, E) of Fx and Fy at load ``fz_kn`` [kN]."""
    b, a = co[T.IDX_B : T.IDX_B + 11], co[T.IDX_A : T.IDX_A + 14]
    return (
        (T.IDX_PEAK_X, T.IDX_START_X, b[0], b[6] * fz_kn * fz_kn + b[7] * fz_kn + b[8]),
        (T.IDX_PEAK_Y, T.IDX_START_Y, a[0], a[6] * fz_kn + a[7]),
    )


def _root_tolerance(c: float, e: float, u: float) -> float:
    """Rounding bound of a root of g(u) = (1 - E) u + E atan(u) - T: a few ulps of g's terms
    over its slope, plus a few ulps of u (both solves stop within 1e-16 u of the exact root)."""
    target = math.tan(0.5 * math.pi / c)
    slope = abs((1.0 - e) + e / (1.0 + u * u))
    terms = abs((1.0 - e) * u) + abs(e * math.atan(u)) + target
    return 8.0 * EPS * terms / max(slope, 1e-300) + 8.0 * EPS * abs(u)


CASES = {
    "project tyre": {},
    "Ex through 1 (no-peak fold near)": {"b8": 1.45},
    "Ey negative": {"a7": -0.8},
    "C below 1 (no peak)": {"b0": 0.9},
}


@pytest.mark.parametrize("case", list(CASES))
def test_tabled_start_ends_on_the_plain_root(case):
    co = _coeffs(**CASES[case])
    for fz in np.linspace(0.0, 1.3 * T.START_LOAD_MAX_N * 1e-3, 3001):  # beyond the table too
        for idx, tab, c, e in _directions(co, fz):
            plain = T._peak_u(c, e)
            fast = T._peak_u_fast(co, idx, tab, c, e)
            assert abs(fast - plain) <= _root_tolerance(c, e, plain), (case, fz, idx, fast, plain)


def test_tabled_start_is_within_the_newton_stop_so_one_step_ends_the_solve():
    # the stopping rule ends after the first step below 1e-8 u: a start that close takes one
    # step (the speed-up); checked where the project's tyre has a peak, over the table's loads
    co = _coeffs()
    worst = 0.0
    for fz in np.linspace(0.0, T.START_LOAD_MAX_N * 1e-3, 2001):
        for _idx, tab, c, e in _directions(co, fz):
            u = T._peak_u(c, e)
            worst = max(worst, abs(T._start_from_table(co, tab, e) - u) / u)
    assert worst < 1e-8


def test_outside_the_table_the_start_is_the_linear_one():
    co = _coeffs()
    e_lo = co[T.IDX_START_X]
    assert T._start_from_table(co, T.IDX_START_X, e_lo - 1.0) == -1.0
    assert T._start_from_table(co, T.IDX_START_X, math.nan) == -1.0
    assert T._start_from_table(_without_tables(co), T.IDX_START_X, e_lo + 1e-3) == -1.0
    # a coefficient array without tables (zeros) falls back too: the start 0 is refused
    bare = co.copy()
    bare[T.IDX_START_X : T.IDX_START_Y + 3 + 2 * T.N_START] = 0.0
    assert T._peak_u_fast(bare, T.IDX_PEAK_X, T.IDX_START_X, co[T.IDX_B], 1.0) == pytest.approx(
        T._peak_u(co[T.IDX_B], 1.0), rel=1e-14
    )


@pytest.mark.parametrize("guard", [False, True])
def test_kernel_forces_with_the_tables_equal_those_without(guard):
    co = PROPS.coefficient_array(large_slip_guard=guard)
    plain = _without_tables(co)
    rng = np.random.default_rng(7)
    n = 4000
    fz = rng.uniform(1.0, 9000.0, n)
    kappa = rng.normal(0.0, 0.3, n)
    alpha = rng.normal(0.0, 0.2, n)
    gamma = rng.normal(0.0, 0.05, n)
    for i in range(n):
        f = np.array(T.pac89_kernel_offsets(co, fz[i], kappa[i], alpha[i], gamma[i], 1.0))
        g = np.array(T.pac89_kernel_offsets(plain, fz[i], kappa[i], alpha[i], gamma[i], 1.0))
        # the roots differ by a few ulps (above); the forces move by that relative change
        # times their slope in the peak slip, bounded by the curves' peak values (~ mu Fz)
        scale = 2.0 * fz[i] + 1.0
        np.testing.assert_allclose(f, g, rtol=0.0, atol=1e-12 * scale, err_msg=str((fz[i], kappa[i], alpha[i])))


def test_the_lateral_stiffness_factor_identity_holds_to_rounding():
    # the kernel computes sin(2 atan q) as 2 q / (1 + q^2): pure lateral slip at small angle
    # isolates B_y, compared with the formula as written
    co = PROPS.coefficient_array(combined=False)
    a = co[T.IDX_A : T.IDX_A + 14]
    for fz_n in (50.0, 735.8, 3000.0, 9000.0):
        q = fz_n * 1e-3 / a[4]
        assert 2.0 * q / (1.0 + q * q) == pytest.approx(math.sin(2.0 * math.atan(q)), rel=4 * EPS, abs=4 * EPS)
