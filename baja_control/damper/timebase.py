"""The time base of a damper test file: a regular grid fitted to its time stamps.

Logger files round their time column: a 500.8 Hz file written with 6 significant digits has
0.1 ms stamps from t = 10 s to 100 s, so its periods read 0.0019 or 0.0020 s (5 % apart)
although the sampling is regular. The models integrate on a fixed step and the velocity is a
difference quotient, so rounded stamps would only add noise: the time base is the least-squares
line t_k = t_0 + k T through the stamps, once the stamps are shown to be a jittered regular
grid. Refused (DataError naming the file and line): time that does not increase, a period
further than 2 ``tolerance`` T from the mean period T (a period is the difference of two
stamps, each allowed ``tolerance`` T of jitter; a lost or repeated sample changes a period by
100 %, more than 2 ``tolerance`` < 1), and a stamp further than ``tolerance`` T from the fitted
grid (a clock that drifts or a rate that changes part-way).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.errors import DataError

#: Accepted deviation of a stamp from the fitted grid as a fraction of the mean period (a
#: period may deviate by twice this). Rounding stamps to a step q moves each stamp by q/2 and
#: each period by less than q; 0.2 accepts rounding up to 0.4 of a period (6 significant
#: digits up to t = 100 s at 500 Hz, where 0.1 ms is 0.05 T, and at 3 kHz, where it is 0.30 T) and
#: still refuses a single lost or repeated sample (a period 100 % off) with a 2.5x margin.
PERIOD_TOLERANCE = 0.2


@dataclass(frozen=True)
class TimeBase:
    """``time_s``: the fitted regular grid [s]; ``period_s``: its step [s];
    ``max_stamp_deviation_s``: largest |stamp - grid| [s] (0 for exactly regular stamps)."""

    time_s: np.ndarray
    period_s: float
    max_stamp_deviation_s: float


def where(name: str, lines: npt.ArrayLike | None, k: int) -> str:
    """'<name> line <L>' for sample k when file line numbers are known, else '<name> sample k'."""
    return f"{name} line {int(np.asarray(lines)[k])}" if lines is not None else f"{name} sample {k}"


def regular_grid(
    time_s: np.ndarray, *, name: str = "data", lines: npt.ArrayLike | None = None, tolerance: float = PERIOD_TOLERANCE
) -> TimeBase:
    """Fit and check the grid (module docstring). ``lines``: file line number of each sample
    (for the error messages), or None."""
    if not 0.0 < tolerance < 0.5:
        raise DataError(
            f"{name}: period tolerance {tolerance!r}; expected 0 < tolerance < 0.5 of the period "
            "(at 0.5 a lost sample could pass)"
        )
    t = np.asarray(time_s, float)
    d = np.diff(t)
    if np.any(d <= 0):
        k = int(np.flatnonzero(d <= 0)[0]) + 1
        raise DataError(
            f"{where(name, lines, k)}: time_s does not increase ({float(t[k - 1])!r} -> {float(t[k])!r} s); "
            "expected strictly increasing time"
        )
    period = (t[-1] - t[0]) / (t.size - 1)
    dev = np.abs(d - period)
    if dev.max() > 2.0 * tolerance * period:
        k = int(np.argmax(dev)) + 1
        raise DataError(
            f"{where(name, lines, k)}: sample period {d[k - 1]:.6g} s ({float(t[k - 1])!r} -> {float(t[k])!r} s) is "
            f"{dev[k - 1] / period:.1%} off the mean {period:.6g} s; expected within {2.0 * tolerance:.1%} "
            f"(two stamps of {tolerance:.1%} jitter each; a gap, a lost or repeated sample, or non-uniform sampling)"
        )
    k_idx = np.arange(t.size, dtype=float)
    slope, intercept = np.polyfit(k_idx, t, 1)
    grid = intercept + slope * k_idx
    off = np.abs(t - grid)
    if off.max() > tolerance * slope:
        k = int(np.argmax(off))
        raise DataError(
            f"{where(name, lines, k)}: time stamp {float(t[k])!r} s is {off[k] / slope:.0%} of a period off the "
            f"regular {1.0 / slope:.6g} Hz grid through the stamps; expected within {tolerance:.1%} "
            "(the sampling rate changes part-way)"
        )
    return TimeBase(grid, float(slope), float(off.max()))
