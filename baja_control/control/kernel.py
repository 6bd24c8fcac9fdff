"""One control period's per-corner arithmetic (law -> eq. 59 share), the single numba
definition the system controller (:class:`baja_control.control.system.SystemController`)
and the batched sweep kernel (:mod:`baja_sim.studies.batch_control`) both run, with the law's
settings in one row layout (the batched kernel's per-run control row starts with it)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit

from baja_control.control.laws import law_demand
from baja_control.control.mr_share import mr_share_axial

#: Columns of a law row: law code (baja_control.names.LAW_CODES), gain [N s/m], hybrid bias
#: [1], 2-state on/off damping [N s/m], eq. 60 conditions (1) or eq. 7 (0), dissipative only.
R_LAW, R_GAIN, R_BIAS, R_CON, R_COFF, R_USE_DV, R_DISSIPATIVE = range(7)
N_LAW = 7


def law_row(
    code: int,
    gain_nspm: float,
    bias: float,
    c_on_nspm: float,
    c_off_nspm: float,
    use_damper_velocity: bool,
    dissipative_only: bool,
) -> npt.NDArray[np.float64]:
    """A law row (columns ``R_*``)."""
    return np.array([code, gain_nspm, bias, c_on_nspm, c_off_nspm, float(use_damper_velocity), float(dissipative_only)])


@njit(cache=True)
def corner_command(
    row: npt.NDArray[np.float64], zs: float, zu: float, zsu: float, xmr: float, passive_z_n: float, ratio: float
) -> tuple[float, float]:
    """(vertical demand F_SA,z [N], axial MR share [N]) of one corner under the law ``row``:
    the law on the conditions of ``xmr`` (eq. 60) or ``zsu`` (eq. 7), then eq. 59 against the
    passive damper's vertical force ``passive_z_n`` [N] on the corner's ratio k [1]."""
    rel = xmr if row[R_USE_DV] > 0.5 else zsu
    demand = law_demand(int(row[R_LAW]), zs, zu, rel, row[R_GAIN], row[R_BIAS], row[R_CON], row[R_COFF])
    return demand, mr_share_axial(demand, passive_z_n, ratio, xmr, row[R_DISSIPATIVE] > 0.5)


@njit(cache=True)
def corner_commands(
    row: npt.NDArray[np.float64],
    zs: npt.NDArray[np.float64],
    zu: npt.NDArray[np.float64],
    zsu: npt.NDArray[np.float64],
    xmr: npt.NDArray[np.float64],
    passive_z_n: npt.NDArray[np.float64],
    ratio: npt.NDArray[np.float64],
    demand_out: npt.NDArray[np.float64],
    axial_out: npt.NDArray[np.float64],
) -> None:
    """:func:`corner_command` of every corner into ``demand_out`` and ``axial_out``."""
    for i in range(zs.shape[0]):
        demand_out[i], axial_out[i] = corner_command(row, zs[i], zu[i], zsu[i], xmr[i], passive_z_n[i], ratio[i])
