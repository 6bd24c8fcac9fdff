"""Frequency weightings of ISO 2631-1:1997 (Annex A) and BS 6841:1987 (Wb).

Each weighting is the product of four analog sections (p = j 2 pi f):

- band limiting, high-pass:   Hh = p^2 / (p^2 + sqrt(2) w1 p + w1^2)       (2nd-order Butterworth)
- band limiting, low-pass:    Hl = w2^2 / (p^2 + sqrt(2) w2 p + w2^2)
- acceleration-velocity transition:
                              Ht = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)
- upward step:                Hs = (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) * (w5/w6)^2

with w = 2 pi f and the parameters of ISO 2631-1 Table A.2 (Wc, Wd, We, Wf,
Wk) and BS 6841 / ISO 2631-4 (Wb); an infinite frequency drops that term. The
product is multiplied by the overall gain K of ISO 8041 (1.024 for Wb, 1
otherwise).

Digital realisation, two methods (``method=``):

- ``"fft"`` (default, for offline metrics): the uniformly sampled record is
  zero-padded (by its own length plus the filter's settling time) and
  multiplied in the frequency domain by the EXACT analog response H(j 2 pi f)
  at every FFT line up to Nyquist. The magnitude is therefore right at every
  frequency for any sample rate (no bilinear warping near Nyquist), and the
  padding makes the result the causal (linear, not circular) response, with
  the same start-up transient an analog instrument switched on at t = 0 has.
- ``"iir"`` (causal, streaming): bilinear transform of each second-order
  section separately, PRE-WARPED at that section's own characteristic
  frequency so its corner/resonance lands where the analog one is (the
  method of Rimell & Mansfield 2007); a section whose frequency is at or above
  0.45 fs (e.g. the 100 Hz band limit when sampling at 100 Hz) is dropped: the
  sampled signal has no content there and its in-band effect is < 3 %.
  Measured accuracy of the gain: within 1 % of the analog one up to fs/16
  and 6 % up to fs/8 (bilinear warping of the 1/f slopes of Wc/Wd/We); so
  prefer "fft" for metrics of 100 Hz records.

Non-uniform time stamps (bags): :func:`resample_uniform` interpolates
linearly onto a uniform grid at the median sample rate (or a given rate)
before weighting; a weighting must never be applied to non-uniform samples
as if they were uniform.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from baja_control.errors import DataError, ModelInputError

INF = math.inf


@dataclass(frozen=True)
class WeightingDef:
    """Analog parameters of one weighting [Hz, 1]; INF drops a term."""

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    source: str
    gain: float = 1.0  # overall factor K (ISO 8041 Table; 1.024 for Wb)


#: ISO 2631-1:1997 Table A.2, BS 6841:1987 (Wb, also ISO 2631-4:2001).
WEIGHTING_DEFS: dict[str, WeightingDef] = {
    "Wb": WeightingDef(
        "Wb",
        0.4,
        100.0,
        16.0,
        16.0,
        0.55,
        2.5,
        0.9,
        4.0,
        0.95,
        "BS 6841:1987 / ISO 2631-4:2001 Table A.1 / ISO 8041 (K = 1.024); the seed's ride metric, Ch. 5.2.2",
        gain=1.024,
    ),
    "Wc": WeightingDef("Wc", 0.4, 100.0, 8.0, 8.0, 0.63, INF, 1.0, INF, 1.0, "ISO 2631-1 Table A.2"),
    "Wd": WeightingDef("Wd", 0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0, "ISO 2631-1 Table A.2"),
    "We": WeightingDef("We", 0.4, 100.0, 1.0, 1.0, 0.63, INF, 1.0, INF, 1.0, "ISO 2631-1 Table A.2"),
    "Wf": WeightingDef("Wf", 0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.1, 0.80, "ISO 2631-1 Table A.2"),
    "Wk": WeightingDef("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, "ISO 2631-1 Table A.2"),
}
WEIGHTINGS: tuple[str, ...] = tuple(sorted(WEIGHTING_DEFS))


def get_weighting(name: str) -> WeightingDef:
    for key, wdef in WEIGHTING_DEFS.items():
        if key.lower() == str(name).strip().lower():
            return wdef
    raise ModelInputError(f"weighting {name!r}; expected one of {list(WEIGHTINGS)}")


# ----------------------------------------------------------------- analog sections (s-polynomials)


def _sections(wd: WeightingDef) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """Analog sections as (numerator, denominator) s-polynomials (highest power first)
    and each section's characteristic frequency [rad/s] for pre-warping."""
    tau = 2.0 * math.pi
    out: list[tuple[np.ndarray, np.ndarray, float]] = []
    w1 = tau * wd.f1
    out.append((np.array([1.0, 0.0, 0.0]), np.array([1.0, math.sqrt(2.0) * w1, w1 * w1]), w1))
    if math.isfinite(wd.f2):
        w2 = tau * wd.f2
        out.append((np.array([w2 * w2]), np.array([1.0, math.sqrt(2.0) * w2, w2 * w2]), w2))
    if math.isfinite(wd.f4):
        w4 = tau * wd.f4
        num = np.array([1.0 / (tau * wd.f3), 1.0]) if math.isfinite(wd.f3) else np.array([1.0])
        den = np.array([1.0 / (w4 * w4), 1.0 / (wd.q4 * w4), 1.0])
        out.append((num, den, w4))
    if math.isfinite(wd.f5) and math.isfinite(wd.f6):
        w5, w6 = tau * wd.f5, tau * wd.f6
        g = (w5 / w6) ** 2
        num = g * np.array([1.0 / (w5 * w5), 1.0 / (wd.q5 * w5), 1.0])
        den = np.array([1.0 / (w6 * w6), 1.0 / (wd.q6 * w6), 1.0])
        out.append((num, den, math.sqrt(w5 * w6)))
    return out


