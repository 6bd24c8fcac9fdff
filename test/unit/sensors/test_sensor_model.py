"""Sensor emulation: specific force physics, noise/bias/quantisation, 20 Hz low-pass, latency."""

import math

import numpy as np
import pytest
from scipy import signal

from baja_sim.sensors import SensorModel, SensorParams, default_geometry, specific_force
from baja_sim.vehicle_params import GRAVITY_MPS2 as G

GEO = default_geometry()


def _sample(t=0.0, acc=(0, 0, 0), om=(0, 0, 0), al=(0, 0, 0), eu=(0, 0, 0), wheel_acc=0.0, stroke=0.0, rack=0.0):
    return dict(
        time_s=np.array(t),
        accel_body_mps2=np.array(acc, float),
        angular_velocity_body_radps=np.array(om, float),
        angular_accel_body_radps2=np.array(al, float),
        euler_rad=np.array(eu, float),
        wheel_vertical_accel_mps2=np.full(4, wheel_acc),
        damper_stroke_m=np.full(4, stroke),
        steering_rack_m=np.array(rack),
    )


def test_level_and_tilted_car_read_gravity_as_specific_force():
    m = SensorModel(SensorParams().ideal(), GEO)
    f = m.step(_sample())
    np.testing.assert_allclose(f.body_accel_mps2, np.tile([0, 0, G], (3, 1)), atol=1e-12)
    np.testing.assert_allclose(f.wheel_accel_mps2, G)
    roll = 0.1
    m = SensorModel(SensorParams().ideal(), GEO)
    f = m.step(_sample(eu=(roll, 0, 0)))
    # roll positive = right side down: gravity has a +y (left) body component
    np.testing.assert_allclose(f.imu_accel_mps2, [0, G * math.sin(roll), G * math.cos(roll)], atol=1e-12)
    pitch = 0.05  # nose down: gravity has a -x body component
    f = SensorModel(SensorParams().ideal(), GEO).step(_sample(eu=(0, pitch, 0)))
    assert f.imu_accel_mps2[0] == pytest.approx(-G * math.sin(pitch))


def test_rotation_terms_at_offset_accelerometers():
    r = np.array([1.0, 0.5, 0.0])
    om, al = np.array([0.0, 0.0, 2.0]), np.array([3.0, 0.0, 0.0])
    f = specific_force(np.zeros(3), om, al, np.zeros(3), r, g=0.0)
    # yaw 2 rad/s: centripetal -w^2 (x, y); roll acceleration 3 rad/s^2 at y = 0.5: +1.5 in z
    np.testing.assert_allclose(f, [-4.0, -2.0, 1.5])


def test_noise_bias_deterministic_by_seed_and_quantised():
    base = SensorParams(lowpass_order=0)
    a = SensorModel(base, GEO)
    b = SensorModel(base, GEO)
    c = SensorModel(base.replace(seed=2), GEO)
    fa = [a.step(_sample(t=k * 0.01)).body_accel_mps2 for k in range(2000)]
    fb = [b.step(_sample(t=k * 0.01)).body_accel_mps2 for k in range(2000)]
    fc = [c.step(_sample(t=k * 0.01)).body_accel_mps2 for k in range(2000)]
    np.testing.assert_array_equal(fa, fb)
    assert not np.array_equal(fa, fc)
    arr = np.asarray(fa)
    q = base.body_accel.quantum
    np.testing.assert_allclose(arr / q, np.round(arr / q), atol=1e-6)
    # per-channel std is the noise std, per-channel mean the drawn bias
    assert np.std(arr[:, 0, 0]) == pytest.approx(base.body_accel.noise_std, rel=0.1)  # noise of the sampled output
    np.testing.assert_allclose(arr.mean(axis=0).ravel() - np.tile([0, 0, G], 3), a.bias[:9], atol=0.01)
    assert np.std(a.bias[:9]) > 0.0


def test_lowpass_is_20hz_butterworth_at_100hz():
    p = SensorParams().ideal()
    fs = p.sample_rate_hz
    for f_hz, gain in ((20.0, 1 / math.sqrt(2)), (2.0, 1.0)):
        m = SensorModel(p, GEO)
        n = 1000
        out = np.array(
            [m.step(_sample(t=k / fs, rack=math.sin(2 * math.pi * f_hz * k / fs))).rack_pot_m for k in range(n)]
        )
        amp = np.sqrt(2) * np.std(out[200:])
        assert amp == pytest.approx(gain, rel=0.03)
    # independent: the design equals scipy's Butterworth
    b, a = signal.butter(2, 20.0, fs=100.0)
    _w, h = signal.freqz(b, a, worN=[20.0], fs=100.0)
    assert abs(h[0]) == pytest.approx(1 / math.sqrt(2), rel=1e-6)


