"""System controller: semi-active laws (seed eq. 1-8, 60), MR share (eq. 59) and
the ride/handling decision strategy (Ch. 5.4). Pure numpy; no rclpy, no clock.

See :mod:`baja_control.control.laws` for the sign convention,
:mod:`baja_control.control.kernel` for the per-corner arithmetic (one numba definition,
also run by the batched sweeps) and :mod:`baja_control.control.system` for the step-wise
system controller::

    from baja_control.control import SystemController, SystemControllerParams
    ctl = SystemController(SystemControllerParams(), mr_ratio, passive_vertical_force)
    cmd = ctl.step(estimate)        # cmd.mr_force_axial_n (4,), cmd.mode, cmd.gain_nspm
"""

from baja_control.control.decision import Decision, DecisionStrategy
from baja_control.control.params import (
    DecisionParams,
    EstimatorParams,
    LawParams,
    MrShareParams,
    SystemControllerParams,
)
from baja_control.control.system import SystemCommand, SystemController

__all__ = [
    "Decision",
    "DecisionParams",
    "DecisionStrategy",
    "EstimatorParams",
    "LawParams",
    "MrShareParams",
    "SystemCommand",
    "SystemController",
    "SystemControllerParams",
]
