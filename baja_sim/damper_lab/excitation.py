"""The seed's damper test program (Table 3-1) and the excitation signals of Ch. 3.2.

Sinusoids: x(t) = a sin(2 pi f t), a = amplitude. Table 3-1 prints "Stroke [mm]"; it is
read as PEAK-TO-PEAK (a = stroke/2) because a 64 mm amplitude would exceed the 73 mm stroke.
The model-development sinusoid of Ch. 3.2 is "30 mm amplitude at 2 Hz" (a = 0.030 m): its peak
velocity 0.377 m/s reproduces F_max = RMS/NRMS of Tables 3-2, 3-3, 3-6 and 3-9 (see presets),
so that statement is taken literally even though Table 3-1 lists a 30 mm stroke at 2 Hz.

Random signals (Table 3-1 sets 45-46): the seed's signals (Fig. 3-7) are not available; it
says they have the frequency content of the damper on the Belgian paving. ASSUMPTION: band-
limited Gaussian displacement with a flat velocity spectrum between 1 and 15 Hz (body and
wheel-hop modes of a Baja car, second-order roll-off outside), scaled to a peak velocity of
0.37 m/s, the value Table 3-7's F_max figures imply at every current (presets). Random #1 and
#2 differ only in the random seed. SYNTHETIC.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError

SAMPLE_RATE_HZ = 500.0  # seed Ch. 3.1 (eDAQ)


def _levels(lo: float, hi: float, step: float) -> tuple[float, ...]:
    return tuple(float(round(v, 4)) for v in np.arange(lo, hi + 1e-9, step))


@dataclass(frozen=True)
class ExcitationSet:
    """One row of Table 3-1."""

    index: int
    stroke_mm: float | None  # peak-to-peak; None for the random signals
    frequency_hz: float | None  # None for the random signals
    currents_a: tuple[float, ...]
    name: str = ""


_A02 = _levels(0.0, 2.0, 0.2)
_A025 = _levels(0.0, 2.0, 0.25)
_ONE = (1.0,)
# (index, stroke, frequency, currents). Blank cells inherit from above as in the printed table;
# rows 3/4 and 16-24 have merged current cells that the extraction garbles: row 4 is read as
# 0.0-2.0/0.25 A, and rows 17-20 (30 mm, 0.5-3 Hz) as 0.0-2.0/0.25 A because Ch. 3.2.4 uses
# 0, 0.25, 0.5, 0.75, 1.25 and 1.75 A of the 30 mm / 2 Hz set; rows 21-24 as 1.0 A.
_ROWS = (
    [
        (1, 64, 0.10, _A02),
        (2, 64, 0.10, _ONE),
        (3, 64, 0.20, _A02),
        (4, 60, 0.25, _A025),
        (5, 60, 0.50, _A025),
        (6, 60, 1.00, _A025),
        (7, 60, 2.00, _A025),
        (8, 60, 2.50, _ONE),
        (9, 60, 3.00, _ONE),
        (10, 60, 3.50, _ONE),
        (11, 55, 0.40, _A02),
        (12, 35, 0.60, _A02),
        (13, 35, 0.80, _A02),
        (14, 35, 1.00, _A02),
        (15, 35, 1.20, _A02),
        (16, 30, 0.10, _ONE),
        (17, 30, 0.50, _A025),
        (18, 30, 1.00, _A025),
        (19, 30, 2.00, _A025),
        (20, 30, 3.00, _A025),
        (21, 30, 4.00, _ONE),
        (22, 30, 5.00, _ONE),
        (23, 30, 6.00, _ONE),
        (24, 30, 7.00, _ONE),
        (25, 28, 1.40, _A02),
        (26, 28, 2.00, _A02),
    ]
    + [(i, 22, f, _A02) for i, f in zip(range(27, 35), (2.2, 2.8, 3.4, 4.0, 4.6, 5.0, 5.6, 6.0))]
    + [
        (35, 20, 7.00, _A02),
        (36, 20, 8.00, _A02),
        (37, 20, 9.00, _A02),
        (38, 20, 10.0, _A02),
        (39, 10, 12.0, _A02),
        (40, 6, 13.0, _A02),
        (41, 5, 14.0, _A02),
        (42, 5, 15.0, _A02),
        (43, 2, 18.0, _A02),
        (44, 2, 20.0, _A02),
    ]
)

TABLE_3_1: tuple[ExcitationSet, ...] = tuple(
    ExcitationSet(i, float(s), float(f), c, f"set{i}_{s}mm_{f:g}Hz") for i, s, f, c in _ROWS
) + (
    ExcitationSet(45, None, None, _A025, "random1"),
    ExcitationSet(46, None, None, _A025, "random2"),
)


def time_vector(duration_s: float, sample_rate_hz: float = SAMPLE_RATE_HZ) -> np.ndarray:
    if duration_s <= 0 or sample_rate_hz <= 0:
        raise ModelInputError(f"duration_s={duration_s}, sample_rate_hz={sample_rate_hz}; expected > 0")
    return np.arange(int(round(duration_s * sample_rate_hz))) / sample_rate_hz


def sinusoid(
    amplitude_m: float, frequency_hz: float, duration_s: float, sample_rate_hz: float = SAMPLE_RATE_HZ
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t [s], x [m], v [m/s]) of x = a sin(2 pi f t); v analytic (the rig's true velocity)."""
    t = time_vector(duration_s, sample_rate_hz)
    w = 2 * np.pi * frequency_hz
    return t, amplitude_m * np.sin(w * t), amplitude_m * w * np.cos(w * t)


def random_displacement(
    name: str = "random1",
    duration_s: float = 20.0,
    peak_velocity_mps: float = 0.37,
    band_hz: tuple[float, float] = (1.0, 15.0),
    max_displacement_m: float = 0.030,
    sample_rate_hz: float = SAMPLE_RATE_HZ,
    seed: int | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, x, v) of a synthetic random displacement (see module docstring). ``name`` random1 or
    random2 selects the default seed (1 or 2). Built in the frequency domain so v is exact."""
    if seed is None:
        seed = {"random1": 1, "random2": 2}.get(name)
        if seed is None:
            raise ModelInputError(f"random_displacement: name {name!r}; expected 'random1' or 'random2' or a seed")
    t = time_vector(duration_s, sample_rate_hz)
    n = t.size
    f = np.fft.rfftfreq(n, 1.0 / sample_rate_hz)
    lo, hi = band_hz
    fs = np.where(f > 0, f, 1.0)
    gain = (fs / lo) ** 2 / (1 + (fs / lo) ** 2) / (1 + (fs / hi) ** 4)  # flat velocity band
    gain[0] = 0.0
    rng = np.random.default_rng(seed)
    spec_v = gain * np.exp(2j * np.pi * rng.random(f.size)) * rng.rayleigh(1.0, f.size)
    spec_x = np.where(f > 0, spec_v / (2j * np.pi * fs), 0.0)
    v = np.fft.irfft(spec_v, n)
    x = np.fft.irfft(spec_x, n)
    taper = np.clip(np.minimum(t, t[-1] - t) / 0.5, 0.0, 1.0)  # 0.5 s fade in/out
    taper = np.sin(0.5 * np.pi * taper) ** 2
    x = x * taper
    v = np.gradient(x, t)  # derivative of the tapered signal (accurate: the signal is smooth)
    scale = peak_velocity_mps / np.max(np.abs(v))
    x, v = x * scale, v * scale
    if np.max(np.abs(x)) > max_displacement_m:
        s = max_displacement_m / np.max(np.abs(x))
        x, v = x * s, v * s
    return t, x, v
