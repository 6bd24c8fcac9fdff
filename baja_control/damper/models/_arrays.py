"""Input checks shared by the models (ModelInputError names the argument and the problem)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from baja_control.errors import ModelInputError


def finite(name: str, value: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """``value`` as a float array; raise if any element is NaN or infinite."""
    arr = np.asarray(value, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr.ravel()))[0])
        raise ModelInputError(f"{name}: element {bad} is {float(arr.ravel()[bad])!r}; expected finite numbers")
    return arr


def time_step(name: str, time_s: npt.ArrayLike) -> float:
    """Uniform sample period of a strictly increasing 1-D time vector [s]."""
    t = finite(name, time_s)
    if t.ndim != 1 or t.size < 2:
        raise ModelInputError(f"{name}: shape {t.shape}; expected a 1-D time vector of >= 2 samples")
    d = np.diff(t)
    if np.any(d <= 0):
        raise ModelInputError(f"{name}: time does not increase at sample {int(np.argmax(d <= 0)) + 1}")
    dt = float(np.median(d))
    if np.max(np.abs(d - dt)) > 1e-6 + 1e-3 * dt:
        raise ModelInputError(f"{name}: sample period varies ({d.min():.6g}..{d.max():.6g} s); expected uniform")
    return dt
