"""Continue a measured two-track road with a random road of the same octave-band spectrum.

The measured samples are kept as they are; beyond them the road is a
random-phase synthesis whose octave-band PSD levels (each track) and band
co-spectrum ratio (left/right) are those of the measured record, estimated by
:func:`baja_sim.road.spectrum.band_spectrum`:

1. Target line spectrum: on the synthesis grid n_k = k / (M ds), G(n_k) is
   the log-log interpolation of the band levels between band centres, then
   rescaled band by band so that its mean over the lines of each band equals
   the measured band level exactly. Lines outside the measured bands (waves
   longer than the record, above the last whole band below Nyquist) are zero:
   the record says nothing about them.
2. Left track: cosines of amplitude sqrt(2 G_L(n_k) dn), phase phi_k uniform
   in [0, 2 pi); right track: amplitude sqrt(2 G_R(n_k) dn), phase
   phi_k +- arccos(rho_band) (random sign), so the band co-spectrum ratio is
   the measured rho_band (the construction of :mod:`baja_sim.road.iso8608`).
   Period M ds >= max(needed length, ``min_period_m``).
3. Seam: the periodic synthesis is circularly shifted (which changes neither
   spectrum nor coherence) to the sample whose height and slope on both
   tracks best match the measured end (least squares, each normalised by the
   synthesis' standard deviation); the small remaining height and slope
   offsets are added and faded out with a raised cosine over ``blend_m``, so
   the road is continuous in height and slope at the seam and its curvature
   there is the synthesis' own.

Deterministic for a given ``seed`` (numpy default_rng).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.spectrum import BandSpectrum, band_spectrum

#: Default random seed of the continuation: fixed so that runs are repeatable.
DEFAULT_CONTINUATION_SEED = 0


@dataclass(frozen=True)
class Continuation:
    """The continued tracks and what they were built from."""

    z_left_m: np.ndarray  # (n_out,) measured samples then synthesis [m]
    z_right_m: np.ndarray
    n_measured: int  # samples kept from the record
    spectrum: BandSpectrum  # the record's band levels (the target)
    shift: int  # circular shift chosen for the seam
    seed: int


def _line_targets(n: np.ndarray, spec: BandSpectrum, levels: np.ndarray) -> np.ndarray:
    """G(n_k) [m^3]: log-log interpolation of band levels, renormalised per band."""
    g = np.zeros(n.size)
    inside = (n >= spec.lo_cpm[0]) & (n < spec.hi_cpm[-1]) & (n > 0)
    logn = np.log(n[inside])
    g[inside] = np.exp(np.interp(logn, np.log(spec.centre_cpm), np.log(levels)))
    for lo, hi, level in zip(spec.lo_cpm, spec.hi_cpm, levels):
        sel = (n >= lo) & (n < hi) & (n > 0)
        if sel.any() and g[sel].mean() > 0:
            g[sel] *= level / g[sel].mean()
    return g


def _line_coherence(n: np.ndarray, spec: BandSpectrum) -> np.ndarray:
    rho = np.ones(n.size)
    for lo, hi, r in zip(spec.lo_cpm, spec.hi_cpm, spec.coherence):
        rho[(n >= lo) & (n < hi)] = r
    return np.clip(rho, -1.0, 1.0)


def synthesise(spec: BandSpectrum, n_samples: int, ds_m: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Periodic two-track synthesis of ``n_samples`` (even) matching ``spec`` (steps 1-2)."""
    if n_samples % 2:
        raise ModelInputError(f"synthesise: n_samples = {n_samples}; expected an even FFT length")
    rng = np.random.default_rng(seed)
    dn = 1.0 / (n_samples * ds_m)
    n = np.arange(n_samples // 2 + 1) * dn
    amp_l = np.sqrt(2.0 * _line_targets(n, spec, spec.gd_left_m3) * dn)
    amp_r = np.sqrt(2.0 * _line_targets(n, spec, spec.gd_right_m3) * dn)
    amp_l[-1] = amp_r[-1] = 0.0  # the Nyquist line has no phase freedom
    phi = rng.uniform(0.0, 2.0 * math.pi, n.size)
    sign = np.where(rng.random(n.size) < 0.5, -1.0, 1.0)
    phi_r = phi + sign * np.arccos(_line_coherence(n, spec))
    scale = n_samples / 2.0  # irfft: 1/N, interior bins doubled by Hermitian symmetry
    yl = np.fft.irfft(amp_l * np.exp(1j * phi) * scale, n_samples)
    yr = np.fft.irfft(amp_r * np.exp(1j * phi_r) * scale, n_samples)
    return yl, yr


def _best_shift(yl: np.ndarray, yr: np.ndarray, end: np.ndarray, end_slope: np.ndarray) -> int:
    """Index k where (y[k], y[k] - y[k-1]) of both tracks is nearest the record's end."""
    cost = np.zeros(yl.size)
    for y, z_end, m_end in ((yl, end[0], end_slope[0]), (yr, end[1], end_slope[1])):
        d = y - np.roll(y, 1)
        cost += ((y - z_end) / max(np.std(y), 1e-15)) ** 2 + ((d - m_end) / max(np.std(d), 1e-15)) ** 2
    return int(np.argmin(cost))


def psd_continuation(
    z_left: np.ndarray,
    z_right: np.ndarray,
    ds_m: float,
    n_out: int,
    *,
    seed: int = DEFAULT_CONTINUATION_SEED,
    blend_m: float = 0.5,
    min_period_m: float = 200.0,
) -> Continuation:
    """Keep the record and continue it to ``n_out`` samples (see module doc)."""
    zl = np.asarray(z_left, dtype=np.float64)
    zr = np.asarray(z_right, dtype=np.float64)
    n_rec = zl.size
    if not (isinstance(n_out, (int, np.integer)) and n_out >= 1):
        raise ModelInputError(f"psd_continuation: n_out = {n_out!r}; expected a positive sample count")
    if not blend_m >= 0:
        raise ModelInputError(f"psd_continuation: blend_m = {blend_m!r}; expected >= 0 [m]")
    spec = band_spectrum(zl, zr, ds_m)
    if n_out <= n_rec:
        return Continuation(zl[:n_out].copy(), zr[:n_out].copy(), n_out, spec, 0, int(seed))
    n_new = n_out - n_rec
    m = max(n_new + 2, int(round(min_period_m / ds_m)))
    m += m % 2
    yl, yr = synthesise(spec, m, ds_m, int(seed))
    end = np.array([zl[-1], zr[-1]])
    end_slope = np.array([zl[-1] - zl[-2], zr[-1] - zr[-2]])  # per sample
    k = _best_shift(yl, yr, end, end_slope)
    yl, yr = np.roll(yl, -k), np.roll(yr, -k)  # y[0] now plays the record's last sample
    x = ds_m * np.arange(1, n_new + 1)  # distance past the record's end [m]
    fade = np.where(x < blend_m, 0.5 + 0.5 * np.cos(np.pi * x / max(blend_m, 1e-12)), 0.0)
    out = []
    for z, y in ((zl, yl), (zr, yr)):
        d0 = z[-1] - y[0]
        d1 = ((z[-1] - z[-2]) - (y[0] - y[-1])) / ds_m  # slope offset [1]
        tail = y[1 : n_new + 1] + (d0 + d1 * x) * fade
        out.append(np.concatenate([z, tail]))
    return Continuation(out[0], out[1], n_rec, spec, k, int(seed))
