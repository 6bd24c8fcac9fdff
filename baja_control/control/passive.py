"""The passive damper's curve and its vertical force at a corner: one numba definition for
the controllers' eq. 59 share (:class:`baja_control.vehicle.PassiveDamperModel`), the
plant (:mod:`baja_sim.vehicle.kernel`) and the batched sweep kernel.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit


@njit(cache=True)
def curve_row(v: float, dv: npt.NDArray[np.float64], dfc: npt.NDArray[np.float64], row: int) -> float:
    """Piecewise-linear passive damper force [N] (tension +) at stroke velocity ``v`` [m/s]
    (extension +) from row ``row`` of the force table ``dfc`` (rows, n) over the breakpoints
    ``dv`` (n,), linearly extrapolated beyond the first and last breakpoints. The table is
    read in place (a row view would cost reference-count updates in the plant's hot loop)."""
    n = dv.shape[0]
    if v <= dv[0]:
        return float(dfc[row, 0] + (dfc[row, 1] - dfc[row, 0]) / (dv[1] - dv[0]) * (v - dv[0]))
    if v >= dv[n - 1]:
        return float(dfc[row, n - 1] + (dfc[row, n - 1] - dfc[row, n - 2]) / (dv[n - 1] - dv[n - 2]) * (v - dv[n - 1]))
    i = 0
    while dv[i + 1] < v:
        i += 1
    w = (v - dv[i]) / (dv[i + 1] - dv[i])
    return float(dfc[row, i] + w * (dfc[row, i + 1] - dfc[row, i]))


@njit(cache=True)
def vertical_force(
    zsu: float, ru: float, scale: float, dv: npt.NDArray[np.float64], dfc: npt.NDArray[np.float64], row: int
) -> float:
    """Vertical passive force [N] (tension +) at the vertical relative velocity ``zsu`` [m/s]
    (extension +): ``k_u * scale * curve(k_u * zsu)`` with the unit's installation ratio
    ``ru`` = k_u [1] and ``scale`` = curve_scale x c_fac [1] (seed eq. 59 subtracts it)."""
    return ru * scale * curve_row(ru * zsu, dv, dfc, row)


@njit(cache=True)
def vertical_forces(
    zsu: npt.NDArray[np.float64],
    ru: npt.NDArray[np.float64],
    scale: float,
    dv: npt.NDArray[np.float64],
    dfc: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> None:
    """:func:`vertical_force` of every corner into ``out``."""
    for i in range(zsu.shape[0]):
        out[i] = vertical_force(zsu[i], ru[i], scale, dv, dfc, i)
