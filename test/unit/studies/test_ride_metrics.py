"""The ride summary a sweep computes per point: the fast path (Wb weighting computed once
for RMS, VDV and crest factor; weighting responses and the 20 Hz low-pass designed once per
rate and length) gives the very bits of the generic metric functions."""

from dataclasses import replace

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_sim.api import ControlChoice, control_settings, load_vehicle
from baja_sim.evaluation import ride_summary
from baja_sim.evaluation.summaries import seed_lowpass
from baja_sim.maneuvers import ride
from baja_sim.metrics.comfort import crest_factor, vdv, weighted_rms
from baja_sim.metrics.weighting import apply_weighting, weighting_response
from baja_sim.studies.batch_control import BatchControl, simulate_controlled_batch


@pytest.fixture(scope="module")
def traces():
    out = []
    sc = ride("belgian_block", 25.0, 2.5)
    for control, gain, c_fac in (("skyhook", 2000.0, 0.3), ("groundhook", 1000.0, 1.0)):
        vp = load_vehicle(c_fac=c_fac)
        bc = BatchControl.from_settings(control_settings(ControlChoice(control, gain, estimator="truth")))
        out.append(simulate_controlled_batch(sc, [vp], [bc])[0])
    return out


def _az(trace, skip_s=1.0):
    return trace.accel_body_mps2[trace.time_s >= trace.time_s[0] + skip_s, 2]


def test_weighted_once_equals_the_three_generic_metrics(traces):
    for tr in traces:
        s = ride_summary(tr)
        az, fs = _az(tr), s["sample_rate_hz"]
        assert s["weighted_rms_wb"] == float(weighted_rms(az, "Wb", fs_hz=fs)) > 0.0
        assert s["vdv_wb"] == float(vdv(az, "Wb", fs_hz=fs))
        assert s["crest_factor_wb"] == float(crest_factor(az, "Wb", fs_hz=fs))


def test_cached_weighting_equals_a_fresh_fft_of_the_response(traces):
    from scipy.fft import irfft, next_fast_len, rfft

    az = _az(traces[0])
    n = az.size
    for name in ("Wb", "Wk"):
        got, _ = apply_weighting(az, name, fs_hz=1000.0)
        again, _ = apply_weighting(az, name, fs_hz=1000.0)
        assert np.array_equal(got, again)
        # independent: a long zero-padded FFT filter of the same analog response
        m = next_fast_len(4 * n, real=True)
        h = weighting_response(name, np.fft.rfftfreq(m, 1e-3))
        h[-1] = h[-1].real
        ref = irfft(rfft(az, m) * h, m)[:n]
        assert np.sqrt(np.mean((got - ref) ** 2)) < 1e-3 * np.sqrt(np.mean(ref**2))


def test_repeat_stays_equal_and_low_pass_design_is_cached(traces):
    first = ride_summary(traces[0])
    ride_summary(traces[1])
    assert ride_summary(traces[0]) == first
    x = traces[0].wheel_vertical_accel_mps2
    np.testing.assert_array_equal(seed_lowpass(x, 1000.0), seed_lowpass(x, 1000.0))


def test_nan_acceleration_is_rejected(traces):
    acc = traces[0].accel_body_mps2.copy()
    acc[1500, 2] = np.nan
    with pytest.raises(DataError):
        ride_summary(replace(traces[0], accel_body_mps2=acc))
