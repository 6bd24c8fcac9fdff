"""Octave-band PSD levels, track coherence and ISO 8608 class of a measured two-track road.

Estimator (used for the measured patch and for anything synthesised from it,
so that both are judged the same way): the one-sided displacement PSD of a
linearly detrended track by a Hann-windowed periodogram of the whole record
(density scaling, so sum(G) dn = variance; the same numbers as
``scipy.signal.periodogram``),
averaged over the periodogram lines inside each octave band.

Bands: ISO 8608 octaves, centred at n_c = 2^k cycles/m with edges n_c / sqrt 2
and n_c sqrt 2 (ISO's range 0.011..2.83 cycles/m is exactly the bands
k = -6..1). A band is used only when it holds at least one periodogram line
above the record's resolution 1/L and lies wholly below the Nyquist
frequency 0.5/ds.

Track coherence: the band co-spectrum ratio

    rho_band = Re sum P_LR / sqrt(sum P_LL sum P_RR)   (sums over the band's lines)

i.e. the real part of the coherency; for an isotropic surface the
cross-spectrum is real and this is the x K1(x) function of
:func:`baja_sim.road.iso8608.track_coherence`.

Class: Gd(n0) (n0 = 0.1 cycles/m) fitted by least squares in log-log with the
ISO waviness w = 2 to the bands inside the ISO range, and the class whose
limits (the geometric means x 2^+-1, i.e. A < 32e-6 m^3 <= B < 128e-6 ...)
contain it. The free-w fit is reported beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.iso8608 import GD_N0, ISO_N_MAX_CPM, ISO_N_MIN_CPM, N0_CPM


@dataclass(frozen=True)
class BandSpectrum:
    """Octave-band levels of one two-track record.

    ``centre_cpm`` (B,) band centres [cycles/m]; ``lo_cpm`` / ``hi_cpm`` edges;
    ``gd_left_m3`` / ``gd_right_m3`` (B,) band-mean one-sided PSD [m^3];
    ``coherence`` (B,) co-spectrum ratio [1]; ``n_lines`` (B,) periodogram
    lines averaged per band.
    """

    centre_cpm: np.ndarray
    lo_cpm: np.ndarray
    hi_cpm: np.ndarray
    gd_left_m3: np.ndarray
    gd_right_m3: np.ndarray
    coherence: np.ndarray
    n_lines: np.ndarray


@dataclass(frozen=True)
class Iso8608Fit:
    """ISO 8608 classification of a band spectrum (both tracks pooled)."""

    road_class: str
    gd_n0_m3: float  # fitted Gd(n0) with w = 2 [m^3]
    gd_n0_free_m3: float  # Gd(n0) of the free-waviness fit [m^3]
    waviness_free: float  # fitted w [1]
    bands_used_cpm: tuple[float, ...]


def _windowed_spectrum(z: np.ndarray, ds_m: float) -> tuple[np.ndarray, np.ndarray, float]:
    """(n, X(n), scale): rFFT of the linearly detrended, periodic-Hann-windowed track, and the
    density scale 1 / (fs sum w^2) (numpy only: scipy.signal costs ~1.5 s to import)."""
    z = np.asarray(z, dtype=np.float64)
    m = z.size
    x = np.arange(m, dtype=np.float64)
    z = z - np.polyval(np.polyfit(x, z, 1), x)
    w = 0.5 - 0.5 * np.cos(2.0 * math.pi * x / m)
    return np.fft.rfftfreq(m, ds_m), np.fft.rfft(z * w), ds_m / float(np.sum(w * w))


def _one_sided(p: np.ndarray, m: int) -> np.ndarray:
    p = p.copy()
    if m % 2:
        p[1:] *= 2.0
    else:
        p[1:-1] *= 2.0  # DC and Nyquist appear once
    return p


def periodogram(z: np.ndarray, ds_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(n [cycles/m], G(n) [m^3]) one-sided PSD of a linearly detrended, Hann-windowed track
    (as ``scipy.signal.periodogram(z, 1/ds, window="hann", detrend="linear")``)."""
    n, x, scale = _windowed_spectrum(z, ds_m)
    return n, _one_sided(np.abs(x) ** 2 * scale, np.asarray(z).size)


