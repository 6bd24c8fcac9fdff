"""Bouc-Wen model (seed eq. 10-11), per current level and interpolated between levels.

SI parameters (see :mod:`baja_control.damper.kernels` for the equations and the
seed-unit conversion in :mod:`baja_control.damper.presets`). One level = a per-level model."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from baja_control.damper import kernels
from baja_control.damper.kernels import FloatArray
from baja_control.damper.models._arrays import finite, time_step
from baja_control.errors import ConfigError
from baja_control.params import Params, param

_SRC = "seed eq. 10-11 (SI; Tables 3-6/3-7 are in mm: see presets)"


@dataclass(frozen=True)
class BoucWenModel(Params):
    levels_a: tuple[float, ...] = param((1.0,), unit="A", lo=0.0, source="current of each parameter row")
    c_ns_per_m: tuple[float, ...] = param((1500.0,), unit="N s/m", source=_SRC)
    k_n_per_m: tuple[float, ...] = param((1000.0,), unit="N/m", source=_SRC)
    alpha_n: tuple[float, ...] = param((300.0,), unit="N", source=_SRC)
    a_per_m: tuple[float, ...] = param((10000.0,), unit="1/m", lo=0.0, source=_SRC)
    beta_per_m: tuple[float, ...] = param((1000.0,), unit="1/m", source=_SRC)
    gamma_per_m: tuple[float, ...] = param((1000.0,), unit="1/m", source=_SRC)
    n: tuple[float, ...] = param((2.0,), unit="1", lo=1.0, hi=50.0, source=_SRC)
    f0_n: tuple[float, ...] = param((-140.0,), unit="N", source=_SRC)

    def validate(self) -> None:
        cols = self._columns()
        m = len(self.levels_a)
        if m < 1 or any(len(c) != m for c in cols):
            raise ConfigError(
                f"BoucWenModel: every column needs {m} values (one per level); got {[len(c) for c in cols]}"
            )
        if np.any(np.diff(self.levels_a) <= 0):
            raise ConfigError(f"BoucWenModel: levels_a {self.levels_a} must increase strictly")
        bg = np.add(self.beta_per_m, self.gamma_per_m)
        if np.any(bg <= 0):
            raise ConfigError(f"BoucWenModel: beta + gamma = {bg.tolist()}; expected > 0 (bounded z)")

    # Kernel arrays, computed once per instance on first use (cached_property writes the
    # instance __dict__, which a frozen dataclass allows; they are not parameters).
    @cached_property
    def _levels(self) -> FloatArray:
        return np.asarray(self.levels_a, np.float64)

    @cached_property
    def _table(self) -> FloatArray:
        return np.array(self._columns(), dtype=np.float64).T.copy()

    def _columns(self) -> tuple[tuple[float, ...], ...]:
        return (
            self.c_ns_per_m,
            self.k_n_per_m,
            self.alpha_n,
            self.a_per_m,
            self.beta_per_m,
            self.gamma_per_m,
            self.n,
            self.f0_n,
        )

    def table(self) -> tuple[FloatArray, FloatArray]:
        """(levels (n_levels,), table (n_levels, 8)) for :mod:`kernels` (columns TABLE_COLUMNS)."""
        return self._levels.copy(), self._table.copy()

    def z_bound(self, current_a: float) -> float:
        """(A/(beta+gamma))^(1/n) at the interpolated parameters: |z| never exceeds
        max(|z0|, this) for A > 0, beta + gamma > 0, gamma > 0 (gamma = 0 is marginal: round-off
        above the bound then grows without limit on the unloading branch)."""
        _c, _k, _al, a, b, g, n, _f = kernels.bw_params(float(current_a), self._levels, self._table)
        bound: float = (a / (b + g)) ** (1.0 / n)  # float ** float is typed Any (may be complex); a/(b+g) > 0
        return bound

    def simulate(
        self,
        time_s: npt.ArrayLike,
        displacement_m: npt.ArrayLike,
        velocity_mps: npt.ArrayLike,
        current_a: npt.ArrayLike,
        z0: npt.ArrayLike = 0.0,
    ) -> tuple[FloatArray, FloatArray]:
        """Force [N] and z along a series; time axis 0, trailing axes (corners) loop.
        Returns (force, z) with the shape of ``displacement_m``."""
        dt = time_step("time_s", time_s)
        x = finite("displacement_m", displacement_m)
        v = finite("velocity_mps", velocity_mps)
        cur = np.broadcast_to(finite("current_a", current_a), x.shape)
        z0a = np.broadcast_to(np.asarray(z0, float), x.shape[1:])
        xf = x.reshape(x.shape[0], -1)
        vf, cf = v.reshape(xf.shape), cur.reshape(xf.shape)
        zf0 = z0a.reshape(-1)
        force = np.empty_like(xf)
        z = np.empty_like(xf)
        for j in range(xf.shape[1]):
            force[:, j], z[:, j] = kernels.bw_simulate(
                np.ascontiguousarray(xf[:, j]),
                np.ascontiguousarray(vf[:, j]),
                np.ascontiguousarray(cf[:, j]),
                dt,
                self._levels,
                self._table,
                float(zf0[j]),
            )
        return force.reshape(x.shape), z.reshape(x.shape)
