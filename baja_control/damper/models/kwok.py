"""Kwok model (seed eq. 14-15, Kwok et al. 2006): one current level. SI, tension positive."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.damper.models._arrays import finite
from baja_control.params import Params, param


@dataclass(frozen=True)
class KwokModel(Params):
    """F = c v + k x + alpha tanh(beta v + delta sgn(x)) + F0."""

    c_ns_per_m: float = param(1000.0, unit="N s/m", lo=0.0, source="seed eq. 14")
    k_n_per_m: float = param(0.0, unit="N/m", source="seed eq. 14")
    alpha_n: float = param(100.0, unit="N", source="seed eq. 14")
    beta_s_per_m: float = param(20.0, unit="s/m", lo=0.0, source="seed eq. 15")
    delta: float = param(0.5, unit="1", source="seed eq. 15")
    f0_n: float = param(-140.0, unit="N", source="seed eq. 14 (accumulator offset)")

    def force(self, displacement_m: npt.ArrayLike, velocity_mps: npt.ArrayLike) -> np.ndarray:
        x = finite("displacement_m", displacement_m)
        v = finite("velocity_mps", velocity_mps)
        z = np.tanh(self.beta_s_per_m * v + self.delta * np.sign(x))
        return self.c_ns_per_m * v + self.k_n_per_m * x + self.alpha_n * z + self.f0_n
