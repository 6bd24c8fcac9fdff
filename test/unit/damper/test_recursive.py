import numpy as np
import pytest

from baja_control.damper import fitting
from baja_control.damper.metrics import rms_error
from baja_control.damper.models import recursive
from baja_control.errors import ModelInputError
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import ReferenceDamper


@pytest.fixture(scope="module")
def six_sin():
    """SYNTHETIC: reference damper, 30 mm / 2 Hz, six currents (seed Ch. 3.2.5)."""
    d = ReferenceDamper(seed=3)
    t, x, v = excitation.sinusoid(0.03, 2.0, 2.0)
    out = []
    for i in (0.0, 0.25, 0.5, 0.75, 1.25, 1.75):
        r = d.run(t, x, v, i)
        out.append(fitting.prepare(r.time_s, r.displacement_m, r.current_a, r.force_n))
    bls = fitting.fit_bls(out)
    phi, f = fitting.bls_rows(out)
    return bls, phi, f


def test_lms_with_measured_feedback_beats_its_bls_start(six_sin):
    """Table 3-17: LMS (gamma 0.2) from the BLS parameters has a much lower error than BLS."""
    bls, phi, f = six_sin
    rms_bls = rms_error(phi @ np.asarray(bls.model.theta), f)
    fh, _ = recursive.lms(phi, f, np.asarray(bls.model.theta), 0.2)
    assert rms_error(fh, f) < 0.6 * rms_bls


def test_lms_with_calculated_feedback_drifts(six_sin):
    """Ch. 3.2.6.2: without measured force the update only drifts: worse than BLS, the
    parameters keep moving away, and a larger gain makes it much worse."""
    bls, phi, f = six_sin
    th0 = np.asarray(bls.model.theta)
    rms_bls = rms_error(phi @ th0, f)
    fh, th = recursive.lms_calculated(phi, th0, 0.02)
    assert rms_error(fh, f) > rms_bls
    _, th_half = recursive.lms_calculated(phi[: len(f) // 2], th0, 0.02)
    assert np.linalg.norm(th - th0) > 2 * np.linalg.norm(th_half - th0) > 0
    fh_big, _ = recursive.lms_calculated(phi, th0, 0.2)
    assert rms_error(fh_big, f) > 2 * rms_bls


def test_projection_and_rls_converge_on_exact_linear_data(rng):
    m = 5
    theta = rng.normal(0, 3, m)
    phi = rng.normal(0, 1, (2000, m))
    y = phi @ theta
    _, th_p = recursive.projection(phi, y, np.zeros(m), 1.0, 1e-3)
    _, th_r = recursive.rls(phi, y, np.zeros(m), 1.0, 1e6)
    _, th_l = recursive.lms(phi, y, np.zeros(m), 0.05)
    np.testing.assert_allclose(th_p, theta, atol=1e-6)
    np.testing.assert_allclose(th_r, theta, atol=1e-6)
    np.testing.assert_allclose(th_l, theta, atol=1e-6)


def test_recursive_gains_are_checked():
    with pytest.raises(ModelInputError, match="gamma"):
        recursive.lms(np.ones((3, 2)), np.ones(3), np.zeros(2), 1.5)
    with pytest.raises(ModelInputError, match="rho"):
        recursive.projection(np.ones((3, 2)), np.ones(3), np.zeros(2), 1.0, 0.0)
    with pytest.raises(ModelInputError, match="shape"):
        recursive.rls(np.ones((3, 2)), np.ones(3), np.zeros(3))
