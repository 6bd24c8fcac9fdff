"""One sample of the car's sensors as the controllers consume it (seed Ch. 4.4.1, Table 4-2).

The car's drivers (or the desk's sensor emulation) deliver these channels at 100 Hz; the
estimator steps once per frame. Units SI, frames per REP-103 (base_link x forward, y left,
z up); corner order [FL, FR, RL, RR].

The two speed channels (VBox, CVT secondary) are recorded for validation and may be
absent (NaN); the controllers do not use them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SensorFrame:
    """One 100 Hz sample of all channels."""

    time_s: float  # sample time [s]
    body_accel_mps2: np.ndarray  # (3, 3) specific force at front-middle, rear-left, rear-middle, base_link XYZ [m/s^2]
    wheel_accel_mps2: np.ndarray  # (4,) wheel vertical specific force, +g at rest [m/s^2]
    damper_pot_m: np.ndarray  # (4,) MR damper stroke, extension + [m]
    rack_pot_m: float  # steering rack displacement, left + [m]
    gyro_radps: np.ndarray  # (3,) roll, pitch, yaw rate (roof gyro), base_link [rad/s]
    imu_euler_rad: np.ndarray  # (3,) IMU roll, pitch, yaw (ZYX) [rad]
    imu_rate_radps: np.ndarray  # (3,) IMU angular rate [rad/s]
    imu_accel_mps2: np.ndarray  # (3,) IMU specific force [m/s^2]
    vbox_speed_mps: float = math.nan  # VBox speed over ground, horizontal [m/s]; NaN = not measured
    cvt_secondary_speed_radps: float = math.nan  # CVT secondary shaft speed, forward + [rad/s]; NaN = not measured
