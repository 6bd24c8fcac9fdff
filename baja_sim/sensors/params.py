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

from baja_control.params import Params, group, param


_EDAQ_QUANTUM = "assumption: 16-bit eDAQ conversion over the sensor range (seed Ch. 4.4.1)"


def _channel(name: str, noise_d: float, bias_d: float, quantum_d: float, unit: str, why: str,
             quantum_why: str = _EDAQ_QUANTUM) -> type:
    """Build a per-group channel parameter class with the given defaults."""

    @dataclass(frozen=True)
    class Channel(Params):
        noise_std: float = param(noise_d, unit=unit, lo=0.0, hi=1.0e3, source=f"assumption: {why}")
        bias_std: float = param(bias_d, unit=unit, lo=0.0, hi=1.0e3, source=f"assumption: {why}")
        quantum: float = param(quantum_d, unit=unit, lo=0.0, hi=1.0e3, source=quantum_why)
        latency_samples: int = param(0, unit="1", lo=0, hi=100,
                                     source="assumption: same-sample acquisition; set > 0 to study latency")

    Channel.__name__ = Channel.__qualname__ = name
    return Channel


BodyAccelChannel = _channel("BodyAccelChannel", 0.05, 0.05, 0.0025, "m/s^2", "MEMS +-8 g accelerometer, 50 mg bias, 5 mg rms noise in 20 Hz")
WheelAccelChannel = _channel("WheelAccelChannel", 0.2, 0.2, 0.01, "m/s^2", "+-50 g accelerometer on the upright")
StringPotChannel = _channel("StringPotChannel", 2.0e-4, 0.0, 1.0e-5, "m", "string pot, 0.2 mm noise; an offset is irrelevant to a derivative")
RackPotChannel = _channel("RackPotChannel", 1.0e-4, 0.0, 1.0e-5, "m", "string pot at the steering rack")
GyroChannel = _channel("GyroChannel", 0.003, 0.005, 1.0e-4, "rad/s", "MEMS gyro, 0.3 deg/s bias")
ImuAngleChannel = _channel("ImuAngleChannel", 0.002, 0.005, 1.0e-4, "rad", "IMU attitude, 0.3 deg bias")
ImuRateChannel = _channel("ImuRateChannel", 0.003, 0.005, 1.0e-4, "rad/s", "IMU rates")
ImuAccelChannel = _channel("ImuAccelChannel", 0.05, 0.05, 0.0025, "m/s^2", "IMU accelerometer")
# The speed channels (Table 4-2: VBox "vehicle velocity"; optical sensor at the secondary CVT,
# "speed input to gearboxes"). The seed logs them with every other channel at 100 Hz
# (Ch. 4.4.1) and names no sensor grade.
VboxChannel = _channel("VboxChannel", 0.03, 0.0, 0.01 / 3.6, "m/s",
                       "GPS speed over ground of the 0.1 km/h accuracy class, unbiased",
                       "assumption: the VBox's 0.01 km/h speed resolution")
_CvtSpeedBase = _channel("CvtSpeedBase", 0.5, 0.0, 2.0 * math.pi / 60.0, "rad/s",
                         "optical pulse pick-up, ~5 rpm rms noise, no offset",
                         "assumption: 1 rpm resolution of the logged speed")


@dataclass(frozen=True)
class CvtSpeedChannel(_CvtSpeedBase):  # type: ignore[misc, valid-type]
    """The CVT secondary speed: rear axle spin x the fixed reduction ratio (both rear wheels
    turn together: no differential, seed Ch. 4.1)."""

    reduction_ratio: float = param(8.0, unit="1", lo=1.0, hi=50.0,
                                   source="assumption: the hub-reduction gearbox's fixed ratio, CVT secondary / rear "
                                          "axle speed (seed Ch. 4.5 uses it, gives no value; Baja gearboxes 7-10:1)")


@dataclass(frozen=True)
class SensorParams(Params):
    """The sensor emulation (``/sensor_emulator`` in config/control.yaml)."""

    sample_rate_hz: float = param(100.0, unit="Hz", lo=1.0, hi=10000.0, source="seed Ch. 4.4.1: 100 Hz")
    lowpass_hz: float = param(20.0, unit="Hz", lo=0.1, hi=5000.0, source="seed Ch. 4.4.1: data low-pass filtered at 20 Hz")
    lowpass_order: int = param(2, unit="1", lo=0, hi=8,
                               source="assumption: 2nd-order Butterworth (seed gives only the cut-off); 0 = none")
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

    def ideal(self) -> "SensorParams":
        """Same channels without noise, bias or quantisation (filter and latency kept)."""
        zero = {"noise_std": 0.0, "bias_std": 0.0, "quantum": 0.0}
        return self.replace(**{g: getattr(self, g).replace(**zero) for g in GROUPS})  # type: ignore[return-value]


GROUPS: tuple[str, ...] = ("body_accel", "wheel_accel", "string_pot", "rack_pot", "gyro",
                           "imu_angle", "imu_rate", "imu_accel", "vbox", "cvt_speed")
