import numpy as np
import pytest

from baja_control.damper import fitting as F
from baja_control.errors import DataError


@pytest.fixture
def good(sin2s):
    t, x, v = sin2s
    return t.copy(), x.copy(), np.full(t.size, 1.0), 1500.0 * v - 140.0


def test_nan_is_named(good):
    t, x, i, f = good
    f[17] = np.nan
    with pytest.raises(DataError, match=r"force_n is nan at sample 17"):
        F.prepare(t, x, i, f)


def test_non_increasing_time(good):
    t, x, i, f = good
    t[40] = t[39]
    with pytest.raises(DataError, match="sample 40: time_s does not increase"):
        F.prepare(t, x, i, f)


def test_non_uniform_time(good):
    t, x, i, f = good
    t[40:] += 0.001  # half a period: more than two stamps of the 20 % accepted jitter
    with pytest.raises(DataError, match=r"sample 40: sample period 0.003 s .* expected within 40.0%"):
        F.prepare(t, x, i, f)


def test_too_few_samples(good):
    t, x, i, f = good
    with pytest.raises(DataError, match="10 samples; expected at least"):
        F.prepare(t[:10], x[:10], i[:10], f[:10])


def test_length_mismatch(good):
    t, x, i, f = good
    with pytest.raises(DataError, match="current_a has 999 samples"):
        F.prepare(t, x, i[:-1], f)


def test_single_current_for_current_dependent_models(good):
    s = F.prepare(*good)
    for name in ("polynomial", "polynomial_split", "bls", "tanh"):
        with pytest.raises(DataError, match="single current level"):
            F.fit_model(name, [s])


def test_current_step_for_per_level_models(good):
    t, x, i, f = good
    i[500:] = 1.5
    s = F.prepare(t, x, i, f)
    for name in F.PER_LEVEL_MODELS:
        with pytest.raises(DataError, match=r"current steps from 1 A to 1\.5 A"):
            F.fit_model(name, s)


def test_displacement_step_the_model_cannot_follow(good):
    t, x, i, f = good
    x[300:] += 0.02  # 20 mm in 2 ms = 10 m/s
    with pytest.raises(DataError, match=r"displacement steps by 0\.02.* m .* cannot follow"):
        F.prepare(t, x, i, f)


def test_force_step_the_model_cannot_follow(good):
    t, x, i, f = good
    f[300:] += 3000.0
    with pytest.raises(DataError, match=r"force steps by .* cannot follow"):
        F.prepare(t, x, i, f)


def test_unknown_model(good):
    with pytest.raises(DataError, match="expected one of"):
        F.fit_model("spencer", F.prepare(*good))


@pytest.mark.parametrize("max_delay_s", [-0.01, float("nan")])
def test_modified_bingham_rejects_a_delay_range_below_zero(good, max_delay_s):
    s = F.prepare(*good)
    with pytest.raises(DataError, match=r"max_delay_s .*; expected a delay >= 0 s"):
        F.fit_modified_bingham(s, max_delay_s=max_delay_s)
