"""The offline loop's settings from the parameter files a graph run gives its nodes."""

from __future__ import annotations

from pathlib import Path

from baja_control.control.params import SystemControllerParams
from baja_control.damper_controller import DamperControllerParams
from baja_control.errors import ConfigError
from baja_control.graph.node_params import DamperControllerNodeParams, SystemControllerNodeParams
from baja_control.params.loader import load_params_files
from baja_sim.closed_loop.loop import ClosedLoopSettings
from baja_sim.desk_graph.node_params import SensorEmulatorParams
from baja_sim.sensors import SensorParams


def settings_from_files(files: list[Path], damper_mode: str, estimator: str) -> ClosedLoopSettings:
    """Read the ``/sensor_emulator``, ``/system_controller`` and ``/damper_controller``
    sections as ROS would (later files override earlier ones), so an offline run and a
    graph run configured by those files compute the same thing."""

    def node(cls, name):
        try:
            return load_params_files(files, cls, name)
        except ConfigError as exc:
            if "no section for node" in str(exc):
                return cls()
            raise

    return ClosedLoopSettings(
        control=node(SystemControllerNodeParams, "system_controller").narrow(SystemControllerParams),
        damper=node(DamperControllerNodeParams, "damper_controller").narrow(DamperControllerParams),
        sensors=node(SensorEmulatorParams, "sensor_emulator").narrow(SensorParams),
        damper_mode=damper_mode,
        estimator=estimator,
    )
