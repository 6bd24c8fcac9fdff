"""The speed channels through the messages: DaqSample fields, sensors/extra, the truth block,
and a bag of DaqSample messages read back by load_measured."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_control.nodes import convert
from baja_control.sensing import SensorFrame


def _frame(rng: np.random.Generator, t: float, vbox: float = 6.94, cvt: float = 208.3) -> SensorFrame:
    return SensorFrame(
        time_s=t,
        body_accel_mps2=rng.normal(size=(3, 3)),
        wheel_accel_mps2=rng.normal(size=4),
        damper_pot_m=rng.normal(0, 0.01, size=4),
        rack_pot_m=0.012,
        gyro_radps=rng.normal(size=3),
        imu_euler_rad=np.array([0.1, -0.2, 2.5]),
        imu_rate_radps=rng.normal(size=3),
        imu_accel_mps2=rng.normal(size=3),
        vbox_speed_mps=vbox,
        cvt_secondary_speed_radps=cvt,
    )


def test_daq_sample_carries_the_speeds_bit_exact_through_cdr() -> None:
    from rclpy.serialization import deserialize_message, serialize_message

    from baja_msgs.msg import DaqSample

    frame = _frame(np.random.default_rng(1), 2.5, vbox=6.9444444444444, cvt=1.0 / 3.0 * 625.0)
    msg = deserialize_message(serialize_message(convert.frame_to_daq(frame, frame.time_s)), DaqSample)
    back = convert.daq_to_frame(msg)
    assert (
        back.vbox_speed_mps == frame.vbox_speed_mps
        and back.cvt_secondary_speed_radps == frame.cvt_secondary_speed_radps
    )
    np.testing.assert_array_equal(back.damper_pot_m, frame.damper_pot_m)


def test_a_frame_without_speeds_gives_nan_fields_not_zero() -> None:
    frame = _frame(np.random.default_rng(2), 0.0)
    bare = SensorFrame(
        **{k: v for k, v in frame.__dict__.items() if k not in ("vbox_speed_mps", "cvt_secondary_speed_radps")}
    )
    msg = convert.frame_to_daq(bare, 0.0)
    assert math.isnan(msg.vbox_speed_mps) and math.isnan(msg.cvt_secondary_speed_radps)


def test_per_sensor_form_sensors_extra_round_trip() -> None:
    rng = np.random.default_rng(3)
    frame = _frame(rng, 1.25)
    extra = convert.frame_to_extra(frame, frame.time_s)
    assert list(extra.name) == ["vbox_speed", "cvt_secondary_speed"]  # the channel names of an imported bag
    assert list(extra.position) == [frame.vbox_speed_mps, frame.cvt_secondary_speed_radps]
    assert len(extra.velocity) == 0 and len(extra.effort) == 0 and extra.header.frame_id == "base_link"
    msgs = convert.frame_to_msgs(frame, frame.time_s)
    assert extra.header.stamp == msgs[0].header.stamp
    back = convert.msgs_to_frame(*msgs, extra)
    assert (
        back.vbox_speed_mps == frame.vbox_speed_mps
        and back.cvt_secondary_speed_radps == frame.cvt_secondary_speed_radps
    )
    # without sensors/extra (a car without the speed sensors) the speeds are not measured
    plain = convert.msgs_to_frame(*msgs)
    assert math.isnan(plain.vbox_speed_mps) and math.isnan(plain.cvt_secondary_speed_radps)
    # a channel that is not measured is left out of sensors/extra, not sent as a number
    only_cvt = convert.frame_to_extra(SensorFrame(**{**frame.__dict__, "vbox_speed_mps": math.nan}), 1.25)
    assert list(only_cvt.name) == ["cvt_secondary_speed"]
    extra.position = [1.0]
    with pytest.raises(DataError, match="sensors/extra: 2 names and 1 positions"):
        convert.msgs_to_frame(*msgs, extra)


def test_truth_block_carries_velocity_and_wheel_spin() -> None:
    rng = np.random.default_rng(4)
    samples = [
        {name: (rng.normal(size=w) if w else np.float64(rng.normal())) for name, w in convert.BLOCK_FIELDS}
        for _ in range(10)
    ]
    cols = convert.msg_to_block_arrays(convert.block_to_msg(samples, 0.01))
    np.testing.assert_array_equal(cols["velocity_body_mps"], np.array([s["velocity_body_mps"] for s in samples]))
    np.testing.assert_array_equal(cols["wheel_spin_radps"], np.array([s["wheel_spin_radps"] for s in samples]))


def _daq_bag(path: Path, frames: list[SensorFrame]) -> Path:
    from rclpy.serialization import serialize_message
    from rosbags.rosbag2 import StoragePlugin, Writer

    from baja_control.recording.typestore import typestore

    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    try:
        conn = writer.add_connection("/sensors/daq", "baja_msgs/msg/DaqSample", typestore=typestore())
        for f in frames:
            writer.write(conn, int(round(f.time_s * 1e9)), serialize_message(convert.frame_to_daq(f, f.time_s)))
    finally:
        writer.close()
    return path


@pytest.mark.parametrize("fast", [True, False])
def test_load_measured_reads_the_speeds_of_a_daq_bag(tmp_path: Path, fast: bool) -> None:
    from baja_sim.bag.measured import load_measured

    rng = np.random.default_rng(5)
    v = 6.0 + 0.1 * np.arange(50)
    frames = [_frame(rng, 0.01 * k, vbox=float(v[k]), cvt=float(v[k] / 0.27 * 8.0)) for k in range(50)]
    drive = load_measured(_daq_bag(tmp_path / "bag", frames), fast=fast)
    np.testing.assert_array_equal(drive.extras["vbox_speed"], v)
    np.testing.assert_array_equal(drive.extras["cvt_secondary_speed"], [f.cvt_secondary_speed_radps for f in frames])
    assert "vbox_speed_mps" not in drive.frames  # the speeds are extras, as in an imported bag


def test_a_daq_bag_without_speed_sensors_has_no_speed_channel(tmp_path: Path) -> None:
    from baja_sim.bag.measured import load_measured
    from baja_sim.bag.validate import speed_program

    rng = np.random.default_rng(6)
    frames = [_frame(rng, 0.01 * k, vbox=math.nan, cvt=math.nan) for k in range(20)]
    drive = load_measured(_daq_bag(tmp_path / "bag", frames))
    assert drive.extras == {}
    with pytest.raises(DataError, match="neither a usable vbox_speed nor cvt_secondary_speed"):
        speed_program(drive.time_s, drive.extras, "auto", 8.0, 0.27)


def test_a_daq_bag_with_a_speed_gap_names_topic_field_and_stamp(tmp_path: Path) -> None:
    from baja_sim.bag.measured import load_measured

    rng = np.random.default_rng(7)
    frames = [_frame(rng, 0.01 * k, vbox=math.nan if k == 13 else 7.0) for k in range(20)]
    with pytest.raises(DataError, match=r"/sensors/daq field vbox_speed_mps at stamp 0\.130 s: value nan"):
        load_measured(_daq_bag(tmp_path / "bag", frames))
