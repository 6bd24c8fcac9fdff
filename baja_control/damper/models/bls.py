"""Generalised batch least squares model with the seed's regressor (eq. 37, no measured force)
and its inverse (eq. 38-41). theta = (theta_1 .. theta_14, F0); SI units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.damper.models._arrays import finite
from baja_control.params import Params, param

#: Regressor terms of eq. 37 in order (theta_1..theta_14, then the constant for F0).
REGRESSOR_TERMS: tuple[str, ...] = (
    "v_t",
    "v_t-1",
    "v_t-2",
    "|v_t| x_t",
    "I_t",
    "v_t^3",
    "I_t x_t",
    "I_t v_t",
    "I_t-1 v_t-1",
    "I_t-2 v_t-2",
    "I_t v_t^2",
    "I_t v_t^3",
    "I_t-1 v_t-1^3",
    "I_t-2 v_t-2^3",
    "1",
)
#: indices (0-based) of the terms proportional to I_t (eq. 40, "B"); the rest form "A" (eq. 39).
CURRENT_TERMS = (4, 6, 7, 10, 11)


def _lag(a: np.ndarray, k: int) -> np.ndarray:
    """``a`` delayed by k samples along axis 0, the first sample held."""
    if k == 0:
        return a
    return np.concatenate([np.repeat(a[:1], k, axis=0), a[:-k]], axis=0)


def bls_regressor(displacement_m: npt.ArrayLike, velocity_mps: npt.ArrayLike, current_a: npt.ArrayLike) -> np.ndarray:
    """Rows phi_t of eq. 37 for a series (time axis 0): shape (N, ..., 15).
    The first two rows use the first sample for the missing history."""
    x = finite("displacement_m", displacement_m)
    v = finite("velocity_mps", velocity_mps)
    i = np.broadcast_to(finite("current_a", current_a), x.shape)
    v1, v2, i1, i2 = _lag(v, 1), _lag(v, 2), _lag(i, 1), _lag(i, 2)
    cols = [
        v,
        v1,
        v2,
        np.abs(v) * x,
        i,
        v**3,
        i * x,
        i * v,
        i1 * v1,
        i2 * v2,
        i * v**2,
        i * v**3,
        i1 * v1**3,
        i2 * v2**3,
        np.ones_like(v),
    ]
    return np.stack(cols, axis=-1)


@dataclass(frozen=True)
class BLSModel(Params):
    theta: tuple[float, ...] = param(
        (0.0,) * 15,
        unit="SI per term",
        length=15,
        source="seed eq. 37 regressor; theta_1..theta_14 then F0 (Tables 3-15/3-16 order)",
    )
    i_max_a: float = param(2.0, unit="A", lo=0.0, source="seed Ch. 3.1")

    def force(self, displacement_m: npt.ArrayLike, velocity_mps: npt.ArrayLike, current_a: npt.ArrayLike) -> np.ndarray:
        """Eq. 27 force along a series (history from the series itself)."""
        force: np.ndarray = bls_regressor(displacement_m, velocity_mps, current_a) @ np.asarray(self.theta)
        return force

    def current_for_force(
        self,
        force_n: npt.ArrayLike,
        displacement_m: npt.ArrayLike,
        velocity_mps: npt.ArrayLike,
        velocity_prev_mps: npt.ArrayLike,
        velocity_prev2_mps: npt.ArrayLike,
        current_prev_a: npt.ArrayLike,
        current_prev2_a: npt.ArrayLike,
    ) -> np.ndarray:
        """Eq. 41: I_t = (F - A)/B with A (eq. 39) from the present state and history, B (eq. 40);
        clamped to [0, i_max_a]; 0 A where B == 0. Arguments broadcast (e.g. 4 corners)."""
        th = np.asarray(self.theta)
        x = np.asarray(displacement_m, float)
        v, v1, v2 = (np.asarray(a, float) for a in (velocity_mps, velocity_prev_mps, velocity_prev2_mps))
        i1, i2 = np.asarray(current_prev_a, float), np.asarray(current_prev2_a, float)
        a = (
            th[0] * v
            + th[1] * v1
            + th[2] * v2
            + th[3] * np.abs(v) * x
            + th[5] * v**3
            + th[8] * i1 * v1
            + th[9] * i2 * v2
            + th[12] * i1 * v1**3
            + th[13] * i2 * v2**3
            + th[14]
        )
        b = th[4] + th[6] * x + th[7] * v + th[10] * v**2 + th[11] * v**3
        with np.errstate(divide="ignore", invalid="ignore"):
            i = (np.asarray(force_n, float) - a) / b
        return np.clip(np.where(np.isfinite(i), i, 0.0), 0.0, self.i_max_a)
