"""Offline closed loop (no ROS): simulator, sensor emulation, estimator, system controller
and damper controller in one process; see :mod:`baja_sim.closed_loop.loop`.

::

    from baja_sim.closed_loop import ClosedLoopSettings, run_closed_loop
    res = run_closed_loop(ride(duration_s=6), vehicle_params, ClosedLoopSettings(damper_mode="model"))
    res.trace, res.mean_current_a, res.saturation_pct, res.mode_switches
"""

from baja_sim.closed_loop.loop import (
    ClosedLoopController,
    ClosedLoopResult,
    ClosedLoopSettings,
    ControlLog,
    run_closed_loop,
    run_passive,
)

__all__ = [
    "ClosedLoopController",
    "ClosedLoopResult",
    "ClosedLoopSettings",
    "ControlLog",
    "run_closed_loop",
    "run_passive",
]
