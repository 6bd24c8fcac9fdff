"""Message conversions are lossless, so the graph computes with the offline numbers."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_control.nodes import convert  # needs baja_msgs, built by `make setup`
from baja_control.sensing import SensorFrame


def random_state(rng: np.random.Generator) -> dict[str, np.ndarray]:
    from baja_msgs.msg import VehicleState

    out: dict[str, np.ndarray] = {}
    for name, ftype in VehicleState.get_fields_and_field_types().items():
        if name == "header":
            continue
        if ftype.startswith("boolean"):
            out[name] = rng.random(4) > 0.5
        elif "[" in ftype:
            n = int(ftype.split("[")[1].rstrip("]"))
            out[name] = rng.normal(size=n)
        else:
            out[name] = np.float64(rng.normal())
    return out


def test_state_round_trip_is_bit_exact() -> None:
    rng = np.random.default_rng(3)
    sample = random_state(rng)
    back = convert.msg_to_state(convert.state_to_msg(sample, 12.34))
    assert set(back) == set(sample)
    for key, value in sample.items():
        np.testing.assert_array_equal(back[key], value, err_msg=key)


def test_time_conversion_rounds_to_nanoseconds_and_rejects_bad_stamps() -> None:
    t = convert.to_time(1.0 + 0.01 * 7)
    assert (t.sec, t.nanosec) == (1, 70_000_000)
    assert convert.to_nanoseconds(convert.to_time(123.456789012)) == 123_456_789_012
    for bad in (float("nan"), -1.0, float("inf")):
        with pytest.raises(DataError, match="stamp"):
            convert.to_time(bad)


def test_sensor_frame_round_trip() -> None:
    rng = np.random.default_rng(5)
    frame = SensorFrame(
        time_s=3.25,
        body_accel_mps2=rng.normal(size=(3, 3)),
        wheel_accel_mps2=rng.normal(size=4),
        damper_pot_m=rng.normal(size=4),
        rack_pot_m=0.012,
        gyro_radps=rng.normal(size=3),
        imu_euler_rad=np.array([0.1, -0.2, 2.5]),
        imu_rate_radps=rng.normal(size=3),
        imu_accel_mps2=rng.normal(size=3),
    )
    msgs = convert.frame_to_msgs(frame, frame.time_s, {"angle": 1e-4, "rate": 1e-5, "accel": 1e-2, "gyro": 1e-5})
    assert all(m.header.stamp == msgs[0].header.stamp for m in msgs)
    assert msgs[2].header.frame_id == "imu_link" and msgs[2].orientation_covariance[0] == 1e-4
    assert msgs[3].orientation_covariance[0] == -1.0  # gyro: orientation not provided
    back = convert.msgs_to_frame(*msgs)
    assert back.time_s == pytest.approx(3.25, abs=1e-9)
    for name in (
        "body_accel_mps2",
        "wheel_accel_mps2",
        "damper_pot_m",
        "gyro_radps",
        "imu_rate_radps",
        "imu_accel_mps2",
    ):
        np.testing.assert_array_equal(getattr(back, name), getattr(frame, name), err_msg=name)
    assert back.rack_pot_m == frame.rack_pot_m
    np.testing.assert_allclose(back.imu_euler_rad, frame.imu_euler_rad, atol=1e-12)


@pytest.mark.parametrize("euler", [(0.0, 0.0, 0.0), (0.3, -0.4, 1.0), (-1.0, 1.2, -3.0)])
def test_quaternion_matches_rotation_matrix(euler: tuple[float, float, float]) -> None:
    from scipy.spatial.transform import Rotation

    q = convert.quaternion_from_euler(*euler)
    ref = Rotation.from_euler("ZYX", euler[::-1]).as_quat()  # scipy: x, y, z, w
    assert np.allclose(q, ref) or np.allclose(q, -ref)


def test_command_with_nan_or_out_of_range_current_never_becomes_a_message() -> None:
    from types import SimpleNamespace

    def cmd(current: list[float]) -> SimpleNamespace:
        z = np.zeros(4)
        return SimpleNamespace(
            current_a=np.array(current),
            expected_force_n=z,
            requested_current_a=z,
            saturated=np.zeros(4, bool),
            thermal_limited=np.zeros(4, bool),
            supply_limited=np.zeros(4, bool),
            current_limit_a=np.array([2.0, 2.0, 2.0, 1.7]),
        )

    msg = convert.command_to_msg(cmd([0.0, 1.0, 2.0, 0.5]), 1.0, 2.0, 0)
    assert list(msg.current_a) == [0.0, 1.0, 2.0, 0.5]
    assert list(msg.current_limit_a) == [2.0, 2.0, 2.0, 1.7]
    for bad in ([np.nan, 0, 0, 0], [0, 2.5, 0, 0], [-0.1, 0, 0, 0], [np.inf, 0, 0, 0]):
        with pytest.raises(DataError, match="damper current"):
            convert.command_to_msg(cmd(bad), 1.0, 2.0, 0)
