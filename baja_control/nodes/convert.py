"""Messages <-> the cores' typed objects. Lossless for every float64 field, so a
graph run and the offline loop compute with the same numbers.

Imports message classes only (no rclpy), so it is tested without ROS.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import Imu, JointState

from baja_control.errors import DataError
from baja_msgs.msg import (
    Accelerometers,
    DamperCurrentCommand,
    DamperForceDemand,
    DaqSample,
    SuspensionSensors,
    VehicleState,
)

if TYPE_CHECKING:
    from baja_control.sensing import SensorFrame

BASE_FRAME = "base_link"
IMU_FRAME = "imu_link"
ODOM_FRAME = "odom"

_STATE_FIELDS = tuple(name for name in VehicleState.get_fields_and_field_types() if name != "header")


def to_time(t_s: float) -> Time:
    """Seconds -> builtin_interfaces/Time, rounded to the nearest nanosecond."""
    if not math.isfinite(t_s) or t_s < 0.0:
        raise DataError(f"stamp: value {t_s!r} s; expected a finite time >= 0")
    ns = int(round(t_s * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def as_time(stamp: float | Time) -> Time:
    """Pass a Time through unchanged (no float round trip); convert seconds."""
    return stamp if isinstance(stamp, Time) else to_time(stamp)


def to_seconds(stamp: Time) -> float:
    return float(stamp.sec + stamp.nanosec * 1e-9)


def to_nanoseconds(stamp: Time) -> int:
    return int(stamp.sec * 1_000_000_000 + stamp.nanosec)


# --- ground truth -------------------------------------------------------------------


def state_to_msg(sample: dict[str, Any], stamp_s: float | Time) -> VehicleState:
    """One true-state sample (VehicleTrace.sample keys, plus the hook extras) -> message.

    Fields missing from ``sample`` (e.g. the plant's coil current with the ideal
    plant) are left at zero.
    """
    msg = VehicleState()
    msg.header.stamp = as_time(stamp_s)
    msg.header.frame_id = ODOM_FRAME
    for name in _STATE_FIELDS:
        if name not in sample:
            continue
        value = np.asarray(sample[name])
        if name == "in_contact":
            setattr(msg, name, [bool(v) for v in value])
        elif value.ndim == 0:
            setattr(msg, name, float(value))
        else:
            setattr(msg, name, value.astype(float))
    return msg


def msg_to_state(msg: VehicleState) -> dict[str, Any]:
    """Message -> a true-state sample dict with numpy arrays (inverse of state_to_msg)."""
    out: dict[str, Any] = {}
    for name in _STATE_FIELDS:
        value = getattr(msg, name)
        if name == "in_contact":
            out[name] = np.array(value, dtype=bool)
        elif isinstance(value, float):
            out[name] = np.float64(value)
        else:
            out[name] = np.array(value, dtype=float)
    return out


# --- sensors --------------------------------------------------------------------------


def _vec(v: np.ndarray) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _arr(v: Vector3) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def quaternion_from_euler(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """ZYX Euler [rad] -> quaternion (x, y, z, w)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def euler_from_quaternion(x: float, y: float, z: float, w: float) -> np.ndarray:
    """Quaternion (x, y, z, w) -> ZYX Euler (roll, pitch, yaw) [rad]."""
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([roll, pitch, yaw])


