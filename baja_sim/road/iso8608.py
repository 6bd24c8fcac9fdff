"""ISO 8608 random roads of class A-H on two partially correlated tracks.

Displacement PSD (one-sided, spatial frequency n in cycles/m)::

    Gd(n) = Gd(n0) (n / n0)^-w,   n0 = 0.1 cycles/m,  w = 2 (waviness)

with the geometric-mean Gd(n0) of each class (ISO 8608:1995 Table 1):
A 16, B 64, C 256, D 1024, E 4096, F 16384, G 65536, H 262144 x 1e-6 m^3.

Synthesis: random-phase superposition of cosines on the FFT grid
n_k = k / (N ds) for n_min <= n_k <= n_max, amplitude sqrt(2 Gd(n_k) dn) and
phase uniform in [0, 2 pi), summed by an inverse real FFT. The road is
therefore periodic with period N ds (its length); its variance is
sum Gd(n_k) dn ~ Gd(n0) n0^2 (1/n_min - 1/n_max) for w = 2
(:func:`elevation_variance`).

Track coherence: the surface is taken as ISOTROPIC (homogeneous, no
preferred direction), whose 1-D spectrum is n^-w. Then the cross-spectrum of
two parallel tracks a distance b apart, divided by the auto-spectrum, is real
(Kamash & Robson 1978)::

    rho(n) = 2^(1-nu) / Gamma(nu) * x^nu K_nu(x),  x = 2 pi n b,  nu = w / 2

(for w = 2: rho = x K1(x)): 1 for long waves (both wheels rise together),
falling to 0.5 at about x = 1.6 (n = 0.19 cycles/m for b = 1.35 m). The right
track uses the left track's amplitudes with the phase phi_k +- arccos(rho_k)
(random sign), so both tracks have exactly the class PSD line by line and the
co-spectrum ratio is exactly rho(n_k). Deterministic for a given seed.
"""

from __future__ import annotations

import math

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.profile import DEFAULT_TRACK_WIDTH_M, RoadProfile

N0_CPM = 0.1  # reference spatial frequency [cycles/m]
#: Geometric mean Gd(n0) per class [m^3] (ISO 8608 Table 1).
GD_N0: dict[str, float] = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
#: ISO 8608's range of spatial frequencies [cycles/m].
ISO_N_MIN_CPM, ISO_N_MAX_CPM = 0.011, 2.83


def _class_value(road_class: str) -> float:
    key = str(road_class).strip().upper()
    if key not in GD_N0:
        raise ModelInputError(f"ISO 8608: road class {road_class!r}; expected one of A..H")
    return GD_N0[key]


def psd_gd(n_cpm, road_class: str, waviness: float = 2.0) -> np.ndarray:
    """One-sided displacement PSD Gd(n) [m^3] of ``road_class`` at n [cycles/m]."""
    n = np.asarray(n_cpm, dtype=np.float64)
    return _class_value(road_class) * (n / N0_CPM) ** (-waviness)


def elevation_variance(road_class: str, n_min: float, n_max: float, waviness: float = 2.0) -> float:
    """Closed-form integral of Gd(n) over [n_min, n_max] [m^2]."""
    g0 = _class_value(road_class)
    if waviness == 1.0:
        return g0 * N0_CPM * math.log(n_max / n_min)
    p = 1.0 - waviness
    return g0 * N0_CPM**waviness * (n_max**p - n_min**p) / p


def track_coherence(n_cpm, track_width_m: float, waviness: float = 2.0) -> np.ndarray:
    """Isotropic-surface co-spectrum ratio rho(n) of two tracks ``track_width_m`` apart."""
    from scipy.special import gamma, kv

    nu = 0.5 * waviness
    x = 2.0 * math.pi * np.asarray(n_cpm, dtype=np.float64) * track_width_m
    with np.errstate(over="ignore", invalid="ignore"):
        rho = 2.0 ** (1.0 - nu) / gamma(nu) * x**nu * kv(nu, x)
    rho = np.where(x <= 0.0, 1.0, rho)
    return np.clip(np.nan_to_num(rho, nan=0.0), 0.0, 1.0)


