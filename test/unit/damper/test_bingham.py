import numpy as np
import pytest

from baja_control.damper.models import BinghamModel, ModifiedBinghamModel


def test_bingham_force_velocity_shape():
    m = BinghamModel(fc_n=500.0, c_ns_per_m=2000.0, f0_n=-140.0)
    v = np.linspace(0.01, 0.5, 20)
    fp, fn = m.force(v), m.force(-v)
    np.testing.assert_allclose(fp - fn, 2 * 500.0 + 2 * 2000.0 * v)  # odd part: 2 Fc + 2 c v
    np.testing.assert_allclose(0.5 * (fp + fn), -140.0)  # even part: the offset only
    assert m.force(1e-9) - m.force(-1e-9) == pytest.approx(1000.0, abs=1e-3)  # jump 2 Fc at v = 0
    np.testing.assert_allclose(np.diff(fp) / np.diff(v), 2000.0)  # post-yield slope c
    assert m.force(0.0) == -140.0  # sgn(0) = 0


def test_modified_bingham_tends_to_bingham_for_large_b():
    v = np.array([-0.3, -0.05, 0.05, 0.3])
    b = BinghamModel(fc_n=800.0, c_ns_per_m=600.0, f0_n=-150.0).force(v)
    m = ModifiedBinghamModel(fc_n=800.0, b_s_per_m=1e6, c_ns_per_m=600.0, f0_n=-150.0).force(v)
    np.testing.assert_allclose(m, b, atol=0.1)


def test_modified_bingham_delay_shifts_the_velocity(sin2s):
    t, _x, v = sin2s
    m0 = ModifiedBinghamModel(delay_s=0.0)
    m6 = ModifiedBinghamModel(delay_s=0.006)
    f6 = m6.simulate(t, v)
    np.testing.assert_allclose(f6[3:], m0.simulate(t, v)[:-3])  # 6 ms = 3 samples at 500 Hz
