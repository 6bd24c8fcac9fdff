"""Typed parameters of the sensor emulation (Table 4-2 channels at 100 Hz).

Noise, bias and resolution figures are assumptions for the class of sensor the
seed lists (it gives the channels, the 100 Hz rate and the 20 Hz low-pass,
Ch. 4.4.1, not the sensor grades); each states its rationale. Biases are drawn
once per channel from N(0, bias_std) with the run's seed, so a run is
reproducible and different channels carry different offsets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from baja_control.params import Params, group, param

_EDAQ_QUANTUM = "assumption: 16-bit eDAQ conversion over the sensor range (seed Ch. 4.4.1)"


def _spread(default: float, unit: str, why: str) -> Any:
    """A noise or bias standard deviation [unit], an assumption stated by ``why``."""
    return param(default, unit=unit, lo=0.0, hi=1.0e3, source=f"assumption: {why}")


def _quantum(default: float, unit: str, source: str = _EDAQ_QUANTUM) -> Any:
    """The resolution of the logged value [unit]."""
    return param(default, unit=unit, lo=0.0, hi=1.0e3, source=source)


def _latency() -> Any:
    """Whole samples between the plant state and the logged value."""
    return param(0, unit="1", lo=0, hi=100, source="assumption: same-sample acquisition; set > 0 to study latency")


# One class per channel group (same four fields, the sensor's own defaults and units).
_BODY_ACCEL = "MEMS +-8 g accelerometer, 50 mg bias, 5 mg rms noise in 20 Hz"
_WHEEL_ACCEL = "+-50 g accelerometer on the upright"
_STRING_POT = "string pot, 0.2 mm noise; an offset is irrelevant to a derivative"
_RACK_POT = "string pot at the steering rack"
_GYRO = "MEMS gyro, 0.3 deg/s bias"
_IMU_ANGLE = "IMU attitude, 0.3 deg bias"
_IMU_RATE = "IMU rates"
_IMU_ACCEL = "IMU accelerometer"
_VBOX = "GPS speed over ground of the 0.1 km/h accuracy class, unbiased"
_CVT_SPEED = "optical pulse pick-up, ~5 rpm rms noise, no offset"


@dataclass(frozen=True)
class BodyAccelChannel(Params):
    """The body accelerometers [m/s^2]."""

    noise_std: float = _spread(0.05, "m/s^2", _BODY_ACCEL)
    bias_std: float = _spread(0.05, "m/s^2", _BODY_ACCEL)
    quantum: float = _quantum(0.0025, "m/s^2")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class WheelAccelChannel(Params):
    """The upright (wheel) accelerometers [m/s^2]."""

    noise_std: float = _spread(0.2, "m/s^2", _WHEEL_ACCEL)
    bias_std: float = _spread(0.2, "m/s^2", _WHEEL_ACCEL)
    quantum: float = _quantum(0.01, "m/s^2")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class StringPotChannel(Params):
    """The damper string pots [m]."""

    noise_std: float = _spread(2.0e-4, "m", _STRING_POT)
    bias_std: float = _spread(0.0, "m", _STRING_POT)
    quantum: float = _quantum(1.0e-5, "m")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class RackPotChannel(Params):
    """The steering rack string pot [m]."""

    noise_std: float = _spread(1.0e-4, "m", _RACK_POT)
    bias_std: float = _spread(0.0, "m", _RACK_POT)
    quantum: float = _quantum(1.0e-5, "m")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class GyroChannel(Params):
    """The roof gyroscope [rad/s]."""

    noise_std: float = _spread(0.003, "rad/s", _GYRO)
    bias_std: float = _spread(0.005, "rad/s", _GYRO)
    quantum: float = _quantum(1.0e-4, "rad/s")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class ImuAngleChannel(Params):
    """The IMU attitude angles [rad]."""

    noise_std: float = _spread(0.002, "rad", _IMU_ANGLE)
    bias_std: float = _spread(0.005, "rad", _IMU_ANGLE)
    quantum: float = _quantum(1.0e-4, "rad")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class ImuRateChannel(Params):
    """The IMU angular rates [rad/s]."""

    noise_std: float = _spread(0.003, "rad/s", _IMU_RATE)
    bias_std: float = _spread(0.005, "rad/s", _IMU_RATE)
    quantum: float = _quantum(1.0e-4, "rad/s")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class ImuAccelChannel(Params):
    """The IMU specific force [m/s^2]."""

    noise_std: float = _spread(0.05, "m/s^2", _IMU_ACCEL)
    bias_std: float = _spread(0.05, "m/s^2", _IMU_ACCEL)
    quantum: float = _quantum(0.0025, "m/s^2")
    latency_samples: int = _latency()


# The speed channels (Table 4-2: VBox "vehicle velocity"; optical sensor at the secondary CVT,
# "speed input to gearboxes"). The seed logs them with every other channel at 100 Hz
# (Ch. 4.4.1) and names no sensor grade.
@dataclass(frozen=True)
class VboxChannel(Params):
    """The VBox vehicle speed [m/s]."""

    noise_std: float = _spread(0.03, "m/s", _VBOX)
    bias_std: float = _spread(0.0, "m/s", _VBOX)
    quantum: float = _quantum(0.01 / 3.6, "m/s", "assumption: the VBox's 0.01 km/h speed resolution")
    latency_samples: int = _latency()


@dataclass(frozen=True)
class CvtSpeedChannel(Params):
    """The CVT secondary speed [rad/s]: rear axle spin x the fixed reduction ratio (both rear wheels
    turn together: no differential, seed Ch. 4.1)."""

    noise_std: float = _spread(0.5, "rad/s", _CVT_SPEED)
    bias_std: float = _spread(0.0, "rad/s", _CVT_SPEED)
    quantum: float = _quantum(2.0 * math.pi / 60.0, "rad/s", "assumption: 1 rpm resolution of the logged speed")
    latency_samples: int = _latency()
    reduction_ratio: float = param(
        8.0,
        unit="1",
        lo=1.0,
        hi=50.0,
        source="assumption: the hub-reduction gearbox's fixed ratio, CVT secondary / rear "
        "axle speed (seed Ch. 4.5 uses it, gives no value; Baja gearboxes 7-10:1)",
    )


@dataclass(frozen=True)
class SensorParams(Params):
    """The sensor emulation (``/sensor_emulator`` in config/control.yaml)."""

    sample_rate_hz: float = param(100.0, unit="Hz", lo=1.0, hi=10000.0, source="seed Ch. 4.4.1: 100 Hz")
    lowpass_hz: float = param(
        20.0, unit="Hz", lo=0.1, hi=5000.0, source="seed Ch. 4.4.1: data low-pass filtered at 20 Hz"
    )
    lowpass_order: int = param(
        2, unit="1", lo=0, hi=8, source="assumption: 2nd-order Butterworth (seed gives only the cut-off); 0 = none"
    )
    seed: int = param(1, unit="1", lo=0, hi=2**31 - 1, source="assumption: random seed of noise and biases")
    body_accel: BodyAccelChannel = group(BodyAccelChannel)
    wheel_accel: WheelAccelChannel = group(WheelAccelChannel)
    string_pot: StringPotChannel = group(StringPotChannel)
    rack_pot: RackPotChannel = group(RackPotChannel)
    gyro: GyroChannel = group(GyroChannel)
    imu_angle: ImuAngleChannel = group(ImuAngleChannel)
    imu_rate: ImuRateChannel = group(ImuRateChannel)
    imu_accel: ImuAccelChannel = group(ImuAccelChannel)
    vbox: VboxChannel = group(VboxChannel)
    cvt_speed: CvtSpeedChannel = group(CvtSpeedChannel)

    def ideal(self) -> SensorParams:
        """Same channels without noise, bias or quantisation (filter and latency kept)."""
        zero = {"noise_std": 0.0, "bias_std": 0.0, "quantum": 0.0}
        return self.replace(**{g: getattr(self, g).replace(**zero) for g in GROUPS})


GROUPS: tuple[str, ...] = (
    "body_accel",
    "wheel_accel",
    "string_pot",
    "rack_pot",
    "gyro",
    "imu_angle",
    "imu_rate",
    "imu_accel",
    "vbox",
    "cvt_speed",
)
