"""ISO 8608 roads: PSD per class (Welch), variance, seed determinism, track coherence."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np
import pytest
from scipy.signal import csd, welch

from baja_control.errors import ModelInputError
from baja_sim.road.iso8608 import (
    GD_N0,
    elevation_variance,
    iso8608_road,
    psd_gd,
    track_coherence,
)

DS = 0.05
LENGTH = 2000.0
BANDS = np.geomspace(0.03, 2.5, 12)


def test_class_values_are_iso_table():
    # ISO 8608 Table 1 geometric means Gd(n0 = 0.1 cycles/m) [1e-6 m^3]
    table = dict(A=16, B=64, C=256, D=1024, E=4096, F=16384, G=65536, H=262144)
    for k, v in table.items():
        assert GD_N0[k] == pytest.approx(v * 1e-6)
    assert psd_gd(0.2, "C") == pytest.approx(256e-6 / 4)  # w = 2


@pytest.mark.parametrize("road_class", list("ABCDEFGH"))
def test_psd_matches_class_within_tolerance(road_class):
    """Welch PSD (4096-sample Hann segments) in 11 log bands 0.03-2.5 cycles/m within 15 %
    of Gd(n): the scatter of a Welch estimate of one 2 km realisation is about +-10 %."""
    r = iso8608_road(road_class, LENGTH, seed=10 + ord(road_class), ds_m=DS)
    for z in (r.z_left_m, r.z_right_m):
        f, p = welch(z, fs=1 / DS, nperseg=4096)
        for lo, hi in pairwise(BANDS):
            m = (f >= lo) & (f < hi)
            ratio = p[m].mean() / psd_gd(f[m], road_class).mean()
            assert abs(ratio - 1) < 0.15, (road_class, lo, hi, ratio)


def test_periodogram_lines_equal_gd_exactly():
    """The synthesis puts each cosine on an FFT line of the full record, so the one-sided
    periodogram of the whole (periodic) record equals Gd(n_k) line by line."""
    n = 20000
    r = iso8608_road("B", (n - 1) * DS, seed=1, ds_m=DS, n_min=0.011, n_max=2.83)
    assert r.n_samples == n
    for z in (r.z_left_m, r.z_right_m):
        spec = np.fft.rfft(z)
        f = np.fft.rfftfreq(n, DS)
        pxx = 2.0 * np.abs(spec) ** 2 * DS / n
        band = (f >= 0.011) & (f <= 2.83)
        np.testing.assert_allclose(pxx[band], psd_gd(f[band], "B"), rtol=1e-9)
        assert np.all(pxx[~band & (f > 0)] < 1e-20)


def test_variance_matches_closed_form():
    r = iso8608_road("D", LENGTH, seed=5, ds_m=DS, n_min=0.011, n_max=2.83)
    dn = 1.0 / ((r.n_samples + r.n_samples % 2) * DS)
    n_lo = math.ceil(0.011 / dn) * dn  # lowest FFT line inside the band
    expected = elevation_variance("D", n_lo, 2.83)
    assert r.z_left_m.var() == pytest.approx(expected, rel=0.05)
    assert r.z_right_m.var() == pytest.approx(expected, rel=0.05)
    # closed form itself: integral of Gd(n0) (n/n0)^-2
    assert elevation_variance("D", 0.1, 1.0) == pytest.approx(1024e-6 * 0.01 * (10 - 1))


def test_deterministic_by_seed():
    a = iso8608_road("C", 100.0, seed=42)
    b = iso8608_road("C", 100.0, seed=42)
    c = iso8608_road("C", 100.0, seed=43)
    np.testing.assert_array_equal(a.z_left_m, b.z_left_m)
    np.testing.assert_array_equal(a.z_right_m, b.z_right_m)
    assert not np.allclose(a.z_left_m, c.z_left_m)
    d = iso8608_road("C", 100.0, rng=np.random.default_rng(42))
    np.testing.assert_array_equal(a.z_left_m, d.z_left_m)


def test_coherence_model_closed_form():
    # w = 2: rho = x K1(x), x = 2 pi n b; K1(1) = 0.6019072302 (Abramowitz & Stegun Table 9.8)
    b = 1.35
    n1 = 1.0 / (2 * math.pi * b)
    assert track_coherence(n1, b) == pytest.approx(0.6019072302, rel=1e-8)
    assert track_coherence(1e-6, b) == pytest.approx(1.0, abs=1e-4)
    assert track_coherence(5.0, b) < 1e-6
    rho = track_coherence(np.geomspace(0.01, 3, 50), b)
    assert np.all(np.diff(rho) < 0)


def test_generated_tracks_have_the_designed_coherence():
    r = iso8608_road("C", LENGTH, seed=8, ds_m=DS)
    f, pl = welch(r.z_left_m, fs=1 / DS, nperseg=4096)
    _, pr = welch(r.z_right_m, fs=1 / DS, nperseg=4096)
    _, c = csd(r.z_left_m, r.z_right_m, fs=1 / DS, nperseg=4096)
    for lo, hi in pairwise(BANDS):
        m = (f >= lo) & (f < hi)
        measured = c[m].real.mean() / math.sqrt(pl[m].mean() * pr[m].mean())
        designed = float(track_coherence(math.sqrt(lo * hi), r.track_width_m))
        assert measured == pytest.approx(designed, abs=0.05), (lo, hi)


def test_errors():
    with pytest.raises(ModelInputError, match="class"):
        iso8608_road("I", 10.0)
    with pytest.raises(ModelInputError, match="n_min"):
        iso8608_road("C", 10.0, n_min=3.0, n_max=2.0)
    with pytest.raises(ModelInputError, match="Nyquist"):
        iso8608_road("C", 10.0, ds_m=0.5, n_max=2.83)