def weighting_response(name: str, f_hz) -> np.ndarray:
    """Complex analog response H(j 2 pi f) of weighting ``name`` at ``f_hz``."""
    wd = get_weighting(name)
    p = 2j * math.pi * np.asarray(f_hz, dtype=np.float64)
    h = np.full(p.shape, wd.gain, dtype=np.complex128)
    for num, den, _ in _sections(wd):
        h = h * np.polyval(num, p) / np.polyval(den, p)
    return h


def weighting_gain(name: str, f_hz) -> np.ndarray:
    """|H(j 2 pi f)| of the analog definition (including band limiting)."""
    return np.abs(weighting_response(name, f_hz))


def weighting_filter(name: str, fs_hz: float) -> np.ndarray:
    """Digital SOS (n, 6) of weighting ``name`` at ``fs_hz``: per-section pre-warped bilinear."""
    from scipy.signal import bilinear

    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ModelInputError(f"weighting_filter: fs_hz = {fs_hz!r}; expected a positive sample rate [Hz]")
    wd = get_weighting(name)
    sos_rows = []
    for num, den, wc in _sections(wd):
        if wc / (2.0 * math.pi) >= 0.45 * fs_hz:
            continue  # section lies above the band the samples can represent
        fs_eff = wc / (2.0 * math.tan(wc / (2.0 * fs_hz)))  # pre-warp at wc
        b, a = bilinear(num, den, fs=fs_eff)
        b = np.concatenate([np.zeros(3 - b.size), b])  # first-order terms padded to biquads
        a = np.concatenate([np.zeros(3 - a.size), a])
        if a[0] == 0.0:  # first-order section written as a biquad
            b, a = np.roll(b, -1), np.roll(a, -1)
        sos_rows.append(np.concatenate([b / a[0], a / a[0]]))
    sos_rows[0][:3] *= wd.gain
    return np.array(sos_rows)


# ------------------------------------------------------------------------ applying a weighting


