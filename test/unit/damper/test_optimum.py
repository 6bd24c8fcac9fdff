"""Each fit reaches its model's optimum: exact least squares where the model is linear, and for
the others at least the error of the parameters that generated the data (an optimum can be
no worse) from starts far from them. Data are SYNTHETIC (models, reference damper)."""

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from baja_control.damper import fitting as F
from baja_control.damper import solvers
from baja_control.damper.models import KwokModel, ModifiedBinghamModel, TanhModel, bls_regressor
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import ReferenceDamper, ReferenceDamperParams

NOISE_N = 5.0


@pytest.fixture(scope="module")
def rand10():
    return excitation.random_displacement("random1", 10.0)


def _series(t, x, f, current=1.0):
    return F.prepare(t, x, np.full(t.size, current), f)


def _nrms_of(model, s):
    return F.evaluate(model, s)[1]


def _lstsq_nrms(phi, f):
    theta = np.linalg.lstsq(phi, f, rcond=None)[0]
    return theta, np.sqrt(np.mean((phi @ theta - f) ** 2)) / np.max(np.abs(f)) * 100


# ------------------------------------------------------------------------------ linear models
@pytest.mark.parametrize("current", [0.5, 1.75])
def test_bingham_is_the_lstsq_solution(current):
    t, x, v = excitation.sinusoid(0.03, 2.0, 4.0)
    rec = ReferenceDamper(seed=2).run(t, x, v, current)
    s = F.prepare(rec.time_s, rec.displacement_m, rec.current_a, rec.force_n)
    res = F.fit_bingham(s)
    vv = s.velocity_mps
    theta, nrms = _lstsq_nrms(np.column_stack([np.sign(vv), vv, np.ones_like(vv)]), s.force_n)
    got = np.array([res.model.fc_n, res.model.c_ns_per_m, res.model.f0_n])
    np.testing.assert_allclose(got, theta, rtol=1e-9)
    assert res.nrms_pct == pytest.approx(nrms, rel=1e-9)
    assert res.optimiser.converged and res.optimiser.n_starts == 1


def test_bingham_of_a_stiff_damper_has_no_ceiling():
    """A slow test of a stiff damper: c = 3e5 N s/m is recovered exactly (no upper bound)."""
    t, x, _v = excitation.sinusoid(0.01, 0.1, 20.0)
    vs = _series(t, x, np.zeros_like(t)).velocity_mps  # the fit's own velocity (sgn at v ~ 0 included)
    s = _series(t, x, 400.0 * np.sign(vs) + 3e5 * vs - 140.0)
    res = F.fit_bingham(s)
    assert res.model.c_ns_per_m == pytest.approx(3e5, rel=1e-9)
    assert res.rms_n < 1e-6


def test_bounded_linear_lsq_meets_the_optimality_conditions(rng):
    """Where the free optimum breaks a sign bound, linear_lsq gives scipy's bounded solution
    and the KKT conditions hold (zero gradient on free parameters, non-negative at the bound)."""
    phi = np.column_stack([rng.normal(size=400), rng.normal(size=400), np.ones(400)])
    f = phi @ np.array([-3.0, 2.0, 1.0]) + rng.normal(0, 0.1, 400)
    free = np.linalg.lstsq(phi, f, rcond=None)[0]
    assert free[0] < 0
    th = solvers.linear_lsq(phi, f, lo=(0.0, -np.inf, -np.inf))
    ref = lsq_linear(phi, f, bounds=([0.0, -np.inf, -np.inf], [np.inf] * 3)).x
    np.testing.assert_allclose(th, ref, atol=1e-9)
    grad = phi.T @ (phi @ th - f)
    assert th[0] == 0.0 and grad[0] >= 0.0
    np.testing.assert_allclose(grad[1:], 0.0, atol=1e-8)
    # interior solution: identical to lstsq
    np.testing.assert_allclose(solvers.linear_lsq(phi, f), free, rtol=1e-9)


def _six_ref(signal="random1", seconds=4.0):
    t, x, v = excitation.random_displacement(signal, seconds)
    d = ReferenceDamper(seed=4)
    out = []
    for i in (0.0, 0.25, 0.5, 0.75, 1.25, 1.75):
        r = d.run(t, x, v, i)
        out.append(F.prepare(r.time_s, r.displacement_m, r.current_a, r.force_n))
    return out


