"""The speed channels of the sensor emulation (VBox, CVT secondary speed) against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal
from scipy.spatial.transform import Rotation

from baja_sim.sensors import SensorModel, SensorParams, default_geometry
from baja_sim.sensors.model import speed_channels_rows

GEO = default_geometry()


def _block(n: int, rate_hz: float, speed, spin_rear, euler=(0.0, 0.0, 0.0)) -> dict[str, np.ndarray]:
    """A straight run at body-x speed ``speed(t)`` [m/s], rear wheels at ``spin_rear(t)`` [rad/s]."""
    t = np.arange(n) / rate_hz
    vel = np.zeros((n, 3))
    vel[:, 0] = speed(t)
    spin = np.zeros((n, 4))
    spin[:, :2] = 1.0  # the front wheels must not enter the CVT speed
    spin[:, 2] = spin[:, 3] = spin_rear(t)
    return dict(
        time_s=t,
        accel_body_mps2=np.zeros((n, 3)),
        angular_velocity_body_radps=np.zeros((n, 3)),
        angular_accel_body_radps2=np.zeros((n, 3)),
        euler_rad=np.tile(euler, (n, 1)),
        wheel_vertical_accel_mps2=np.zeros((n, 4)),
        damper_stroke_m=np.zeros((n, 4)),
        steering_rack_m=np.zeros(n),
        velocity_body_mps=vel,
        wheel_spin_radps=spin,
    )


@pytest.mark.parametrize("euler", [(0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.0, -0.25, 0.0), (0.2, 0.15, 2.0)])
def test_vbox_reads_the_horizontal_speed_whatever_the_attitude(euler) -> None:
    # a world velocity with horizontal part (4, -3) (5 m/s) and a climb of 1 m/s, seen in
    # base_link through the ZYX rotation built independently (scipy): the VBox reads 5 m/s
    roll, pitch, yaw = euler
    rot = Rotation.from_euler("ZYX", [yaw, pitch, roll])
    v_body = rot.inv().apply([4.0, -3.0, 1.0])
    out = speed_channels_rows(np.array([euler]), v_body[None, :], None, 8.0)
    assert out[0, 0] == pytest.approx(5.0, abs=1e-12)
    assert math.isnan(out[0, 1])  # no wheel spin given: the CVT speed is not measured


def test_cvt_speed_is_rear_axle_spin_times_the_reduction_ratio() -> None:
    spin = np.array([[10.0, 11.0, 25.0, 25.0], [0.0, 0.0, 27.0, 27.0]])
    out = speed_channels_rows(np.zeros((2, 3)), None, spin, 7.5)
    np.testing.assert_allclose(out[:, 1], [25.0 * 7.5, 27.0 * 7.5], rtol=0, atol=1e-12)
    assert np.isnan(out[:, 0]).all()


def test_emulated_speed_of_a_known_trace_constant_and_ramp() -> None:
    # 1 kHz truth, 100 Hz samples, the 20 Hz 2nd-order Butterworth started at steady state:
    # a constant passes unchanged; a ramp a t comes out as a (t - tau) after the transient,
    # tau the filter's group delay at DC: for H(z) = sum b_k z^-k / sum a_k z^-k it is
    # (sum k b_k / sum b_k - sum k a_k / sum a_k) / f_s (the analog sqrt(2) / (2 pi 20 Hz)
    # = 11.25 ms, less 15 us from the bilinear transform at 1 kHz)
    params = SensorParams().ideal()
    ratio = params.cvt_speed.reduction_ratio
    model = SensorModel(params, GEO, input_rate_hz=1000.0)
    frames = model.step_block(_block(2000, 1000.0, lambda t: np.full_like(t, 6.9), lambda t: np.full_like(t, 26.0)))
    assert len(frames) == 200
    np.testing.assert_allclose([f.vbox_speed_mps for f in frames], 6.9, rtol=1e-12)
    np.testing.assert_allclose([f.cvt_secondary_speed_radps for f in frames], 26.0 * ratio, rtol=1e-12)

    a = 2.0  # m/s^2
    model = SensorModel(params, GEO, input_rate_hz=1000.0)
    frames = model.step_block(_block(3000, 1000.0, lambda t: 1.0 + a * t, lambda t: (1.0 + a * t) / 0.25))
    t = np.array([f.time_s for f in frames])
    v = np.array([f.vbox_speed_mps for f in frames])
    w = np.array([f.cvt_secondary_speed_radps for f in frames])
    b, a_z = signal.butter(2, 20.0, fs=1000.0)
    k = np.arange(3)
    tau = (np.sum(k * b) / np.sum(b) - np.sum(k * a_z) / np.sum(a_z)) / 1000.0
    assert tau == pytest.approx(math.sqrt(2.0) / (2.0 * math.pi * 20.0), rel=2e-3)
    late = t > 1.0
    np.testing.assert_allclose(v[late], 1.0 + a * (t[late] - tau), rtol=1e-9)
    np.testing.assert_allclose(w[late], (1.0 + a * (t[late] - tau)) / 0.25 * ratio, rtol=1e-9)


def test_speed_noise_resolution_and_ratio_come_from_the_parameters() -> None:
    base = SensorParams()
    p = base.replace(
        vbox=base.vbox.replace(noise_std=0.05, quantum=0.01),
        cvt_speed=base.cvt_speed.replace(noise_std=0.0, quantum=0.0, reduction_ratio=9.0),
    )
    model = SensorModel(p, GEO, input_rate_hz=1000.0)
    frames = model.step_block(_block(40000, 1000.0, lambda t: np.full_like(t, 7.0), lambda t: np.full_like(t, 26.0)))
    v = np.array([f.vbox_speed_mps for f in frames])
    k = v / 0.01
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)  # multiples of the 0.01 m/s quantum
    assert np.std(v) == pytest.approx(math.sqrt(0.05**2 + 0.01**2 / 12), rel=0.1)
    np.testing.assert_allclose([f.cvt_secondary_speed_radps for f in frames], 26.0 * 9.0, rtol=1e-12)


def test_speed_noise_is_a_stream_of_its_own() -> None:
    # the suspension channels keep their draws whatever the speed channels' noise
    base = SensorParams()
    quiet = SensorModel(base.replace(vbox=base.vbox.replace(noise_std=0.0)), GEO, input_rate_hz=1000.0)
    loud = SensorModel(base.replace(vbox=base.vbox.replace(noise_std=1.0, bias_std=1.0)), GEO, input_rate_hz=1000.0)
    blk = _block(500, 1000.0, lambda t: np.full_like(t, 7.0), lambda t: np.full_like(t, 26.0))
    fq, fl = quiet.step_block(blk), loud.step_block(blk)
    for a, b in zip(fq, fl):
        np.testing.assert_array_equal(a.body_accel_mps2, b.body_accel_mps2)
        np.testing.assert_array_equal(a.imu_rate_radps, b.imu_rate_radps)
        assert a.cvt_secondary_speed_radps == b.cvt_secondary_speed_radps
    assert np.std([b.vbox_speed_mps - a.vbox_speed_mps for a, b in zip(fq, fl)]) > 0.5


def test_without_velocity_and_spin_the_speed_channels_are_not_measured() -> None:
    blk = _block(20, 1000.0, lambda t: np.full_like(t, 7.0), lambda t: np.full_like(t, 26.0))
    full = SensorModel(SensorParams(), GEO, input_rate_hz=1000.0).step_block(blk)
    del blk["velocity_body_mps"], blk["wheel_spin_radps"]
    bare = SensorModel(SensorParams(), GEO, input_rate_hz=1000.0).step_block(blk)
    assert all(math.isnan(f.vbox_speed_mps) and math.isnan(f.cvt_secondary_speed_radps) for f in bare)
    for a, b in zip(full, bare):
        np.testing.assert_array_equal(a.damper_pot_m, b.damper_pot_m)
        np.testing.assert_array_equal(a.body_accel_mps2, b.body_accel_mps2)
