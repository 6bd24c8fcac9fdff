"""Frequency weightings: ISO 2631-1 table values, analog definition, digital realisations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import sosfreqz

from baja_control.errors import DataError, ModelInputError
from baja_sim.metrics.weighting import (
    WEIGHTINGS,
    apply_weighting,
    resample_uniform,
    weighting_filter,
    weighting_gain,
)

# ISO 2631-1:1997 Table 3, one-third-octave band centres (nominal) and weighting factors x 1000
F_BANDS = [
    0.1,
    0.125,
    0.16,
    0.2,
    0.25,
    0.315,
    0.4,
    0.5,
    0.63,
    0.8,
    1.0,
    1.25,
    1.6,
    2.0,
    2.5,
    3.15,
    4.0,
    5.0,
    6.3,
    8.0,
    10.0,
    12.5,
    16.0,
    20.0,
    25.0,
    31.5,
    40.0,
    50.0,
    63.0,
    80.0,
]
WK_TABLE = [
    31.2,
    48.6,
    79.0,
    121,
    182,
    263,
    352,
    418,
    459,
    477,
    482,
    484,
    494,
    531,
    631,
    804,
    967,
    1039,
    1054,
    1036,
    988,
    902,
    768,
    636,
    513,
    405,
    314,
    246,
    186,
    132,
]
WD_TABLE = [
    62.4,
    97.3,
    158,
    243,
    365,
    530,
    713,
    853,
    944,
    992,
    1011,
    1008,
    968,
    890,
    776,
    642,
    512,
    409,
    323,
    253,
    202,
    161,
    125,
    100,
    80.0,
    63.2,
    49.4,
    38.8,
    29.5,
    21.1,
]


@pytest.mark.parametrize("name,table", [("Wk", WK_TABLE), ("Wd", WD_TABLE)])
def test_gains_match_iso_2631_table(name, table):
    """Within 1 %: the table is the analog definition rounded to 3 digits (ISO 8041 allows
    far more, about +-1 dB, for an instrument)."""
    got = weighting_gain(name, F_BANDS)
    np.testing.assert_allclose(got, np.array(table) / 1000.0, rtol=0.01)


def _reference_gain(f, f1, f2, f3, f4, q4, f5=math.inf, q5=1.0, f6=math.inf, q6=1.0, k=1.0):
    """ISO 2631-1 Annex A, eq. A.1-A.4, evaluated directly."""
    p = 2j * math.pi * f
    w = lambda x: 2 * math.pi * x  # noqa: E731
    hh = 1.0 / (1 + math.sqrt(2) * w(f1) / p + (w(f1) / p) ** 2)
    hl = 1.0 / (1 + math.sqrt(2) * p / w(f2) + (p / w(f2)) ** 2)
    ht = (1 + (p / w(f3) if math.isfinite(f3) else 0)) / (1 + p / (q4 * w(f4)) + (p / w(f4)) ** 2)
    hs = 1.0
    if math.isfinite(f5):
        hs = (
            (1 + p / (q5 * w(f5)) + (p / w(f5)) ** 2) / (1 + p / (q6 * w(f6)) + (p / w(f6)) ** 2) * (w(f5) / w(f6)) ** 2
        )
    return k * abs(hh * hl * ht * hs)


@pytest.mark.parametrize(
    "name,params",
    [
        ("Wb", (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024)),  # BS 6841, ISO 8041 K
        ("Wk", (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)),
        ("Wd", (0.4, 100.0, 2.0, 2.0, 0.63)),
        ("Wc", (0.4, 100.0, 8.0, 8.0, 0.63)),
        ("We", (0.4, 100.0, 1.0, 1.0, 0.63)),
        ("Wf", (0.08, 0.63, math.inf, 0.25, 0.86, 0.0625, 0.80, 0.1, 0.80)),
    ],
)
def test_analog_definition(name, params):
    f = np.geomspace(0.02, 200.0, 60)
    ref = np.array([_reference_gain(fi, *params) for fi in f])
    np.testing.assert_allclose(weighting_gain(name, f), ref, rtol=1e-10)


def test_reference_values_at_100_rad_per_s():
    # ISO 8041 reference values of the weighting factor at 100 rad/s (15.915 Hz)
    ref = {"Wb": 0.8126, "Wc": 0.5145, "Wd": 0.1261, "We": 0.06287}
    for name, value in ref.items():
        assert weighting_gain(name, 100.0 / (2 * math.pi)) == pytest.approx(value, rel=5e-4), name


def test_wb_shape():
    # BS 6841 Wb: about 0.4 near 1 Hz (K (2.5/4)^2 = 0.40 step), about 1 between 5 and 8 Hz
    assert weighting_gain("Wb", 1.0) == pytest.approx(0.385, abs=0.01)
    assert 0.95 < weighting_gain("Wb", 5.0) < 1.05 and 0.95 < weighting_gain("Wb", 8.0) < 1.05


@pytest.mark.parametrize("name", WEIGHTINGS)
@pytest.mark.parametrize("fs", [100.0, 500.0, 1000.0])
def test_iir_realisation_follows_analog(name, fs):
    """Pre-warped bilinear sections: within 1 % of the analog gain up to fs/16 and 6 % up to
    fs/8 (bilinear warping of the 1/f slopes of Wc/Wd/We), relative to the peak gain where
    the weighting is tiny (Wf above 1 Hz)."""
    sos = weighting_filter(name, fs)
    for f_max, tol in ((fs / 16, 0.01), (fs / 8, 0.06)):
        f = np.array([fi for fi in F_BANDS if fi <= f_max])
        _, h = sosfreqz(sos, worN=f, fs=fs)
        np.testing.assert_allclose(np.abs(h), weighting_gain(name, f), rtol=tol, atol=1e-3 * tol)


def _sine(f0, fs, duration=40.0):
    t = np.arange(0.0, duration, 1.0 / fs)
    return t, np.sin(2 * np.pi * f0 * t)


@pytest.mark.parametrize("method", ["fft", "iir"])
@pytest.mark.parametrize("name,f0", [("Wk", 1.0), ("Wk", 6.3), ("Wb", 4.0), ("Wd", 2.0), ("Wb", 12.5)])
def test_sample_rate_independence(method, name, f0):
    """Weighted RMS of a sine at 100 Hz and 1 kHz sampling agree within 0.5 % (fft; 1.5 % for
    the IIR, whose 100 Hz realisation is warped near fs/8) and equal |W(f0)|/sqrt(2) within
    1 % (the start-up transient is inside the 40 s record)."""
    out = []
    for fs in (100.0, 1000.0):
        _, x = _sine(f0, fs)
        y, _ = apply_weighting(x, name, fs_hz=fs, method=method)
        out.append(np.sqrt(np.mean(y**2)))
    assert out[0] == pytest.approx(out[1], rel=0.005 if method == "fft" else 0.015)
    assert out[1] == pytest.approx(weighting_gain(name, f0) / math.sqrt(2), rel=0.01)


def test_fft_method_exact_near_nyquist_at_100_hz():
    _, x = _sine(31.5, 100.0)
    y, _ = apply_weighting(x, "Wk", fs_hz=100.0)
    assert np.sqrt(np.mean(y**2)) == pytest.approx(weighting_gain("Wk", 31.5) / math.sqrt(2), rel=0.01)


def test_fft_and_iir_agree_in_time_domain_at_1khz():
    rng = np.random.default_rng(0)
    x = rng.standard_normal(20000)
    a, _ = apply_weighting(x, "Wb", fs_hz=1000.0, method="fft")
    b, _ = apply_weighting(x, "Wb", fs_hz=1000.0, method="iir")
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.03 * np.sqrt(np.mean(a**2))


def test_non_uniform_time_stamps_are_resampled():
    rng = np.random.default_rng(1)
    f0 = 4.0
    t_u, x_u = _sine(f0, 500.0, 30.0)
    ref, _ = apply_weighting(x_u, "Wk", fs_hz=500.0)
    ref_rms = np.sqrt(np.mean(ref**2))
    # jittered 500 Hz stamps (+-30 % of dt), as a bag's receive stamps
    t = np.arange(0.0, 30.0, 1 / 500.0) + rng.uniform(-0.3, 0.3, t_u.size) / 500.0
    y, fs = apply_weighting(np.sin(2 * np.pi * f0 * t), "Wk", time_s=t)
    assert fs == pytest.approx(500.0, rel=0.01)
    assert np.sqrt(np.mean(y**2)) == pytest.approx(ref_rms, rel=0.01)
    # random stamps treated as if uniform would be wrong: resampling must matter
    t2 = np.sort(rng.uniform(0, 30.0, 9000))
    y2, _ = apply_weighting(np.sin(2 * np.pi * f0 * t2), "Wk", time_s=t2)
    assert np.sqrt(np.mean(y2**2)) == pytest.approx(ref_rms, rel=0.03)


def test_resample_uniform_and_errors():
    t = np.array([0.0, 0.1, 0.25, 0.3, 0.4])
    tu, vu, fs = resample_uniform(t, 2 * t, fs_hz=20.0)
    np.testing.assert_allclose(vu, 2 * tu)
    assert fs == 20.0 and tu[-1] <= 0.4
    with pytest.raises(DataError, match="increase"):
        resample_uniform(np.array([0.0, 0.1, 0.1, 0.2]), np.zeros(4))
    with pytest.raises(DataError, match="NaN"):
        apply_weighting(np.array([0.0, np.nan, 0, 0, 0]), "Wk", fs_hz=100.0)
    with pytest.raises(ModelInputError, match="weighting"):
        weighting_gain("Wz", 1.0)
    with pytest.raises(ModelInputError, match="fs_hz"):
        apply_weighting(np.zeros(10), "Wk")
