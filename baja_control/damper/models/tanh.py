"""Current-dependent hyperbolic tangent model (Simon 2001; seed eq. 16) and its inverse (eq. 17).
The seed gives no parameters for this damper; fit them (``fitting.fit_tanh``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.damper.models._arrays import finite
from baja_control.params import Params, param


@dataclass(frozen=True)
class TanhModel(Params):
    """F = (d1 I + d2) (tanh(d3 v) + d4 v + d5)."""

    delta1_n_per_a: float = param(800.0, unit="N/A", source="seed eq. 16")
    delta2_n: float = param(300.0, unit="N", source="seed eq. 16")
    delta3_s_per_m: float = param(20.0, unit="s/m", lo=0.0, source="seed eq. 16")
    delta4_s_per_m: float = param(1.0, unit="s/m", source="seed eq. 16")
    delta5: float = param(-0.1, unit="1", source="seed eq. 16")
    i_max_a: float = param(2.0, unit="A", lo=0.0, source="seed Ch. 3.1 (2 A intermittent)")

    def shape(self, velocity_mps: npt.ArrayLike) -> np.ndarray:
        v = finite("velocity_mps", velocity_mps)
        return np.tanh(self.delta3_s_per_m * v) + self.delta4_s_per_m * v + self.delta5

    def force(self, velocity_mps: npt.ArrayLike, current_a: npt.ArrayLike) -> np.ndarray:
        i = finite("current_a", current_a)
        force: np.ndarray = (self.delta1_n_per_a * i + self.delta2_n) * self.shape(velocity_mps)
        return force

    def current_for_force(self, force_n: npt.ArrayLike, velocity_mps: npt.ArrayLike) -> np.ndarray:
        """Eq. 17, clamped to [0, i_max_a]; 0 A where the velocity shape term is zero."""
        f = finite("force_n", force_n)
        s = self.shape(velocity_mps)
        with np.errstate(divide="ignore", invalid="ignore"):
            i = (f / s - self.delta2_n) / self.delta1_n_per_a
        i = np.where(np.isfinite(i), i, 0.0)
        return np.clip(i, 0.0, self.i_max_a)