def frame_to_msgs(
    frame: Any, stamp_s: float | Time, covariances: dict[str, float] | None = None
) -> tuple[SuspensionSensors, Accelerometers, Imu, Imu]:
    """A SensorFrame -> (suspension, accelerometers, IMU, gyro) messages, one stamp.

    ``covariances`` gives the variance per IMU quantity ("angle", "rate", "accel",
    "gyro"), diagonal, from the sensor parameters (noise std squared).
    """
    cov = covariances or {}
    stamp = as_time(stamp_s)
    susp = SuspensionSensors()
    susp.header.stamp, susp.header.frame_id = stamp, BASE_FRAME
    susp.damper_stroke_m = np.asarray(frame.damper_pot_m, dtype=float)
    susp.steering_rack_m = float(frame.rack_pot_m)
    acc = Accelerometers()
    acc.header.stamp, acc.header.frame_id = stamp, BASE_FRAME
    body = np.asarray(frame.body_accel_mps2, dtype=float)
    acc.front_middle, acc.rear_left, acc.rear_middle = _vec(body[0]), _vec(body[1]), _vec(body[2])
    acc.wheel_vertical_mps2 = np.asarray(frame.wheel_accel_mps2, dtype=float)
    imu = Imu()
    imu.header.stamp, imu.header.frame_id = stamp, IMU_FRAME
    qx, qy, qz, qw = quaternion_from_euler(*map(float, frame.imu_euler_rad))
    imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = qx, qy, qz, qw
    imu.angular_velocity = _vec(np.asarray(frame.imu_rate_radps, dtype=float))
    imu.linear_acceleration = _vec(np.asarray(frame.imu_accel_mps2, dtype=float))
    imu.orientation_covariance = _diag(cov.get("angle", 0.0))
    imu.angular_velocity_covariance = _diag(cov.get("rate", 0.0))
    imu.linear_acceleration_covariance = _diag(cov.get("accel", 0.0))
    gyro = Imu()
    gyro.header.stamp, gyro.header.frame_id = stamp, BASE_FRAME
    gyro.angular_velocity = _vec(np.asarray(frame.gyro_radps, dtype=float))
    gyro.angular_velocity_covariance = _diag(cov.get("gyro", 0.0))
    gyro.orientation_covariance = _unknown()
    gyro.linear_acceleration_covariance = _unknown()
    return susp, acc, imu, gyro


def frame_to_daq(frame: Any, stamp_s: float | Time) -> DaqSample:
    """A SensorFrame -> one DaqSample (every channel, lossless, no quaternion round trip)."""
    msg = DaqSample()
    msg.header.stamp, msg.header.frame_id = as_time(stamp_s), BASE_FRAME
    msg.body_accel_mps2 = np.asarray(frame.body_accel_mps2, dtype=np.float64).reshape(9)
    msg.wheel_accel_mps2 = np.asarray(frame.wheel_accel_mps2, dtype=np.float64)
    msg.damper_stroke_m = np.asarray(frame.damper_pot_m, dtype=np.float64)
    msg.steering_rack_m = float(frame.rack_pot_m)
    msg.gyro_radps = np.asarray(frame.gyro_radps, dtype=np.float64)
    msg.imu_euler_rad = np.asarray(frame.imu_euler_rad, dtype=np.float64)
    msg.imu_rate_radps = np.asarray(frame.imu_rate_radps, dtype=np.float64)
    msg.imu_accel_mps2 = np.asarray(frame.imu_accel_mps2, dtype=np.float64)
    msg.vbox_speed_mps = float(getattr(frame, "vbox_speed_mps", math.nan))
    msg.cvt_secondary_speed_radps = float(getattr(frame, "cvt_secondary_speed_radps", math.nan))
    return msg


def daq_to_frame(msg: DaqSample) -> SensorFrame:
    """A DaqSample -> SensorFrame (the message's numpy arrays are used as they are)."""
    from baja_control.sensing import SensorFrame

    return SensorFrame(
        time_s=to_seconds(msg.header.stamp),
        body_accel_mps2=msg.body_accel_mps2.reshape(3, 3),
        wheel_accel_mps2=msg.wheel_accel_mps2,
        damper_pot_m=msg.damper_stroke_m,
        rack_pot_m=float(msg.steering_rack_m),
        gyro_radps=msg.gyro_radps,
        imu_euler_rad=msg.imu_euler_rad,
        imu_rate_radps=msg.imu_rate_radps,
        imu_accel_mps2=msg.imu_accel_mps2,
        vbox_speed_mps=float(msg.vbox_speed_mps),
        cvt_secondary_speed_radps=float(msg.cvt_secondary_speed_radps),
    )


