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


def test_scalar_kernels_agree_with_numpy(tab, rng):
    lv, tb = tab
    v, z, i, x = rng.normal(0, 0.3, 50), rng.normal(0, 2, 50), rng.uniform(0, 2, 50), rng.normal(0, 0.02, 50)
    zd = np.array([K.bw_zdot(a, b, c, lv, tb) for a, b, c in zip(v, z, i)])
    np.testing.assert_allclose(zd, K.bw_zdot_np(v, z, i, lv, tb), rtol=1e-12)
    f = np.array([K.bw_force(w, a, b, c, lv, tb) for w, a, b, c in zip(x, v, z, i)])
    np.testing.assert_allclose(f, K.bw_force_np(x, v, z, i, lv, tb), rtol=1e-12)


def test_zdot_matches_eq11_form(tab):
    """dz/dt = -gamma z |v| |z|^(n-1) - beta v |z|^n + A v (eq. 11), written out here."""
    lv, tb = tab
    _c, _k, _al, A, b, g, n, _f0 = tb[5]
    for v, z in [(0.2, 0.7), (-0.3, 1.5), (0.1, -0.4), (-0.05, -2.0)]:
        ref = -g * z * abs(v) * abs(z) ** (n - 1) - b * v * abs(z) ** n + A * v
        assert K.bw_zdot(v, z, float(lv[5]), lv, tb) == pytest.approx(ref, rel=1e-12)


def test_simulation_numba_and_numpy_agree_over_four_corners(tab, rand4s):
    lv, tb = tab
    _t, x, v = rand4s
    n = 800
    cur = np.array([0.0, 0.6, 1.3, 2.0])
    X = np.stack([x[:n] * s for s in (1.0, 0.8, 1.2, 0.5)], axis=1)
    V = np.stack([v[:n] * s for s in (1.0, 0.8, 1.2, 0.5)], axis=1)
    Fnp, Znp = K.bw_simulate_np(X, V, np.broadcast_to(cur, X.shape), 0.002, lv, tb)
    for j in range(4):
        F, Z = K.bw_simulate(X[:, j].copy(), V[:, j].copy(), np.full(n, cur[j]), 0.002, lv, tb, 0.0)
        np.testing.assert_allclose(F, Fnp[:, j], rtol=1e-9, atol=1e-7)
        np.testing.assert_allclose(Z, Znp[:, j], rtol=1e-9, atol=1e-10)


def test_z_step_converges_with_time_step(tab):
    """One big step equals many small steps (sub-stepping makes any dt safe)."""
    lv, tb = tab
    z_big = K.bw_z_step(0.35, 0.0, 1.0, 0.01, lv, tb)
    z_small = 0.0
    for _ in range(100):
        z_small = K.bw_z_step(0.35, z_small, 1.0, 1e-4, lv, tb)
    assert z_big == pytest.approx(z_small, rel=1e-5)
