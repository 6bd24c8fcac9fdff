"""One control period's per-corner arithmetic (law -> passive -> eq. 59 share), the single
numba definition the system controller (:class:`baja_control.control.system.SystemController`)
and the batched sweep kernel (:mod:`baja_sim.studies.batch_control`) both run."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit

from baja_control.control.laws import law_demand
from baja_control.control.mr_share import mr_share_axial


@njit(cache=True)
def corner_command(
    code: int,
    gain_nspm: float,
    bias: float,
    c_on_nspm: float,
    c_off_nspm: float,
    use_damper_velocity: bool,
    dissipative_only: bool,
    zs: float,
    zu: float,
    zsu: float,
    xmr: float,
    passive_z_n: float,
    ratio: float,
) -> tuple[float, float]:
    """(vertical demand F_SA,z [N], axial MR share [N]) of one corner: law ``code`` on the
    conditions of ``xmr`` (eq. 60) or ``zsu`` (eq. 7), then eq. 59 against the passive
    damper's vertical force ``passive_z_n`` [N] on the corner's ratio k [1]."""
    rel = xmr if use_damper_velocity else zsu
    demand = law_demand(code, zs, zu, rel, gain_nspm, bias, c_on_nspm, c_off_nspm)
    return demand, mr_share_axial(demand, passive_z_n, ratio, xmr, dissipative_only)


@njit(cache=True)
def corner_commands(
    code: int,
    gain_nspm: float,
    bias: float,
    c_on_nspm: float,
    c_off_nspm: float,
    use_damper_velocity: bool,
    dissipative_only: bool,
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
        demand_out[i], axial_out[i] = corner_command(
            code,
            gain_nspm,
            bias,
            c_on_nspm,
            c_off_nspm,
            use_damper_velocity,
            dissipative_only,
            zs[i],
            zu[i],
            zsu[i],
            xmr[i],
            passive_z_n[i],
            ratio[i],
        )
