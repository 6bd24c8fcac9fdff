"""Damper controller: MR force demands -> safe coil currents (seed Ch. 3.1, 5.2.3).

::

    from baja_control.damper import seed_polynomial_model
    from baja_control.damper_controller import DamperController, DamperControllerParams, DamperDemand
    ctl = DamperController(DamperControllerParams(), seed_polynomial_model())
    cmd = ctl.step(DamperDemand(time_s=t, stamp_s=t, force_n=f, velocity_mps=v, selector=a))
    cmd.current_a   # (4,) [A]; flags: saturated, thermal_limited, supply_limited, fail_safe

Any object with ``current_for_force`` and ``force`` (:class:`InverseModel`) can be inverted.
"""

from baja_control.damper_controller.controller import DamperCommand, DamperController, DamperDemand, InverseModel
from baja_control.damper_controller.params import DamperControllerParams, WatchdogParams
from baja_control.damper_controller.thermal import CoilBudget
from baja_control.damper_controller.watchdog import InputWatchdog, WatchdogEvent

__all__ = [
    "CoilBudget",
    "DamperCommand",
    "DamperController",
    "DamperControllerParams",
    "DamperDemand",
    "InputWatchdog",
    "InverseModel",
    "WatchdogEvent",
    "WatchdogParams",
]
