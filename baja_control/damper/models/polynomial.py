"""Current-dependent polynomial model (seed eq. 18-20) and its analytic inverse (eq. 21).

F = sum_i (b_i + c_i I) v^i. Plain (one set) or split into two sets by the sign of a
``selector``: the piston acceleration (Table 3-14: the "positive acceleration" set is the lower
loop) or the displacement (Table 3-13). ``selector >= 0`` picks the positive set.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt
from numba import njit

from baja_control.damper.kernels import FloatArray
from baja_control.errors import ModelInputError
from baja_control.params import Params, param

SPLITS = ("none", "acceleration", "displacement")


@njit(cache=True)
def poly_command_kernel(
    force: FloatArray,
    v: FloatArray,
    sel: FloatArray,
    x: FloatArray,
    coeffs: FloatArray,
    i_max: float,
    zero_band: float,
    off: FloatArray,
    out_i: FloatArray,
    out_f: FloatArray,
) -> None:
    """Eq. 21 + clamp + deliverable force per element (1-D float64 arrays of equal length).
    ``coeffs`` (n+1, 4) columns b_pos, c_pos, b_neg, c_neg; ``sel`` >= 0 picks the positive set.
    ``off`` (6,) Kwok c, k, alpha, beta, delta, F0: where |force| <= zero_band the current is 0
    and the Kwok force at displacement ``x`` is returned instead (zero_band < 0 disables)."""
    for j in range(force.shape[0]):
        vv = v[j]
        if abs(force[j]) <= zero_band:
            sx = 1.0 if x[j] > 0.0 else (-1.0 if x[j] < 0.0 else 0.0)
            out_i[j] = 0.0
            out_f[j] = off[0] * vv + off[1] * x[j] + off[2] * np.tanh(off[3] * vv + off[4] * sx) + off[5]
            continue
        col = 0 if sel[j] >= 0.0 else 2
        sb = 0.0
        sc = 0.0
        p = 1.0
        for r in range(coeffs.shape[0]):
            sb += coeffs[r, col] * p
            sc += coeffs[r, col + 1] * p
            p *= vv
        i = (force[j] - sb) / sc if sc != 0.0 else 0.0
        if i < 0.0 or i != i:
            i = 0.0
        elif i > i_max:
            i = i_max
        out_i[j] = i
        out_f[j] = sb + sc * i


_NO_OFF = np.zeros(6)


@dataclass(frozen=True)
class PolynomialModel(Params):
    b_pos: tuple[float, ...] = param((0.0, 1000.0), unit="N s^i/m^i", source="seed eq. 19-20 (b_i, i = 0..n)")
    c_pos: tuple[float, ...] = param((0.0, 1000.0), unit="N s^i/(A m^i)", source="seed eq. 19-20 (c_i)")
    b_neg: tuple[float, ...] = param(
        (), unit="N s^i/m^i", source="seed Tables 3-13/3-14 (negative set); empty if split='none'"
    )
    c_neg: tuple[float, ...] = param((), unit="N s^i/(A m^i)", source="seed Tables 3-13/3-14 (negative set)")
    split: str = param("none", unit="1", choices=SPLITS, source="seed Ch. 2.6.3.2.1, 3.2.4")
    i_max_a: float = param(2.0, unit="A", lo=0.0, source="seed Ch. 2.6.3.2.1 / 5.2.3: current clamped to 0..2 A")

    def validate(self) -> None:
        from baja_control.errors import ConfigError

        n = len(self.b_pos)
        if n < 1 or len(self.c_pos) != n:
            raise ConfigError(f"PolynomialModel: b_pos/c_pos lengths {n}/{len(self.c_pos)}; expected equal and >= 1")
        if self.split == "none":
            if self.b_neg or self.c_neg:
                raise ConfigError("PolynomialModel: b_neg/c_neg given but split='none'; expected empty")
        elif len(self.b_neg) != n or len(self.c_neg) != n:
            raise ConfigError(
                f"PolynomialModel: split={self.split!r} needs b_neg/c_neg of length {n}; "
                f"got {len(self.b_neg)}/{len(self.c_neg)}"
            )

    # Derived arrays, computed once per instance on first use (cached_property writes the
    # instance __dict__, which a frozen dataclass allows; they are not parameters).
    @cached_property
    def _coeffs(self) -> FloatArray:
        """(n+1, 4) columns b_pos, c_pos, b_neg, c_neg: one matmul gives all four sums."""
        neg_b = self.b_neg or self.b_pos
        neg_c = self.c_neg or self.c_pos
        return np.array([self.b_pos, self.c_pos, neg_b, neg_c], dtype=np.float64).T.copy()

    @cached_property
    def _powers(self) -> FloatArray:
        """Exponents 0..n of the velocity."""
        return np.arange(len(self.b_pos), dtype=np.float64)

    @property
    def order(self) -> int:
        return len(self.b_pos) - 1

    def _sums(self, velocity_mps: npt.ArrayLike, selector: npt.ArrayLike | None) -> tuple[FloatArray, FloatArray]:
        v = np.asarray(velocity_mps, dtype=float)
        s: FloatArray = v[..., None] ** self._powers @ self._coeffs  # (..., 4)
        if self.split == "none":
            return s[..., 0], s[..., 1]
        if selector is None:
            raise ModelInputError(f"PolynomialModel(split={self.split!r}): selector (sign of {self.split}) is required")
        pos = np.asarray(selector) >= 0
        return np.where(pos, s[..., 0], s[..., 2]), np.where(pos, s[..., 1], s[..., 3])

    def authority(self, velocity_mps: npt.ArrayLike, selector: npt.ArrayLike | None = None) -> FloatArray:
        """dF/dI = sum_i c_i v^i [N/A] at the state. A physical damper has dF/dI > 0 in
        extension and < 0 in compression; see presets.POLYNOMIAL_VALIDITY for where the seed's
        Table 3-14 violates this."""
        return self._sums(velocity_mps, selector)[1]

    def force(
        self, velocity_mps: npt.ArrayLike, current_a: npt.ArrayLike, selector: npt.ArrayLike | None = None
    ) -> FloatArray:
        """Eq. 20 force [N] at velocity [m/s] and current [A] (not clamped)."""
        sb, sc = self._sums(velocity_mps, selector)
        return sb + sc * np.asarray(current_a, dtype=np.float64)

    def current_for_force(
        self, force_n: npt.ArrayLike, velocity_mps: npt.ArrayLike, selector: npt.ArrayLike | None = None
    ) -> FloatArray:
        """Eq. 21 current [A] for the desired force [N], clamped to [0, i_max_a]
        (0 A where sum c_i v^i is zero)."""
        return self.current_and_force(force_n, velocity_mps, selector)[0]

    def current_and_force(
        self, force_n: npt.ArrayLike, velocity_mps: npt.ArrayLike, selector: npt.ArrayLike | None = None
    ) -> tuple[FloatArray, FloatArray]:
        """(clamped current [A], deliverable force [N] at that current): one evaluation.
        1-D float64 arrays of equal length (e.g. 4 corners) take a numba fast path."""
        f = force_n
        if (
            type(f) is np.ndarray
            and type(velocity_mps) is np.ndarray
            and f.ndim == 1
            and f.shape == velocity_mps.shape
            and f.dtype == np.float64
            and velocity_mps.dtype == np.float64
        ):
            sel = velocity_mps if self.split == "none" else selector
            if type(sel) is np.ndarray and sel.shape == f.shape and sel.dtype == np.float64:
                out_i, out_f = np.empty_like(f), np.empty_like(f)
                poly_command_kernel(
                    f,
                    velocity_mps,
                    sel if self.split != "none" else np.zeros_like(f),
                    f,
                    self._coeffs,
                    self.i_max_a,
                    -1.0,
                    _NO_OFF,
                    out_i,
                    out_f,
                )
                return out_i, out_f
        sb, sc = self._sums(velocity_mps, selector)
        safe = np.where(sc == 0.0, np.inf, sc)  # (F - sb)/inf = 0 A where there is no authority
        i = np.minimum(np.maximum((np.asarray(force_n, dtype=np.float64) - sb) / safe, 0.0), self.i_max_a)
        return i, sb + sc * i
