"""Current command for a desired force, as the seed's vehicle study does it (Ch. 5.2.3):
invert the polynomial model (eq. 21) and clamp to [0, I_max]; when the demand is zero switch
the current off, and the 0 A Kwok model gives the force that is then delivered."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from baja_control.damper.kernels import FloatArray
from baja_control.damper.models.kwok import KwokModel
from baja_control.damper.models.polynomial import PolynomialModel, poly_command_kernel


class CurrentCommand:
    """``cmd(force_demand_n, velocity_mps, selector, displacement_m) -> (current_a, force_n)``.

    All arguments broadcast (e.g. shape (4,) for the corners). ``selector``: sign of the
    acceleration (or of the displacement, for a displacement-split model); ignored for a
    plain polynomial. ``force_n`` is the force the damper delivers at the returned current:
    the polynomial force at the clamped current, or the off-state Kwok force where the demand
    is zero (|demand| <= ``zero_band_n``)."""

    def __init__(self, model: PolynomialModel, off_state: KwokModel, zero_band_n: float = 0.0) -> None:
        self.model = model
        self.off_state = off_state
        self.zero_band_n = float(zero_band_n)
        o = off_state
        self._kwok = (o.c_ns_per_m, o.k_n_per_m, o.alpha_n, o.beta_s_per_m, o.delta, o.f0_n)
        self._kwok_arr = np.array(self._kwok, dtype=float)

    def off_force(self, displacement_m: npt.ArrayLike, velocity_mps: npt.ArrayLike) -> FloatArray:
        """0 A Kwok force (eq. 14-15) without input checks (the 100 Hz path)."""
        c, k, a, b, d, f0 = self._kwok
        x, v = np.asarray(displacement_m, np.float64), np.asarray(velocity_mps, np.float64)
        return c * v + k * x + a * np.tanh(b * v + d * np.sign(x)) + f0

    def __call__(
        self,
        force_demand_n: npt.ArrayLike,
        velocity_mps: npt.ArrayLike,
        selector: npt.ArrayLike,
        displacement_m: npt.ArrayLike,
    ) -> tuple[FloatArray, FloatArray]:
        f, v, s, x = force_demand_n, velocity_mps, selector, displacement_m
        if (
            type(f) is np.ndarray
            and type(v) is np.ndarray
            and type(s) is np.ndarray
            and type(x) is np.ndarray
            and all(a.ndim == 1 and a.dtype == np.float64 and a.shape == f.shape for a in (f, v, s, x))
        ):  # fast path: e.g. four corners as float64 arrays
            out_i, out_f = np.empty_like(f), np.empty_like(f)
            sel = s if self.model.split != "none" else v
            poly_command_kernel(
                f, v, sel, x, self.model._coeffs, self.model.i_max_a, self.zero_band_n, self._kwok_arr, out_i, out_f
            )
            return out_i, out_f
        demand = np.asarray(force_demand_n, dtype=float)
        current, force = self.model.current_and_force(demand, velocity_mps, selector)
        off = np.abs(demand) <= self.zero_band_n
        if np.any(off):
            current = np.where(off, 0.0, current)
            force = np.where(off, self.off_force(displacement_m, velocity_mps), force)
        return current, force