#: Name in ``sensors/extra`` (JointState ``name[i]``, SI value in ``position[i]``; the channel
#: names of baja_sim.bag.channel_map) -> SensorFrame field, of each speed channel, in order.
SPEED_FIELDS = {"vbox_speed": "vbox_speed_mps", "cvt_secondary_speed": "cvt_secondary_speed_radps"}


def frame_to_extra(frame: Any, stamp_s: float | Time) -> JointState:
    """The speed channels of a SensorFrame -> sensors/extra (sensor_msgs/JointState, as in
    an imported bag: ``name`` the channel names, ``position`` the SI values, velocity and
    effort empty). A channel the frame does not measure (NaN) is left out."""
    msg = JointState()
    msg.header.stamp, msg.header.frame_id = as_time(stamp_s), BASE_FRAME
    pairs = [(n, float(getattr(frame, f, math.nan))) for n, f in SPEED_FIELDS.items()]
    pairs = [(n, v) for n, v in pairs if not math.isnan(v)]
    msg.name = [n for n, _ in pairs]
    msg.position = [v for _, v in pairs]
    return msg


def extra_speeds(msg: JointState | None) -> dict[str, float]:
    """sensors/extra -> the SensorFrame speed fields it carries (the others are not measured)."""
    if msg is None:
        return {}
    if len(msg.name) != len(msg.position):
        raise DataError(
            f"sensors/extra: {len(msg.name)} names and {len(msg.position)} positions; expected one value per name"
        )
    return {SPEED_FIELDS[n]: float(v) for n, v in zip(msg.name, msg.position) if n in SPEED_FIELDS}


def msgs_to_frame(
    susp: SuspensionSensors, acc: Accelerometers, imu: Imu, gyro: Imu, extra: JointState | None = None
) -> SensorFrame:
    """The four sensor messages of one stamp (and its sensors/extra, if any) -> a SensorFrame
    (inverse of frame_to_msgs and frame_to_extra)."""
    from baja_control.sensing import SensorFrame

    return SensorFrame(
        time_s=to_seconds(susp.header.stamp),
        body_accel_mps2=np.stack([_arr(acc.front_middle), _arr(acc.rear_left), _arr(acc.rear_middle)]),
        wheel_accel_mps2=np.array(acc.wheel_vertical_mps2, dtype=float),
        damper_pot_m=np.array(susp.damper_stroke_m, dtype=float),
        rack_pot_m=float(susp.steering_rack_m),
        gyro_radps=_arr(gyro.angular_velocity),
        imu_euler_rad=euler_from_quaternion(imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w),
        imu_rate_radps=_arr(imu.angular_velocity),
        imu_accel_mps2=_arr(imu.linear_acceleration),
        **extra_speeds(extra),
    )


def _diag(var: float) -> np.ndarray:
    return np.array([var, 0, 0, 0, var, 0, 0, 0, var], dtype=float)


def _unknown() -> np.ndarray:
    out = np.zeros(9)
    out[0] = -1.0  # REP-145 / sensor_msgs: -1 in element 0 = quantity not provided
    return out


# --- commands -----------------------------------------------------------------------


def demand_to_msg(
    cmd: Any, est: Any, stamp_s: float | Time, control_mode: int, strategy_state: int, axial_demand_n: np.ndarray
) -> DamperForceDemand:
    """A SystemCommand (+ the estimate it came from) -> DamperForceDemand."""
    msg = DamperForceDemand()
    msg.header.stamp, msg.header.frame_id = as_time(stamp_s), BASE_FRAME
    msg.vertical_force_n = np.asarray(cmd.demand_vertical_n, dtype=float)
    msg.axial_force_n = np.asarray(axial_demand_n, dtype=float)
    msg.mr_axial_force_n = np.asarray(cmd.mr_force_axial_n, dtype=float)
    msg.damper_velocity_mps = np.asarray(est.damper_velocity_mps, dtype=float)
    stroke, accel = getattr(est, "damper_stroke_m", None), getattr(est, "damper_accel_mps2", None)
    msg.damper_stroke_m = np.zeros(4) if stroke is None else np.asarray(stroke, dtype=float)
    msg.damper_accel_mps2 = np.zeros(4) if accel is None else np.asarray(accel, dtype=float)
    msg.control_mode = int(control_mode)
    msg.strategy_state = int(strategy_state)
    msg.gain_nspm = float(cmd.gain_nspm)
    return msg