def iso8608_road(
    road_class: str = "C",
    length_m: float = 200.0,
    *,
    seed: int | None = 0,
    ds_m: float = 0.01,
    track_width_m: float = DEFAULT_TRACK_WIDTH_M,
    n_min: float = ISO_N_MIN_CPM,
    n_max: float | None = ISO_N_MAX_CPM,
    waviness: float = 2.0,
    rng: np.random.Generator | None = None,
) -> RoadProfile:
    """Random two-track road of ISO 8608 class ``road_class`` (see module doc).

    ``n_max`` None uses half the Nyquist frequency 0.25/ds_m. Lines below the
    FFT resolution 1/length are absent, so for length < 1/n_min the variance
    falls short of the closed form (the provenance states the realised band).
    ``rng`` overrides ``seed``.
    """
    g0 = _class_value(road_class)
    if not (length_m > 0 and ds_m > 0 and track_width_m > 0):
        raise ModelInputError(
            f"iso8608_road: length_m = {length_m!r}, ds_m = {ds_m!r}, track_width_m = "
            f"{track_width_m!r}; expected positive values [m]"
        )
    if n_max is None:
        n_max = 0.25 / ds_m
    if not (0 < n_min < n_max <= 0.5 / ds_m):
        raise ModelInputError(
            f"iso8608_road: n_min = {n_min!r}, n_max = {n_max!r}; expected "
            f"0 < n_min < n_max <= Nyquist 0.5/ds = {0.5 / ds_m:g} cycles/m"
        )
    if not 0.5 <= waviness <= 4.0:
        raise ModelInputError(f"iso8608_road: waviness = {waviness!r}; expected 0.5 <= w <= 4 (ISO: 2)")
    gen = rng if rng is not None else np.random.default_rng(seed)

    n_samples = int(round(length_m / ds_m)) + 1
    n_fft = n_samples + (n_samples % 2)  # even FFT length
    dn = 1.0 / (n_fft * ds_m)
    k = np.arange(n_fft // 2 + 1)
    n = k * dn
    band = (n >= n_min) & (n <= n_max)
    amp = np.zeros(n.size)
    amp[band] = np.sqrt(2.0 * g0 * (n[band] / N0_CPM) ** (-waviness) * dn)
    phi = gen.uniform(0.0, 2.0 * math.pi, n.size)
    sign = np.where(gen.random(n.size) < 0.5, -1.0, 1.0)
    rho = track_coherence(n, track_width_m, waviness)
    phi_r = phi + sign * np.arccos(rho)
    # z(s_j) = sum_k amp_k cos(2 pi n_k s_j + phi_k) = Re sum_k amp_k e^{i phi_k} e^{2 pi i k j / N}
    scale = n_fft / 2.0  # irfft divides by N and doubles interior bins via Hermitian symmetry
    z_left = np.fft.irfft(amp * np.exp(1j * phi) * scale, n_fft)[:n_samples]
    z_right = np.fft.irfft(amp * np.exp(1j * phi_r) * scale, n_fft)[:n_samples]
    realised = (float(n[band].min()), float(n[band].max())) if band.any() else (float("nan"),) * 2
    prov = (
        f"ISO 8608 class {road_class.upper()}, Gd(n0={N0_CPM}) = {g0:.3g} m^3, w = {waviness:g}, "
        f"n = {realised[0]:.4g}..{realised[1]:.4g} cycles/m ({int(band.sum())} lines), "
        f"isotropic track coherence over {track_width_m:g} m, seed {seed if rng is None else 'rng'}"
    )
    return RoadProfile(ds_m, z_left, z_right, f"iso8608:{road_class.upper()}", prov, 0.0, track_width_m)
