import numpy as np
import pytest

from baja_control.damper import fitting as F
from baja_control.damper import presets as P
from baja_control.damper.models import BinghamModel, ModifiedBinghamModel, bls_regressor


def _series(t, x, f, current=1.0):
    return F.prepare(t, x, np.broadcast_to(current, t.shape), f)


def test_bingham_recovered_exactly(rand4s):
    t, x, _v = rand4s
    true = BinghamModel(fc_n=700.0, c_ns_per_m=1500.0, f0_n=-140.0)
    s = _series(t, x, true.force(np.gradient(x, t)))
    res = F.fit_bingham(s)
    assert res.model.fc_n == pytest.approx(700.0, rel=1e-6)
    assert res.model.c_ns_per_m == pytest.approx(1500.0, rel=1e-6)
    assert res.model.f0_n == pytest.approx(-140.0, rel=1e-6)


def test_modified_bingham_finds_delay(rand4s):
    t, x, _v = rand4s
    true = ModifiedBinghamModel(fc_n=1200.0, b_s_per_m=20.0, c_ns_per_m=600.0, f0_n=-150.0, delay_s=0.006)
    s = _series(t, x, true.simulate(t, np.gradient(x, t)))
    res = F.fit_modified_bingham(s)
    assert res.model.delay_s == pytest.approx(0.006)
    assert res.model.fc_n == pytest.approx(1200.0, rel=1e-3)
    assert res.rms_n < 1.0


def test_kwok_recovered(sin2s):
    t, x, _v = sin2s
    true = P.kwok_table_3_9().models[0.5]
    s = _series(t, x, true.force(x, np.gradient(x, t)), 0.5)
    res = F.fit_kwok(s)
    for k in ("c_ns_per_m", "alpha_n", "beta_s_per_m", "f0_n"):
        assert res.parameters[k] == pytest.approx(true.to_mapping()[k], rel=2e-2), k
    assert res.rms_n < 2.0


def test_bouc_wen_recovered_up_to_its_z_scaling(sin2s):
    t, x, v = sin2s
    true = P.bouc_wen_preset("table_3_6").models[0.5]
    s = _series(t, x, true.simulate(t, x, v, 0.5)[0], 0.5)
    res = F.fit_bouc_wen(s)
    got, want = F.bouc_wen_invariants(res.model), F.bouc_wen_invariants(true)
    for k in want:
        assert got[k] == pytest.approx(want[k], rel=1e-2), k
    assert res.rms_n < 1.0


def test_bouc_wen_degrades_gracefully_with_noise(sin2s, rng):
    t, x, v = sin2s
    true = P.bouc_wen_preset("table_3_6").models[1.75]
    clean = true.simulate(t, x, v, 1.75)[0]
    errs = []
    for sigma in (10.0, 40.0):
        s = _series(t, x, clean + rng.normal(0, sigma, t.size), 1.75)
        res = F.fit_bouc_wen(s)
        assert res.rms_n == pytest.approx(sigma, rel=0.15)  # residual ~ the noise, no more
        assert F.rms_error_vs(res.model, s, clean) < 0.5 * sigma  # the model is closer to the truth than the data
        errs.append(abs(F.bouc_wen_invariants(res.model)["c_ns_per_m"] / 2348.8 - 1))
    assert errs[1] < 0.05  # parameters still within 5 % at 40 N noise


def _six(t, x, v, model_force, currents=(0.0, 0.25, 0.5, 0.75, 1.25, 1.75)):
    out = []
    for i in currents:
        out.append(F.prepare(t, x, np.full(t.size, i), model_force(x, np.gradient(x, t), i)))
    return out


def test_polynomial_coefficients_recovered(rand4s):
    t, x, v = rand4s
    true = P.polynomial_table_3_12().models[P.ALL_CURRENTS]
    six = _six(t, x, v, lambda x, v, i: true.force(v, i))
    res = F.fit_polynomial(six, order=7)
    np.testing.assert_allclose(res.model.b_pos, true.b_pos, rtol=1e-5, atol=1e-3)
    np.testing.assert_allclose(res.model.c_pos, true.c_pos, rtol=1e-5, atol=1e-3)


def test_split_polynomial_recovered(sin2s):
    t, x, v = sin2s
    true = P.polynomial_table_3_13(c3_negative=-150e3).models[P.ALL_CURRENTS]
    # the displacement-split model jumps where x changes sign (by ~2 kN at 1.75 A, which
    # prepare() rejects as unphysical), so stay at the lower currents
    six = _six(t, x, v, lambda x, v, i: true.force(v, i, x), currents=(0.0, 0.25, 0.5, 0.75))
    res = F.fit_polynomial(six, order=8, split="displacement")
    np.testing.assert_allclose(res.model.force(v, 1.0, x), true.force(v, 1.0, x), atol=1e-3)


def test_bls_theta_recovered(rand4s):
    t, x, v = rand4s
    true = P.bls_table_3_16().models[P.ALL_CURRENTS]
    six = _six(t, x, v, lambda x, v, i: bls_regressor(x, v, np.full(x.size, i)) @ np.asarray(true.theta))
    res = F.fit_bls(six)
    assert res.rms_n < 1e-6
    np.testing.assert_allclose(res.model.theta[-1], true.theta[-1], rtol=1e-6)  # F0


def test_tanh_recovered(rand4s):
    from baja_control.damper.models import TanhModel

    t, x, v = rand4s
    true = TanhModel(delta1_n_per_a=700.0, delta2_n=250.0, delta3_s_per_m=15.0, delta4_s_per_m=2.0, delta5=-0.2)
    six = _six(t, x, v, lambda x, v, i: true.force(v, i))
    res = F.fit_tanh(six)
    assert res.rms_n < 1e-3
    assert res.model.delta3_s_per_m == pytest.approx(15.0, rel=1e-4)


def test_backward_and_central_velocity(sin2s):
    t, x, v = sin2s
    vc = F.differentiate(t, x, "central")
    vb = F.differentiate(t, x, "backward")
    err_c = np.max(np.abs(vc[1:-1] - v[1:-1]))
    lag_b = np.max(np.abs(vb[1:] - 0.03 * 4 * np.pi * np.cos(4 * np.pi * (t[1:] - 0.001))))
    assert err_c < 1e-3  # second order, no lag
    assert lag_b < 1e-3  # backward difference = velocity half a sample (1 ms) earlier
    assert np.max(np.abs(vb[1:] - v[1:])) > 10 * err_c


def test_missing_table_3_13_coefficient_can_be_fitted_by_us(sin2s):
    """A known c_3 is recovered from data made with it, all other coefficients fixed."""
    t, x, v = sin2s
    true = P.polynomial_table_3_13(c3_negative=-123.4e3).models[P.ALL_CURRENTS]
    six = _six(t, x, v, lambda x, v, i: true.force(v, i, x), currents=(0.0, 0.25, 0.5, 0.75))
    start = P.polynomial_table_3_13(c3_negative=0.0).models[P.ALL_CURRENTS]
    assert F.fit_missing_coefficient(start, six, "neg", "c", 3) == pytest.approx(-123.4e3, rel=1e-6)