def command_to_msg(cmd: Any, stamp_s: float | Time, max_current_a: float, failsafe_state: int) -> DamperCurrentCommand:
    """A DamperCommand -> DamperCurrentCommand; NaN can never leave here."""
    current = np.asarray(cmd.current_a, dtype=float)
    # One comparison catches NaN as well (it is neither >= 0 nor <= the limit).
    if not bool(np.all((current >= 0.0) & (current <= max_current_a))):
        raise DataError(f"damper current {current.tolist()!r} A; expected finite values in [0, {max_current_a}] A")
    msg = DamperCurrentCommand()
    msg.header.stamp, msg.header.frame_id = as_time(stamp_s), BASE_FRAME
    msg.current_a = current
    force = np.asarray(cmd.expected_force_n, dtype=float)
    msg.deliverable_force_n = force if bool(np.isfinite(force).all()) else np.nan_to_num(force)
    req = np.asarray(cmd.requested_current_a, dtype=float)
    sat = np.asarray(cmd.saturated, dtype=bool)
    msg.saturated_high = (sat & (req >= max_current_a - 1e-9)).tolist()
    msg.saturated_low = (sat & (req <= 1e-9)).tolist()
    msg.limited = (np.asarray(cmd.thermal_limited, dtype=bool) | np.asarray(cmd.supply_limited, dtype=bool)).tolist()
    msg.current_limit_a = np.asarray(cmd.current_limit_a, dtype=float)
    msg.failsafe_state = int(failsafe_state)
    return msg


# --- truth blocks (simulator -> sensor emulator) ------------------------------------

#: TruthBlock fields and their per-sample widths (0 = scalar per sample).
BLOCK_FIELDS: tuple[tuple[str, int], ...] = (
    ("time_s", 0),
    ("accel_body_mps2", 3),
    ("angular_velocity_body_radps", 3),
    ("angular_accel_body_radps2", 3),
    ("euler_rad", 3),
    ("wheel_vertical_accel_mps2", 4),
    ("damper_stroke_m", 4),
    ("steering_rack_m", 0),
    ("velocity_body_mps", 3),
    ("wheel_spin_radps", 4),
)


def block_to_msg(samples: list[dict[str, Any]], stamp: float | Time) -> Any:
    """The true-state samples of one control period -> TruthBlock (lossless)."""
    from baja_msgs.msg import TruthBlock

    msg = TruthBlock()
    msg.header.stamp, msg.header.frame_id = as_time(stamp), BASE_FRAME
    for name, _width in BLOCK_FIELDS:
        values = np.array([np.asarray(s[name], dtype=float) for s in samples], dtype=float)
        setattr(msg, name, values.reshape(-1))
    return msg


def msg_to_block_arrays(msg: Any) -> dict[str, np.ndarray]:
    """TruthBlock -> its fields as arrays with a leading sample axis ((n,) or (n, width))."""
    n = len(msg.time_s)
    cols = {}
    for name, width in BLOCK_FIELDS:
        arr = np.asarray(getattr(msg, name), dtype=float)
        if arr.size != n * max(width, 1):
            raise DataError(f"TruthBlock.{name}: {arr.size} values for {n} samples; expected {n * max(width, 1)}")
        cols[name] = arr.reshape(n, width) if width else arr
    return cols


def msg_to_block(msg: Any) -> list[dict[str, Any]]:
    """TruthBlock -> the list of per-sample dicts (only the block's fields)."""
    cols = msg_to_block_arrays(msg)
    return [
        {name: (cols[name][i] if width else np.float64(cols[name][i])) for name, width in BLOCK_FIELDS}
        for i in range(len(cols["time_s"]))
    ]
