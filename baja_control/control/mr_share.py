"""MR share of a vertical demand (seed eq. 59) on the inclined damper axis.

The dampers are inclined and act through the wishbones, so per corner a ratio
``k = dF_z / dF_axial`` [1] (motion ratio times the cosine of the inclination)
relates the axial damper force to the vertical force at the wheel. By virtual
work the same ratio maps velocities the other way: ``x_mr = k * zsu``.

Signs as in baja_control.control.laws: forces positive in tension, velocities
positive in extension. One numba definition, used by the system controller, the
quarter-car hook and the batched sweep kernel.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def mr_share_axial(
    demand_z_n: float, passive_z_n: float, ratio: float, damper_velocity_mps: float, dissipative_only: bool
) -> float:
    """Axial MR force [N] for a vertical demand ``demand_z_n`` [N], given the passive damper's
    vertical force ``passive_z_n`` [N] and the corner's ratio k > 0 [1].

    Eq. 59: ``F_MR,z = F_SA,z - F_d,z``, floored at zero in the demand's direction (the MR
    damper adds force in the direction of the demand only; where the passive force already
    exceeds the demand the share is 0), then ``F_MR,z / k`` on the damper axis. With
    ``dissipative_only`` a share that would be active (``F * x_mr < 0``) is set to 0, since
    the MR damper can only dissipate.
    """
    residual = demand_z_n - passive_z_n
    share = residual if residual * demand_z_n > 0.0 else 0.0
    axial = share / ratio
    if dissipative_only and axial * damper_velocity_mps < 0.0:
        return 0.0
    return axial