def test_latency_delays_a_step_by_whole_samples():
    p = SensorParams(lowpass_order=0).ideal()
    p = p.replace(string_pot=p.string_pot.replace(latency_samples=3))
    m = SensorModel(p, GEO)
    out = [m.step(_sample(t=k * 0.01, stroke=0.0 if k < 5 else 0.01, rack=0.0 if k < 5 else 0.01)) for k in range(12)]
    pots = [f.damper_pot_m[0] for f in out]
    racks = [f.rack_pot_m for f in out]
    assert racks.index(0.01) == 5  # rack: no latency
    assert pots.index(0.01) == 8  # pots: 3 samples late


def test_missing_state_key_is_a_data_error():
    from baja_control.errors import DataError

    s = _sample()
    del s["damper_stroke_m"]
    with pytest.raises(DataError):
        SensorModel(SensorParams(), GEO).step(s)


def test_fine_input_is_low_passed_before_sampling_no_aliasing():
    # 90 Hz at 1 kHz input: sampled at 100 Hz it would alias to 10 Hz with full amplitude;
    # the 20 Hz Butterworth acting before sampling leaves |H(90 Hz)| = 1/sqrt(1 + 4.5^4) ~ 0.049.
    p = SensorParams().ideal()
    m = SensorModel(p, GEO, input_rate_hz=1000.0)
    frames = [m.step(_sample(t=k / 1000.0, rack=math.sin(2 * math.pi * 90.0 * k / 1000.0))) for k in range(3000)]
    out = np.array([f.rack_pot_m for f in frames if f is not None])
    assert len(out) == 300  # one frame per 10 input samples
    amp = np.sqrt(2) * np.std(out[50:])
    assert amp < 0.06
    assert amp == pytest.approx(1 / math.sqrt(1 + 4.5**4), rel=0.3)


def test_input_rate_must_be_an_integer_multiple():
    from baja_control.errors import DataError

    with pytest.raises(DataError):
        SensorModel(SensorParams(), GEO, input_rate_hz=250.0)


def test_block_step_equals_sample_by_sample_with_noise_latency_and_odd_splits():
    """The vectorised block path (sensor emulator node, emulate) gives the very frames
    of the per-sample path (offline loop), whatever the block boundaries."""
    rng = np.random.default_rng(7)
    n = 237
    block = dict(
        time_s=np.arange(n) * 1e-3,
        accel_body_mps2=rng.normal(0, 5, (n, 3)),
        angular_velocity_body_radps=rng.normal(0, 1, (n, 3)),
        angular_accel_body_radps2=rng.normal(0, 20, (n, 3)),
        euler_rad=rng.normal(0, 0.1, (n, 3)),
        wheel_vertical_accel_mps2=rng.normal(0, 30, (n, 4)),
        damper_stroke_m=rng.normal(0, 0.02, (n, 4)),
        steering_rack_m=rng.normal(0, 0.01, n),
    )
    params = SensorParams().replace(sample_rate_hz=100.0)
    params = params.replace(imu_rate=params.imu_rate.replace(latency_samples=2))
    one, blk = SensorModel(params, GEO, input_rate_hz=1000.0), SensorModel(params, GEO, input_rate_hz=1000.0)
    by_sample = [f for f in (one.step({k: v[i] for k, v in block.items()}) for i in range(n)) if f is not None]
    by_block = []
    for lo, hi in ((0, 1), (1, 11), (11, 18), (18, 121), (121, n)):
        by_block += blk.step_block({k: v[lo:hi] for k, v in block.items()})
    assert len(by_sample) == len(by_block) == 24
    for a, b in zip(by_sample, by_block):
        assert a.time_s == b.time_s
        for name in (
            "body_accel_mps2",
            "wheel_accel_mps2",
            "damper_pot_m",
            "gyro_radps",
            "imu_euler_rad",
            "imu_rate_radps",
            "imu_accel_mps2",
        ):
            np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=0, atol=1e-12, err_msg=name)
        assert abs(a.rack_pot_m - b.rack_pot_m) <= 1e-12
    assert blk.last_input_was_sampled is False and (n - 1) % 10 != 0
