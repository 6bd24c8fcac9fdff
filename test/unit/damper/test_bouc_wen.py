import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.damper import kernels as K
from baja_control.damper.models import BoucWenModel
from baja_control.damper.presets import bouc_wen_model, bouc_wen_seed_rows, seed_bouc_wen_to_si


@settings(max_examples=25, deadline=None)
@given(
    A=st.floats(100.0, 30000.0),
    beta=st.floats(10.0, 5000.0),
    gamma_ratio=st.floats(0.2, 5.0),
    n=st.floats(1.0, 20.0),
    seed=st.integers(0, 1000),
)
def test_z_never_exceeds_the_analytic_bound(A, beta, gamma_ratio, n, seed):
    """|z| <= (A/(beta+gamma))^(1/n) from z0 = 0 for A > 0, beta + gamma > 0, gamma > 0.
    (At gamma = 0 the unloading branch is marginal: any round-off above the bound diverges.)"""
    gamma = gamma_ratio * beta
    rng = np.random.default_rng(seed)
    v = np.cumsum(rng.normal(0, 0.05, 1500))  # wandering velocity, both signs
    x = np.cumsum(v) * 0.002
    tb = np.array([[1000.0, 0.0, 100.0, A, beta, gamma, n, 0.0]])
    _, z = K.bw_simulate(x, v, np.zeros_like(v), 0.002, np.array([0.0]), tb, 0.0)
    bound = (A / (beta + gamma)) ** (1.0 / n)
    assert np.max(np.abs(z)) <= bound * (1 + 1e-6)
    assert np.max(np.abs(z)) > 0.5 * bound  # and the bound is actually approached (not vacuous)


def test_model_z_bound_matches_formula():
    m = bouc_wen_model("table_3_7")
    _c, _k, _al, a, b, g, n, _f0 = m.table()[1][4]
    assert m.z_bound(1.0) == (a / (b + g)) ** (1 / n)


def test_z_scaling_redundancy_leaves_force_unchanged(sin2s):
    """(alpha, A, beta, gamma) -> (alpha/s, sA, s^(1-n) beta, s^(1-n) gamma): same force."""
    _t, x, v = sin2s
    lv, rows = bouc_wen_seed_rows("table_3_6")
    tb = seed_bouc_wen_to_si(rows)[:1]
    c, k, al, A, b, g, n, f0 = tb[0]
    s = 3.0
    tb2 = np.array([[c, k, al / s, s * A, b * s ** (1 - n), g * s ** (1 - n), n, f0]])
    f1, _ = K.bw_simulate(x, v, np.zeros_like(x), 0.002, lv[:1], tb, 0.0)
    f2, _ = K.bw_simulate(x, v, np.zeros_like(x), 0.002, lv[:1], tb2, 0.0)
    np.testing.assert_allclose(f1, f2, atol=1e-6 * np.abs(f1).max())


def test_model_simulates_corners_independently(sin2s):
    t, x, v = sin2s
    m = bouc_wen_model("table_3_7")
    X, V = np.stack([x] * 4, 1), np.stack([v] * 4, 1)
    cur = np.array([0.0, 0.5, 1.0, 2.0])
    F, _Z = m.simulate(t, X, V, cur)
    assert F.shape == (t.size, 4)
    for j in range(4):
        f1, _ = m.simulate(t, x, v, cur[j])
        np.testing.assert_allclose(F[:, j], f1)
    peaks = np.abs(F).max(axis=0)
    assert np.all(np.diff(peaks) > 0)  # more current, more force


def test_invalid_parameters_rejected():
    import pytest

    from baja_control.errors import ConfigError

    with pytest.raises(ConfigError, match="beta \\+ gamma"):
        BoucWenModel(beta_per_m=(-5.0,), gamma_per_m=(1.0,))
    with pytest.raises(ConfigError, match="increase"):
        BoucWenModel(
            levels_a=(1.0, 0.5),
            c_ns_per_m=(1.0, 1.0),
            k_n_per_m=(1.0, 1.0),
            alpha_n=(1.0, 1.0),
            a_per_m=(1.0, 1.0),
            beta_per_m=(1.0, 1.0),
            gamma_per_m=(1.0, 1.0),
            n=(1.0, 1.0),
            f0_n=(1.0, 1.0),
        )
