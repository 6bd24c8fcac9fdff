"""Fits refuse a damper that does not move, and judge force steps by the file's own damper.

The real situation: a random-displacement test at 2.25 V decimated to 500 Hz (Dyke 1996,
docs/real_damper_check.md) steps by -1677 N between two samples at a velocity reversal, where
the Bingham model's own sgn(v) jump is 2 f_c, about 2.9 kN. Reproduced here with a Bingham
damper of f_c = 1450 N sampled at 500 Hz.
"""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.damper import fitting as F
from baja_control.errors import DataError
from baja_sim.damper_lab.excitation import random_displacement, sinusoid

FC_N, C0_NSPM, F0_N = 1450.0, 3000.0, -40.0


def bingham_run(scale: float = 1.0):
    t, x, v = random_displacement("random1", 4.0)
    f = scale * (C0_NSPM * v + FC_N * np.sign(v) + F0_N)
    return t, x, np.full(t.size, 2.25), f


def test_the_bingham_jump_at_a_reversal_is_accepted_and_fitted():
    t, x, i, f = bingham_run()
    steps = np.abs(np.diff(f))
    assert steps.max() > 2.0 * FC_N > 1500.0  # the former fixed 1500 N per sample refused this
    s = F.prepare(t, x, i, f)
    res = F.fit_model("bingham", s)
    assert res.parameters["fc_n"] == pytest.approx(FC_N, rel=1e-6)
    assert res.nrms_pct < 1e-6


def test_a_larger_damper_gets_a_larger_bound():
    t, x, i, f = bingham_run(scale=10.0)  # 14.5 kN of yield force: a bigger damper, same physics
    F.prepare(t, x, i, f)


def test_a_spike_beyond_what_the_damper_can_do_is_refused_naming_the_sample():
    t, x, i, f = bingham_run()
    f[700] += 8000.0  # a load-cell glitch: no velocity reversal, far more than 2 f_c
    with pytest.raises(DataError, match=r"data sample (700|701): force steps by .* the largest step of this file"):
        F.prepare(t, x, i, f)


def test_the_bound_is_the_bingham_jump_with_its_margin():
    t, x, i, f = bingham_run()
    s = F.prepare(t, x, i, f)
    bound = F.force_step_bound(s.velocity_mps, i, f)
    dv = np.abs(np.diff(s.velocity_mps))
    # noise-free Bingham data: the residual is zero, the bound is exactly the margin times the jump
    expected = F.FORCE_STEP_MARGIN * (2.0 * FC_N + C0_NSPM * dv)
    np.testing.assert_allclose(bound, expected, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("model", F.PER_LEVEL_MODELS)
def test_a_damper_that_does_not_move_is_refused_by_every_fit(model):
    t, _, _ = sinusoid(0.030, 2.0, 2.0)
    rng = np.random.default_rng(1)
    x = 1e-6 * rng.standard_normal(t.size)  # sensor noise of a standing rig
    f = 50.0 * rng.standard_normal(t.size)
    with pytest.raises(DataError, match=r"no excitation: displacement range .* expected at least 0\.0001 m"):
        F.fit_model(model, F.prepare(t, x, np.full(t.size, 1.0), f))


def test_a_slow_creep_without_velocity_is_refused():
    t, _, _ = sinusoid(0.030, 2.0, 2.0)
    x = 2e-4 * t  # 0.4 mm over 2 s: 0.2 mm/s, no velocity range
    with pytest.raises(DataError, match=r"velocity range"):
        F.prepare(t, x, np.full(t.size, 1.0), np.zeros(t.size))
