"""Sensor emulation of the Baja's instrumentation (seed Ch. 4.4.1, Table 4-2).

::

    from baja_sim.sensors import SensorModel, SensorParams, default_geometry
    sensors = SensorModel(SensorParams(), default_geometry())
    frame = sensors.step(trace.sample(k))    # SensorFrame at 100 Hz
"""

from baja_sim.sensors.geometry import SensorGeometry, default_geometry
from baja_sim.sensors.model import (
    SensorFrame,
    SensorModel,
    emulate,
    gravity_in_body,
    specific_force,
    stack_frames,
    true_channels,
)
from baja_sim.sensors.params import SensorParams

__all__ = [
    "SensorFrame",
    "SensorGeometry",
    "SensorModel",
    "SensorParams",
    "default_geometry",
    "emulate",
    "gravity_in_body",
    "specific_force",
    "stack_frames",
    "true_channels",
]
