"""Error metrics of the seed (Ch. 3.2): RMS error (eq. 34) and NRMS error (eq. 35)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from baja_control.errors import DataError


def rms_error(predicted_n: npt.ArrayLike, measured_n: npt.ArrayLike) -> float:
    """sqrt(mean((F_hat - F)^2)) [N] over all elements (eq. 34)."""
    p, m = np.asarray(predicted_n, float), np.asarray(measured_n, float)
    if p.shape != m.shape or p.size == 0:
        raise DataError(f"rms_error: shapes {p.shape} and {m.shape}; expected equal, non-empty")
    return float(np.sqrt(np.mean((p - m) ** 2)))


def nrms_error_pct(predicted_n: npt.ArrayLike, measured_n: npt.ArrayLike) -> float:
    """RMS / |F_max| x 100 [%] with F_max the measured force of largest magnitude (eq. 35)."""
    fmax = float(np.max(np.abs(np.asarray(measured_n, float))))
    if fmax == 0.0:
        raise DataError("nrms_error_pct: measured force is zero everywhere; NRMS undefined")
    return rms_error(predicted_n, measured_n) / fmax * 100.0