def cross_periodogram(zl: np.ndarray, zr: np.ndarray, ds_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(n, P_LR(n)) one-sided cross-spectrum conj(X_L) X_R [m^3], same window and detrend."""
    n, xl, scale = _windowed_spectrum(zl, ds_m)
    _, xr, _ = _windowed_spectrum(zr, ds_m)
    return n, _one_sided(np.conj(xl) * xr * scale, np.asarray(zl).size)


def octave_bands(n_lo_cpm: float, n_hi_cpm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ISO octave bands (centres 2^k) reaching above ``n_lo`` and lying wholly below ``n_hi``."""
    k_lo = math.ceil(math.log2(n_lo_cpm) - 0.5 - 1e-9)  # band whose upper edge exceeds n_lo
    k_hi = math.floor(math.log2(n_hi_cpm) - 0.5 + 1e-9)  # band whose upper edge is <= n_hi
    k = np.arange(k_lo, k_hi + 1, dtype=np.float64)
    c = 2.0**k
    return c, c / math.sqrt(2.0), c * math.sqrt(2.0)


def band_spectrum(
    z_left: np.ndarray, z_right: np.ndarray, ds_m: float, bands: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
) -> BandSpectrum:
    """Octave-band PSD levels and co-spectrum ratio of two tracks (see module doc).

    ``bands`` (centres, lo, hi) defaults to every ISO octave the record resolves;
    pass another record's bands to compare two records band by band.
    """
    zl = np.asarray(z_left, dtype=np.float64)
    zr = np.asarray(z_right, dtype=np.float64)
    if zl.shape != zr.shape or zl.ndim != 1 or zl.size < 16:
        raise ModelInputError(
            f"band_spectrum: tracks of shape {zl.shape} and {zr.shape}; expected equal 1-D arrays of >= 16 samples"
        )
    if not ds_m > 0:
        raise ModelInputError(f"band_spectrum: ds_m = {ds_m!r}; expected a positive spacing [m]")
    n, gl = periodogram(zl, ds_m)
    _, gr = periodogram(zr, ds_m)
    _, plr = cross_periodogram(zl, zr, ds_m)
    resolution = 1.0 / (zl.size * ds_m)
    if bands is None:
        bands = octave_bands(resolution * 1.0001, 0.5 / ds_m)
    c, lo, hi = (np.asarray(b, dtype=np.float64) for b in bands)
    keep_c, keep_lo, keep_hi, lev_l, lev_r, coh, cnt = [], [], [], [], [], [], []
    for cc, a, b in zip(c, lo, hi):
        sel = (n >= a) & (n < b) & (n >= resolution * 0.9999)
        if not sel.any():
            continue
        sl, sr = float(np.sum(gl[sel])), float(np.sum(gr[sel]))
        keep_c.append(cc)
        keep_lo.append(a)
        keep_hi.append(b)
        lev_l.append(sl / sel.sum())
        lev_r.append(sr / sel.sum())
        coh.append(float(np.real(np.sum(plr[sel]))) / math.sqrt(sl * sr) if sl > 0 and sr > 0 else 0.0)
        cnt.append(int(sel.sum()))
    if not keep_c:
        raise ModelInputError("band_spectrum: no octave band holds a periodogram line; record too short")
    arr = lambda x: np.asarray(x, dtype=np.float64)  # noqa: E731
    return BandSpectrum(
        arr(keep_c), arr(keep_lo), arr(keep_hi), arr(lev_l), arr(lev_r), arr(coh), np.asarray(cnt, dtype=np.int64)
    )


def class_of(gd_n0_m3: float) -> str:
    """ISO 8608 class whose limits (geometric mean x 2^+-1) contain Gd(n0) [m^3]."""
    for c, g in GD_N0.items():
        if gd_n0_m3 < 2.0 * g:
            return c
    return "H"


def iso8608_fit(spec: BandSpectrum) -> Iso8608Fit:
    """Fit Gd(n0) (w = 2, and w free) to the bands inside ISO's range; both tracks pooled."""
    sel = (spec.lo_cpm >= ISO_N_MIN_CPM * 0.999) & (spec.hi_cpm <= ISO_N_MAX_CPM * 1.001)
    if sel.sum() < 2:
        raise ModelInputError(
            f"iso8608_fit: {int(sel.sum())} octave band(s) inside {ISO_N_MIN_CPM}..{ISO_N_MAX_CPM} cycles/m; "
            "expected at least 2 (record too short or too coarse)"
        )
    x = np.log10(np.concatenate([spec.centre_cpm[sel]] * 2) / N0_CPM)
    y = np.log10(np.concatenate([spec.gd_left_m3[sel], spec.gd_right_m3[sel]]))
    gd_w2 = 10.0 ** float(np.mean(y + 2.0 * x))
    slope, icpt = np.polyfit(x, y, 1)
    return Iso8608Fit(
        class_of(gd_w2), gd_w2, float(10.0**icpt), float(-slope), tuple(float(v) for v in spec.centre_cpm[sel])
    )
