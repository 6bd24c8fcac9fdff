"""Bingham model (seed eq. 9) and the modified arctan Bingham model with a delayed velocity
(eq. 36, Ch. 3.2.1). SI: v [m/s], F [N] tension positive."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.damper.models._arrays import finite, time_step
from baja_control.params import Params, param


@dataclass(frozen=True)
class BinghamModel(Params):
    """F = Fc sgn(v) + c v + F0 (eq. 9); one current level."""

    fc_n: float = param(500.0, unit="N", lo=0.0, source="seed eq. 9 (Coulomb friction force)")
    c_ns_per_m: float = param(2000.0, unit="N s/m", lo=0.0, source="seed eq. 9 (viscous coefficient)")
    f0_n: float = param(-140.0, unit="N", source="seed eq. 9 (accumulator offset; negative = pushes out)")

    def force(self, velocity_mps: npt.ArrayLike) -> np.ndarray:
        v = finite("velocity_mps", velocity_mps)
        return self.fc_n * np.sign(v) + self.c_ns_per_m * v + self.f0_n


@dataclass(frozen=True)
class ModifiedBinghamModel(Params):
    """F = Fc (2/pi) atan(b v(t - delay)) + c v(t - delay) + F0 (eq. 36, delay Ch. 3.2.1)."""

    fc_n: float = param(1000.0, unit="N", lo=0.0, source="seed eq. 36")
    b_s_per_m: float = param(30.0, unit="s/m", lo=0.0, source="seed eq. 36 (form factor)")
    c_ns_per_m: float = param(800.0, unit="N s/m", lo=0.0, source="seed eq. 36")
    f0_n: float = param(-140.0, unit="N", source="seed eq. 36 (accumulator offset)")
    delay_s: float = param(0.0, unit="s", lo=0.0, hi=0.1, source="seed Ch. 3.2.1 (velocity delay, Tables 3-3/3-4)")

    def force(self, velocity_mps: npt.ArrayLike) -> np.ndarray:
        """Force for an already delayed velocity [m/s]."""
        v = finite("velocity_mps", velocity_mps)
        return self.fc_n * (2.0 / np.pi) * np.arctan(self.b_s_per_m * v) + self.c_ns_per_m * v + self.f0_n

    def simulate(self, time_s: npt.ArrayLike, velocity_mps: npt.ArrayLike) -> np.ndarray:
        """Force along a series (time on axis 0): the velocity is delayed by ``delay_s``
        (linear interpolation; the first sample is held before the series starts)."""
        dt = time_step("time_s", time_s)
        v = finite("velocity_mps", velocity_mps)
        return self.force(delay_series(v, self.delay_s / dt))


def delay_series(values: np.ndarray, samples: float) -> np.ndarray:
    """``values`` delayed by a (fractional) number of samples along axis 0, first value held."""
    if samples <= 0.0:
        return values
    idx = np.arange(values.shape[0]) - samples
    i0 = np.clip(np.floor(idx).astype(int), 0, values.shape[0] - 1)
    i1 = np.clip(i0 + 1, 0, values.shape[0] - 1)
    w = np.clip(idx - np.floor(idx), 0.0, 1.0)
    w = np.where(idx < 0, 0.0, w).reshape((-1,) + (1,) * (values.ndim - 1))
    delayed: np.ndarray = (1.0 - w) * values[i0] + w * values[i1]
    return delayed
