"""The plant's true sensor geometry, from the simulator's built model (the sensor emulation
uses it; the controllers use the car-side :func:`baja_control.vehicle.control_geometry`)."""

from __future__ import annotations

import numpy as np

from baja_sim.sensors.geometry import SensorGeometry
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import ModelArrays
from baja_sim.vehicle_params import VehicleParams


def geometry_from_model(model: ModelArrays, params: VehicleParams) -> SensorGeometry:
    """Sensor mounts from ``params.sensors``; corner points and MR ratios from the model."""
    P = model.P
    s = params.sensors
    corners = np.stack(
        [P[K.P_HX : K.P_HX + 4], P[K.P_HY : K.P_HY + 4], P[K.P_HZ : K.P_HZ + 4] + P[K.P_SSTAT : K.P_SSTAT + 4]], axis=1
    )
    return SensorGeometry(
        body_accel_positions_m=np.array([s.accel_front_middle_m, s.accel_rear_left_m, s.accel_rear_middle_m]),
        imu_position_m=np.array(s.imu_m),
        corner_positions_m=corners,
        damper_ratio=P[K.P_RM : K.P_RM + 4].copy(),
    )
