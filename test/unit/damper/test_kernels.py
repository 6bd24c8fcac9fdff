import numpy as np
import pytest

from baja_control.damper import kernels as K
from baja_control.damper.presets import bouc_wen_table_si


@pytest.fixture(scope="module")
def tab():
    return bouc_wen_table_si("table_3_7")


def test_interpolation_hits_rows_and_is_linear_between(tab):
    lv, tb = tab
    for j, i in enumerate(lv):
        np.testing.assert_allclose(K.bw_params(float(i), lv, tb), tb[j])
    mid = 0.5 * (lv[3] + lv[4])
    np.testing.assert_allclose(K.bw_params(mid, lv, tb), 0.5 * (tb[3] + tb[4]))
    np.testing.assert_allclose(K.bw_params(-1.0, lv, tb), tb[0])  # held below
    np.testing.assert_allclose(K.bw_params(9.0, lv, tb), tb[-1])  # held above


def _params(current, lv, tb):
    """The table's columns interpolated linearly in current (np.interp holds the end rows)."""
    return [np.interp(current, lv, tb[:, j]) for j in range(8)]


def test_scalar_kernels_agree_with_the_equations(tab, rng):
    """F = k x + c v + alpha z + F0 and dz/dt = A v - beta v |z|^n - gamma |v| sgn(z) |z|^n at the
    interpolated parameters, written out here."""
    lv, tb = tab
    v, z, i, x = rng.normal(0, 0.3, 50), rng.normal(0, 2, 50), rng.uniform(0, 2, 50), rng.normal(0, 0.02, 50)
    c, k, al, A, b, g, n, f0 = _params(i, lv, tb)
    zn = np.abs(z) ** n
    zd = np.array([K.bw_zdot(a, bb, cc, lv, tb) for a, bb, cc in zip(v, z, i)])
    np.testing.assert_allclose(zd, A * v - b * v * zn - g * np.abs(v) * np.sign(z) * zn, rtol=1e-12)
    f = np.array([K.bw_force(w, a, bb, cc, lv, tb) for w, a, bb, cc in zip(x, v, z, i)])
    np.testing.assert_allclose(f, k * x + c * v + al * z + f0, rtol=1e-12)


def test_zdot_matches_eq11_form(tab):
    """dz/dt = -gamma z |v| |z|^(n-1) - beta v |z|^n + A v (eq. 11), written out here."""
    lv, tb = tab
    _c, _k, _al, A, b, g, n, _f0 = tb[5]
    for v, z in [(0.2, 0.7), (-0.3, 1.5), (0.1, -0.4), (-0.05, -2.0)]:
        ref = -g * z * abs(v) * abs(z) ** (n - 1) - b * v * abs(z) ** n + A * v
        assert K.bw_zdot(v, z, float(lv[5]), lv, tb) == pytest.approx(ref, rel=1e-12)


def test_simulation_agrees_with_an_adaptive_integration_at_four_currents(tab, rand4s):
    """bw_simulate against an independent integration of eq. 11 (scipy's DOP853, rtol 1e-11) with
    v held over each 2 ms sample. The kernel's fixed RK4 sub-steps are sized from the local
    stiffness, not from an error estimate: over 400 samples z stays within 1 % of its range, the
    force within 0.5 % of its peak (a wrong term or sign is off by tens of per cent)."""
    from scipy.integrate import solve_ivp

    lv, tb = tab
    _t, x, v = rand4s
    n, dt = 400, 0.002
    for cur, scale in zip((0.0, 0.6, 1.3, 2.0), (1.0, 0.8, 1.2, 0.5)):
        X, V = x[:n] * scale, v[:n] * scale
        F, Z = K.bw_simulate(X.copy(), V.copy(), np.full(n, cur), dt, lv, tb, 0.0)
        c, k, al, A, b, g, nn, f0 = (float(p) for p in _params(cur, lv, tb))
        ref = np.empty(n)
        z = 0.0
        for i, vi in enumerate(V):
            ref[i] = z

            def zdot(_t, y, vi=vi, A=A, b=b, g=g, nn=nn):
                zn = abs(y[0]) ** nn
                return [A * vi - b * vi * zn - g * abs(vi) * np.sign(y[0]) * zn]

            z = float(solve_ivp(zdot, (0.0, dt), [z], method="DOP853", rtol=1e-11, atol=1e-13).y[0, -1])
        assert np.max(np.abs(Z - ref)) <= 0.01 * np.max(np.abs(ref)), cur
        f_ref = k * X + c * V + al * ref + f0
        assert np.max(np.abs(F - f_ref)) <= 0.005 * np.max(np.abs(f_ref)), cur


def test_z_step_converges_with_time_step(tab):
    """One big step equals many small steps (sub-stepping makes any dt safe)."""
    lv, tb = tab
    z_big = K.bw_z_step(0.35, 0.0, 1.0, 0.01, lv, tb)
    z_small = 0.0
    for _ in range(100):
        z_small = K.bw_z_step(0.35, z_small, 1.0, 1e-4, lv, tb)
    assert z_big == pytest.approx(z_small, rel=1e-5)