def test_polynomial_and_bls_are_the_lstsq_solutions():
    six = _six_ref()
    v, i, f = (np.concatenate([getattr(s, a) for s in six]) for a in ("velocity_mps", "current_a", "force_n"))
    a = np.concatenate([s.acceleration_mps2 for s in six])
    vander = np.vander(v, 8, increasing=True)
    _, nrms = _lstsq_nrms(np.hstack([vander, vander * i[:, None]]), f)
    assert F.fit_polynomial(six, order=7).nrms_pct == pytest.approx(nrms, rel=1e-9)
    # split by acceleration sign: two independent problems
    res = F.fit_polynomial(six, order=8, split="acceleration")
    vander = np.vander(v, 9, increasing=True)
    r2 = 0.0
    for m in (a >= 0, a < 0):
        phi = np.hstack([vander[m], vander[m] * i[m, None]])
        th = np.linalg.lstsq(phi, f[m], rcond=None)[0]
        r2 += np.sum((phi @ th - f[m]) ** 2)
    assert res.nrms_pct == pytest.approx(np.sqrt(r2 / f.size) / np.max(np.abs(f)) * 100, rel=1e-9)
    # BLS: eq. 37 rows from the model module, the first two of each run dropped
    phi = np.vstack([bls_regressor(s.displacement_m, s.velocity_mps, s.current_a)[2:] for s in six])
    fb = np.concatenate([s.force_n[2:] for s in six])
    theta, _ = _lstsq_nrms(phi, fb)
    res = F.fit_bls(six)
    pred = phi @ np.asarray(res.model.theta)
    np.testing.assert_allclose(pred, phi @ theta, atol=1e-6 * np.max(np.abs(fb)))


# -------------------------------------------------------------------------- nonlinear models
def test_modified_bingham_reaches_the_noise_floor_for_a_sharp_knee(rand10, rng):
    t, x, _v = rand10
    true = ModifiedBinghamModel(fc_n=600.0, b_s_per_m=3000.0, c_ns_per_m=1500.0, f0_n=-140.0, delay_s=0.004)
    s = _series(t, x, true.simulate(t, np.gradient(x, t)) + rng.normal(0, NOISE_N, t.size))
    res = F.fit_modified_bingham(s)
    assert res.nrms_pct <= _nrms_of(true, s) * (1 + 1e-6)
    assert res.rms_n == pytest.approx(NOISE_N, rel=0.05)
    assert res.model.delay_s == pytest.approx(0.004)
    assert res.model.b_s_per_m == pytest.approx(3000.0, rel=0.1)
    assert res.optimiser.converged


def test_kwok_reaches_the_noise_floor(rand10, rng):
    t, x, _v = rand10
    true = KwokModel(c_ns_per_m=1500.0, k_n_per_m=500.0, alpha_n=400.0, beta_s_per_m=300.0, delta=0.3, f0_n=-140.0)
    s = _series(t, x, true.force(x, np.gradient(x, t)) + rng.normal(0, NOISE_N, t.size))
    res = F.fit_kwok(s)
    assert res.nrms_pct <= _nrms_of(true, s) * (1 + 1e-6)
    assert res.model.beta_s_per_m == pytest.approx(300.0, rel=0.05)
    assert res.model.delta == pytest.approx(0.3, abs=0.02)


def test_tanh_reaches_the_noise_floor(rand10, rng):
    t, x, _v = rand10
    true = TanhModel(delta1_n_per_a=250.0, delta2_n=80.0, delta3_s_per_m=60.0, delta4_s_per_m=5.0, delta5=-0.3)
    vg = np.gradient(x, t)
    six = [
        _series(t, x, true.force(vg, np.full(t.size, i)) + rng.normal(0, NOISE_N, t.size), i)
        for i in (0.0, 0.5, 1.0, 1.75)
    ]
    res = F.fit_tanh(six)
    assert res.nrms_pct <= _nrms_of(true, six) * (1 + 1e-6)
    assert res.model.delta3_s_per_m == pytest.approx(60.0, rel=0.02)


def _bouc_wen_truth(n, yield_mm, r, hysteretic_n=600.0):
    """Bouc-Wen level in seed units with the stated shape: A = 10/mm, z settles at A x_y."""
    a = 10.0
    zmax = a * yield_mm
    bg = a / zmax**n
    return F.bouc_wen_from_seed_units([2.0, 1.0, hysteretic_n / zmax, (1 - r) * bg, r * bg, n, a, -140.0], 1.0)


BAD_START = [1.0, 1.0, 100.0, 0.01, 0.01, 10.0, 10.0, 0.0]  # seed units: n = 10, yield 25 mm