def resample_uniform(time_s, values, fs_hz: float | None = None):
    """Linear interpolation of ``values`` (time on the last axis) onto a uniform grid.

    ``fs_hz`` None uses 1 / median(dt). Returns (t_uniform, v_uniform, fs_hz).
    Raises DataError for non-finite or non-increasing stamps.
    """
    t = np.asarray(time_s, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    if t.ndim != 1 or t.size < 4:
        raise DataError(f"time stamps: shape {t.shape}; expected a 1-D array of at least 4 samples")
    if v.shape[-1] != t.size:
        raise DataError(f"values: last axis has {v.shape[-1]} samples but there are {t.size} time stamps")
    if not np.all(np.isfinite(t)):
        raise DataError("time stamps contain NaN or inf")
    if not np.all(np.isfinite(v)):
        raise DataError("acceleration contains NaN or inf")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise DataError(f"time stamps must increase strictly: t[{i}] = {t[i]!r}, t[{i + 1}] = {t[i + 1]!r}")
    if fs_hz is None:
        fs_hz = 1.0 / float(np.median(dt))
    from baja_sim.budget import require_fits

    # the uniform grid holds (span x rate) samples of every row: bounded before it is allocated
    require_fits("resampling", "sample rate", fs_hz, "Hz", 8.0 * (t[-1] - t[0]) * (1 + v.size // t.size))
    n = int(math.floor((t[-1] - t[0]) * fs_hz + 1e-9)) + 1
    tu = t[0] + np.arange(n) / fs_hz
    flat = v.reshape(-1, t.size)
    vu = np.stack([np.interp(tu, t, row) for row in flat]).reshape(v.shape[:-1] + (n,))
    return tu, vu, float(fs_hz)


def _is_uniform(t: np.ndarray) -> bool:
    dt = np.diff(t)
    return bool(dt.size and np.all(dt > 0) and np.ptp(dt) <= 1e-6 * np.median(dt))


def _settling_s(wd: WeightingDef) -> float:
    """Time for the slowest pole's transient to decay by e^-10 [s]."""
    f_low = min(f for f in (wd.f1, wd.f4, wd.f5, wd.f6) if math.isfinite(f))
    return 10.0 / (math.pi * f_low)  # 1/(zeta w) with zeta ~ 0.5, times 10


@lru_cache(maxsize=32)
def _fft_plan(name: str, n: int, fs_hz: float) -> tuple[int, np.ndarray]:
    """(FFT length, weighting response on its rfft grid) for ``n`` samples at ``fs_hz``.

    Cached: a sweep weights thousands of records of one length, and evaluating the
    analog response on the grid costs more than the FFTs themselves.
    """
    from scipy.fft import next_fast_len

    pad = n + int(math.ceil(_settling_s(get_weighting(name)) * fs_hz))
    m = next_fast_len(n + pad, real=True)
    h = weighting_response(name, np.fft.rfftfreq(m, 1.0 / fs_hz))
    if m % 2 == 0:
        h[-1] = h[-1].real  # the Nyquist line of a real signal is real
    h.setflags(write=False)
    return m, h


def _weight_fft(x: np.ndarray, name: str, fs_hz: float) -> np.ndarray:
    from scipy.fft import irfft, rfft

    n = x.shape[-1]
    m, h = _fft_plan(name, n, float(fs_hz))
    return irfft(rfft(x, m, axis=-1) * h, m, axis=-1)[..., :n]


#: Bytes per sample of the FFT grid the weighting allocates: the padded record, its spectrum
#: (complex, half length), the weighting response, their product and the inverse transform.
FFT_BYTES_PER_SAMPLE = 48


def require_weighting_memory(n: int, fs_hz: float, name: str, what: str = "weighting") -> float:
    """Refuse (ConfigError, :func:`baja_sim.budget.require_fits`) a record of ``n`` samples at
    ``fs_hz`` whose FFT grid (the record plus the weighting's settling time) exceeds the
    memory budget; returns the bytes needed."""
    from baja_sim.budget import require_fits

    span_s = n / fs_hz + _settling_s(get_weighting(name))  # the grid is (span) x (rate) samples
    return require_fits(what, "sample rate", fs_hz, "Hz", 2.0 * span_s * FFT_BYTES_PER_SAMPLE)


def apply_weighting(accel, name: str, fs_hz: float | None = None, time_s=None, axis: int = -1, method: str = "fft"):
    """Weighted acceleration of ``accel`` [m/s^2]; returns (weighted, fs_hz).

    Give ``fs_hz`` for a uniformly sampled signal, or ``time_s`` (uniform or
    not; non-uniform is resampled first, see :func:`resample_uniform`, and the
    result is on the uniform grid). ``method`` is "fft" or "iir" (module doc).
    """
    get_weighting(name)
    x = np.moveaxis(np.asarray(accel, dtype=np.float64), axis, -1)
    if time_s is not None:
        t = np.asarray(time_s, dtype=np.float64)
        if t.ndim == 1 and t.size == x.shape[-1] and _is_uniform(t) and fs_hz is None:
            fs_hz = 1.0 / float(np.mean(np.diff(t)))
            if not np.all(np.isfinite(x)):
                raise DataError("acceleration contains NaN or inf")
        else:
            _, x, fs_hz = resample_uniform(t, x, fs_hz)
    elif fs_hz is None:
        raise ModelInputError("apply_weighting: give fs_hz (uniform samples) or time_s")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ModelInputError(f"apply_weighting: fs_hz = {fs_hz!r}; expected a positive sample rate [Hz]")
    if x.shape[-1] < 4:
        raise DataError(f"acceleration has {x.shape[-1]} samples; expected at least 4")
    if not np.all(np.isfinite(x)):
        raise DataError("acceleration contains NaN or inf")
    if method == "fft":
        require_weighting_memory(x.shape[-1], fs_hz, name)
        y = _weight_fft(x, name, fs_hz)
    elif method == "iir":
        from scipy.signal import sosfilt

        y = sosfilt(weighting_filter(name, fs_hz), x, axis=-1)
    else:
        raise ModelInputError(f"apply_weighting: method {method!r}; expected 'fft' or 'iir'")
    return np.moveaxis(y, -1, axis), float(fs_hz)
