"""Where the sensors sit on the body, and the corner points the control uses.

All positions in base_link relative to the sprung-mass CoM [m] (x forward,
y left, z up). The seed names the locations (Table 4-2: body accelerometers
front-middle, rear-left, rear-middle; gyroscope on the roof; IMU at the rear)
but gives no coordinates; :func:`geometry_from_vehicle` takes them from the
vehicle parameters when those declare them, else the stated fallback.
"""

from __future__ import annotations

import numpy as np

from baja_control.vehicle import ControlGeometry

#: The geometry type of the sensor model is the controllers' (one definition).
SensorGeometry = ControlGeometry


def default_geometry(
    a_front_m: float = 0.70, b_rear_m: float = 0.90, track_m: float = 1.35, damper_ratio: float = 0.6
) -> SensorGeometry:
    """Fallback geometry (assumptions): axle distances from the CoM, the seed's
    1.35 m track (Ch. 4.4.2), accelerometers 0.1 m above the CoM."""
    half = track_m / 2.0
    return SensorGeometry(
        body_accel_positions_m=np.array(
            [[a_front_m + 0.3, 0.0, 0.1], [-b_rear_m + 0.2, 0.5, 0.1], [-b_rear_m + 0.2, 0.0, 0.1]]
        ),
        imu_position_m=np.array([-b_rear_m + 0.3, 0.0, 0.05]),
        corner_positions_m=np.array(
            [[a_front_m, half, 0.0], [a_front_m, -half, 0.0], [-b_rear_m, half, 0.0], [-b_rear_m, -half, 0.0]]
        ),
        damper_ratio=np.full(4, damper_ratio),
    )