def test_bouc_wen_sharp_loop_reaches_the_noise_floor(rand10, rng):
    """n = 5, 1 mm yield: a local search over all seven parameters from Bingham-like starts
    stops at 0.51 % NRMS on these data (noise floor 0.34 %); the projected multi-start search
    reaches the noise, from the default candidates and from a bad x0."""
    t, x, v = rand10
    true = _bouc_wen_truth(5.0, 1.0, 0.3)
    s = _series(t, x, true.simulate(t, x, v, 1.0)[0] + rng.normal(0, NOISE_N, t.size))
    truth_nrms = _nrms_of(true, s)
    for x0 in (None, BAD_START):
        res = F.fit_bouc_wen(s, x0=x0)
        assert res.nrms_pct <= truth_nrms * (1 + 1e-3), x0
        got, want = F.bouc_wen_invariants(res.model), F.bouc_wen_invariants(true)
        for k in ("c_ns_per_m", "n", "f0_n", "alpha_zmax_n"):
            assert got[k] == pytest.approx(want[k], rel=0.05), (k, x0)
    st = res.optimiser
    assert st.converged and st.n_starts == 4 and st.seed == 0
    assert st.best_nrms_pct == pytest.approx(res.nrms_pct, rel=1e-9) and st.worst_nrms_pct >= st.best_nrms_pct


def test_bouc_wen_on_the_reference_damper_at_constant_coil_resistance(rand10):
    """The reference damper with a coil that does not heat is a Bouc-Wen level (Table 3-7
    interpolated at 1 A) plus 5 N load-cell noise: the fit's RMS is the noise."""
    t, x, v = rand10
    d = ReferenceDamper(params=ReferenceDamperParams(r_hot_ohm=5.0), seed=9)
    rec = d.run(t, x, v, 1.0)
    s = F.prepare(rec.time_s, rec.displacement_m, rec.current_a, rec.force_n)
    res = F.fit_bouc_wen(s, x0=BAD_START)
    assert res.rms_n == pytest.approx(NOISE_N, rel=0.03)
    assert F.rms_error_vs(res.model, s, rec.true_force_n) < 0.5 * NOISE_N


def test_bouc_wen_search_is_reproducible_and_seeded(rand10, rng):
    t, x, v = rand10
    true = _bouc_wen_truth(2.0, 0.5, 0.6)
    s = _series(t[:2000], x[:2000], true.simulate(t[:2000], x[:2000], v[:2000], 1.0)[0] + rng.normal(0, NOISE_N, 2000))
    a, b = F.fit_bouc_wen(s, seed=7), F.fit_bouc_wen(s, seed=7)
    assert a.parameters == b.parameters and a.optimiser == b.optimiser
    c = F.fit_bouc_wen(s, seed=8, n_random=0)
    assert c.optimiser.seed is None
    assert c.nrms_pct == pytest.approx(a.nrms_pct, rel=1e-3)  # one optimum, whatever the starts


def test_bouc_wen_with_negative_beta_reaches_the_noise_floor(rand10, rng):
    """beta = -gamma/3 (r = -0.5: the loading branch stiffens towards yield) lies inside the
    search box although outside the seed's beta > 0."""
    t, x, v = rand10
    true = _bouc_wen_truth(1.5, 0.3, -0.5)
    assert true.beta_per_m[0] < 0
    s = _series(t, x, true.simulate(t, x, v, 1.0)[0] + rng.normal(0, NOISE_N, t.size))
    res = F.fit_bouc_wen(s)
    assert res.nrms_pct <= _nrms_of(true, s) * (1 + 1e-3)
    assert F.bouc_wen_invariants(res.model)["beta_over_gamma"] == pytest.approx(-1.0 / 3.0, abs=0.03)


def test_bouc_wen_with_a_steep_unloading_branch_reaches_the_noise_floor(rand10, rng):
    """beta = -0.89 gamma (r = -8, n = 1): unloading dz/dx = A (1 + (1 - 2 r) |z|^n) is 18x
    steeper than the loading start. The shape a real MR damper test (Dyke's 1996 prototype at
    2.25 V) fits best; it must lie inside the search box."""
    t, x, v = rand10
    true = _bouc_wen_truth(1.0, 0.5, -8.0)
    assert true.beta_per_m[0] / true.gamma_per_m[0] == pytest.approx(-8.0 / 9.0)
    s = _series(t, x, true.simulate(t, x, v, 1.0)[0] + rng.normal(0, NOISE_N, t.size))
    res = F.fit_bouc_wen(s)
    assert res.nrms_pct <= _nrms_of(true, s) * (1 + 1e-3)
    got, want = F.bouc_wen_invariants(res.model), F.bouc_wen_invariants(true)
    assert got["beta_over_gamma"] == pytest.approx(-8.0 / 9.0, abs=0.02)
    assert got["alpha_zmax_n"] == pytest.approx(want["alpha_zmax_n"], rel=0.05)
