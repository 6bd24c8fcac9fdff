"""Comfort values of an acceleration record (ISO 2631-1:1997 Ch. 6, BS 6841:1987).

- weighted RMS  a_w = sqrt(mean(a_w(t)^2))                 [m/s^2]
- VDV           (integral a_w(t)^4 dt)^(1/4)                [m/s^1.75]
- crest factor  max |a_w(t)| / a_w                          [1]
- running RMS   ISO 2631-1 eq. 2 with exponential integration, tau = 1 s;
                its maximum is the MTVV                      [m/s^2]
- unweighted RMS of the record (mean included)              [m/s^2]

Signals are weighted by :func:`baja_sim.metrics.weighting.apply_weighting`
(exact analog response by default; non-uniform time stamps resampled
linearly first). The whole record is used, including the weighting's start-up
transient, as a meter switched on at the first sample would.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.metrics.weighting import apply_weighting, get_weighting


def rms(x, axis: int = -1):
    """Root mean square along ``axis`` (mean not removed)."""
    x = np.asarray(x, dtype=np.float64)
    return np.sqrt(np.mean(x * x, axis=axis))


def _weighted(accel, weighting, fs_hz, time_s, axis, method="fft"):
    return apply_weighting(accel, weighting, fs_hz=fs_hz, time_s=time_s, axis=axis, method=method)


def weighted_rms(accel, weighting: str, fs_hz: float | None = None, time_s=None, axis: int = -1, method: str = "fft"):
    """Frequency-weighted RMS acceleration [m/s^2]."""
    y, _ = _weighted(accel, weighting, fs_hz, time_s, axis, method)
    return rms(y, axis=axis)


def vdv_of_weighted(weighted, fs_hz: float, axis: int = -1):
    """Vibration dose value of an already weighted signal [m/s^1.75]."""
    y = np.asarray(weighted, dtype=np.float64)
    y2 = y * y  # y**4 as two squares: the general power is 100x slower (same value to an ulp)
    return (np.sum(y2 * y2, axis=axis) / fs_hz) ** 0.25


def vdv(accel, weighting: str, fs_hz: float | None = None, time_s=None, axis: int = -1, method: str = "fft"):
    """Vibration dose value (fourth-power, ISO 2631-1 eq. 5) [m/s^1.75]."""
    y, fs = _weighted(accel, weighting, fs_hz, time_s, axis, method)
    return vdv_of_weighted(y, fs, axis)


def crest_factor(accel, weighting: str, fs_hz: float | None = None, time_s=None, axis: int = -1, method: str = "fft"):
    """Peak of |weighted acceleration| over its RMS [1]."""
    y, _ = _weighted(accel, weighting, fs_hz, time_s, axis, method)
    return np.max(np.abs(y), axis=axis) / rms(y, axis=axis)


def running_rms(weighted, fs_hz: float, tau_s: float = 1.0) -> np.ndarray:
    """Exponentially averaged running RMS of a weighted signal (last axis) [m/s^2].

    Discrete form of ISO 2631-1 eq. 2: m_n = e^(-dt/tau) m_(n-1) + (dt/tau) a_n^2,
    result sqrt(m_n); MTVV is its maximum.
    """
    from scipy.signal import lfilter

    if not (tau_s > 0 and fs_hz > 0):
        raise ModelInputError(f"running_rms: tau_s = {tau_s!r}, fs_hz = {fs_hz!r}; expected positive values")
    y = np.asarray(weighted, dtype=np.float64)
    dt = 1.0 / fs_hz
    decay = math.exp(-dt / tau_s)
    return np.sqrt(lfilter([dt / tau_s], [1.0, -decay], y * y, axis=-1))


@dataclass(frozen=True)
class ComfortSummary:
    """Comfort values of one record (see module doc for definitions and units)."""

    weighting: str
    weighted_rms: float  # [m/s^2]
    vdv: float  # [m/s^1.75]
    crest_factor: float  # [1]
    mtvv: float  # [m/s^2], max of the 1 s running RMS
    unweighted_rms: float  # [m/s^2]
    duration_s: float
    fs_hz: float  # rate of the (possibly resampled) uniform grid [Hz]

    def as_dict(self) -> dict[str, float | str]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def comfort_summary(
    accel, weighting: str, fs_hz: float | None = None, time_s=None, method: str = "fft"
) -> ComfortSummary:
    """All comfort values of a 1-D acceleration record [m/s^2]."""
    wd = get_weighting(weighting)
    x = np.asarray(accel, dtype=np.float64)
    if x.ndim != 1:
        raise ModelInputError(f"comfort_summary: accel has shape {x.shape}; expected a 1-D record")
    y, fs = apply_weighting(x, wd.name, fs_hz=fs_hz, time_s=time_s, method=method)
    a_w = float(rms(y))
    peak = float(np.max(np.abs(y)))
    return ComfortSummary(
        weighting=wd.name,
        weighted_rms=a_w,
        vdv=float(vdv_of_weighted(y, fs)),
        crest_factor=peak / a_w if a_w > 0 else float("nan"),
        mtvv=float(np.max(running_rms(y, fs))),
        unweighted_rms=float(rms(x)),
        duration_s=y.size / fs,
        fs_hz=fs,
    )
