"""Corner state estimation from the car's sensors (seed Table 4-2) at 100 Hz.

Inputs per period (a sensor frame, duck-typed like baja_sim.sensors.SensorFrame):
body accelerometers (3 locations x 3 axes, specific force), gyro, IMU angles,
wheel vertical accelerometers, string pots at the dampers and the rack.

Method:

- body: the accelerometer array gives the CoM specific force (rigid-body
  kinematics with the gyro's rates); its world-vertical part minus g, using the
  IMU roll and pitch, is integrated drift-free (2nd-order high-pass at
  ``body_velocity_highpass_hz`` around the integrator) to the CoM vertical
  velocity; each corner adds the rotation term ``(omega x r_c)`` from the gyro
  directly (no integration);
- damper velocity and acceleration: filtered derivatives of the string pots;
  vertical relative velocity ``zsu = x_mr / k`` (installation ratio k);
- wheel: complementary filter, the integrated wheel accelerometer above
  ``wheel_crossover_hz`` and ``zs - zsu`` below it.

Delay and bandwidth (100 Hz, defaults): the sensors' 20 Hz 2nd-order
Butterworth delays every channel by about 11 ms at low frequency (56 deg of
phase at 12.7 Hz, wheel hop); the pots' derivative adds 5 ms (backward
difference) plus its own 20 Hz low-pass. Left alone this makes the damper
velocity useless at wheel-hop frequencies (86 % relative error on the
synthetic test), so the outputs are extrapolated by ``delay_compensation_s``
(11 ms) with the measured accelerations (body array, wheel accelerometers).
The body-velocity high-pass passes 0.2 ... 20 Hz with a phase lead of
2 atan(0.2 Hz / f) (15 deg at 1.5 Hz), an attenuation of slow heave, not a
delay. The control law then acts one period later (the command latency).

Measured relative RMS errors (default sensor grades): synthetic 0.8-14 Hz
rigid-body motion, 100 Hz feed: body 0.19, wheel 0.21, damper 0.17
(test/unit/estimation); Belgian block in the 12-DOF model, 1 kHz feed:
body 0.17-0.21, wheel 0.42-0.50, damper 0.36-0.47 per corner (the truth holds
content above the 20 Hz acquisition low-pass; test/unit/closed_loop).
The per-period arithmetic is the numba kernel :mod:`baja_control.estimation.kernel`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from baja_control.control.params import EstimatorParams
from baja_control.estimation.filters import pole
from baja_control.estimation.kernel import STATE_SIZE, estimator_step
from baja_control.estimation.rigid_body import AccelerometerArray

if TYPE_CHECKING:
    from baja_control.sensing import SensorFrame
    from baja_control.vehicle import ControlGeometry


@dataclass(frozen=True)
class StateEstimate:
    """What the system controller uses, per period (arrays (4,) in [FL, FR, RL, RR])."""

    time_s: float
    body_vertical_velocity_mps: np.ndarray  # zs at each corner, world vertical, up + [m/s]
    wheel_vertical_velocity_mps: np.ndarray  # zu, up + [m/s]
    relative_vertical_velocity_mps: np.ndarray  # zsu = zs - zu, extension + [m/s]
    damper_velocity_mps: np.ndarray  # x_mr, extension + [m/s]
    damper_accel_mps2: np.ndarray  # damper stroke acceleration (inverse-model selector) [m/s^2]
    lateral_accel_mps2: float  # CoM lateral specific force, left + [m/s^2]
    yaw_rate_radps: float  # [rad/s]
    rack_rate_mps: float  # steering rack rate, left + [m/s]


class StateEstimator:
    """Sensor-based estimator; ``step(frame) -> StateEstimate`` once per period."""

    def __init__(self, params: EstimatorParams, geometry: ControlGeometry, period_s: float) -> None:
        self.params = params
        self.dt = period_s
        self.array = AccelerometerArray(geometry.body_accel_positions_m)
        self.corners = np.asarray(geometry.corner_positions_m, dtype=float)
        # w x r_c = S_c w with S_c = -[r_c]x; stacked (12, 3) so one matmul serves all corners
        self._s_corners = np.vstack(
            [-np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]]) for r in self.corners]
        )
        self.ratio = np.asarray(geometry.damper_ratio, dtype=float)
        self._lam_heave = pole(params.body_velocity_highpass_hz, period_s)
        fc = params.derivative_cutoff_hz
        self._alpha_d = 1.0 - pole(fc, period_s) if fc < 0.5 / period_s else 1.0
        self._lam_wheel = pole(params.wheel_crossover_hz, period_s)
        self.reset()

    def reset(self) -> None:
        self._state = np.zeros(STATE_SIZE)

    def step(self, frame: SensorFrame) -> StateEstimate:
        p = self.params
        zs, zu, xmr, xacc = np.empty(4), np.empty(4), np.empty(4), np.empty(4)
        gyro = _f64(frame.gyro_radps)
        lateral, rack_rate = estimator_step(
            _f64(frame.body_accel_mps2),
            gyro,
            _f64(frame.imu_euler_rad),
            _f64(frame.wheel_accel_mps2),
            _f64(frame.damper_pot_m),
            float(frame.rack_pot_m),
            self.array._pinv,
            self.array.positions,
            self._s_corners,
            self.ratio,
            self._lam_heave,
            self._alpha_d,
            self._lam_wheel,
            p.delay_compensation_s,
            self.dt,
            p.gravity_mps2,
            self._state,
            zs,
            zu,
            xmr,
            xacc,
        )
        return StateEstimate(
            time_s=float(frame.time_s),
            body_vertical_velocity_mps=zs,
            wheel_vertical_velocity_mps=zu,
            relative_vertical_velocity_mps=zs - zu,
            damper_velocity_mps=xmr,
            damper_accel_mps2=xacc,
            lateral_accel_mps2=float(lateral),
            yaw_rate_radps=float(gyro[2]),
            rack_rate_mps=float(rack_rate),
        )


def _f64(x: npt.ArrayLike) -> npt.NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64)
    return a if a.flags.c_contiguous else np.ascontiguousarray(a)


class TruthEstimator:
    """The same estimate from the simulator's TRUE state (``--estimator truth``).

    Uses ``body_vertical_velocity_corner_mps``, ``wheel_vertical_velocity_mps``
    and ``damper_velocity_mps`` of the sample; the damper acceleration is the
    backward difference of the true damper velocity (the state has no stroke
    acceleration), the rack rate that of the rack position.
    """

    def __init__(self, period_s: float) -> None:
        self.dt = period_s
        self.reset()

    def reset(self) -> None:
        self._prev_v: np.ndarray | None = None
        self._prev_rack: float | None = None

    def step(self, sample: dict[str, np.ndarray]) -> StateEstimate:
        zs = np.asarray(sample["body_vertical_velocity_corner_mps"], dtype=float)
        zu = np.asarray(sample["wheel_vertical_velocity_mps"], dtype=float)
        v = np.asarray(sample["damper_velocity_mps"], dtype=float)
        rack = float(np.asarray(sample["steering_rack_m"]))
        acc = np.zeros(4) if self._prev_v is None else (v - self._prev_v) / self.dt
        rack_rate = 0.0 if self._prev_rack is None else (rack - self._prev_rack) / self.dt
        self._prev_v, self._prev_rack = v.copy(), rack
        a_body = np.asarray(sample["accel_body_mps2"], dtype=float)
        euler = np.asarray(sample["euler_rad"], dtype=float)
        lateral = float(a_body[1] + 9.80665 * np.sin(euler[0]) * np.cos(euler[1]))  # specific force, as measured
        return StateEstimate(
            time_s=float(np.asarray(sample["time_s"])),
            body_vertical_velocity_mps=zs,
            wheel_vertical_velocity_mps=zu,
            relative_vertical_velocity_mps=zs - zu,
            damper_velocity_mps=v,
            damper_accel_mps2=acc,
            lateral_accel_mps2=lateral,
            yaw_rate_radps=float(np.asarray(sample["angular_velocity_body_radps"])[2]),
            rack_rate_mps=rack_rate,
        )
