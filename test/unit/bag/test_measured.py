"""Loading a bag for replay: damaged, incomplete or inconsistent bags stop with a clear error."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from baja_control.errors import DataError, FileFormatError
from baja_sim.bag.measured import load_measured

from .bagtools import rewrite


def _stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def test_sample_loads_completely(sample_bag):
    drive = load_measured(sample_bag)
    assert len(drive) == 601
    np.testing.assert_allclose(np.diff(drive.time_s), 0.01, atol=1e-9)
    assert set(drive.extras) == {"body_height", "cvt_secondary_speed", "vbox_speed"}


def test_truncated_bag_is_a_file_format_error(tmp_path, sample_bag):
    bag = tmp_path / "cut"
    shutil.copytree(sample_bag, bag)
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError):
        load_measured(bag)


def test_corrupt_bag_is_a_file_format_error(tmp_path, sample_bag):
    bag = tmp_path / "bad"
    shutil.copytree(sample_bag, bag)
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    data[-200:] = b"\0" * 200  # footer and summary offsets destroyed
    mcap.write_bytes(bytes(data))
    with pytest.raises(FileFormatError):
        load_measured(bag)


def test_missing_topic(tmp_path, sample_bag):
    bag = rewrite(sample_bag, tmp_path / "b", lambda rows: [r for r in rows if r[0] != "/gyro/data"])
    with pytest.raises(DataError, match=r"topics \['/gyro/data'\] missing"):
        load_measured(bag)


def test_wrong_type(tmp_path, sample_bag):
    def edit(rows):
        for topic, ty, ts, msg in rows:
            if topic == "/imu/data":
                continue
            yield topic, ty, ts, msg
            if topic == "/sensors/extra":
                yield "/imu/data", ty, ts, msg  # JointState where an Imu belongs

    with pytest.raises(DataError, match="/imu/data is sensor_msgs/msg/JointState"):
        load_measured(rewrite(sample_bag, tmp_path / "b", edit))


def test_clock_jump(tmp_path, sample_bag):
    def edit(rows):
        for topic, ty, ts, msg in rows:
            if _stamp_ns(msg) >= 3_000_000_000:
                msg.header.stamp.sec += 5  # the logger's clock jumped 5 s forward
            yield topic, ty, ts, msg

    with pytest.raises(DataError, match=r"clock jump at t = 2\.990 s"):
        load_measured(rewrite(sample_bag, tmp_path / "b", edit))


def test_lost_messages_stop_unless_allowed(tmp_path, sample_bag):
    lost = 1_500_000_000

    def edit(rows):
        return [r for r in rows if not (r[0] == "/sensors/suspension" and _stamp_ns(r[3]) == lost)]

    bag = rewrite(sample_bag, tmp_path / "b", edit)
    with pytest.raises(DataError, match=r"1 sample stamps lack.*1\.500 s"):
        load_measured(bag)
    drive = load_measured(bag, allow_incomplete=True)
    assert drive.skipped_ns == (lost,)
    assert len(drive) == 600 and lost not in drive.stamps_ns
    assert drive.holes_s == ((pytest.approx(1.49), pytest.approx(1.51)),)


def test_fast_decoding_equals_the_per_message_path(sample_bag):
    fast = load_measured(sample_bag)
    slow = load_measured(sample_bag, fast=False)
    np.testing.assert_array_equal(fast.stamps_ns, slow.stamps_ns)
    assert set(fast.frames) == set(slow.frames) and set(fast.extras) == set(slow.extras)
    for key in slow.frames:
        np.testing.assert_allclose(fast.frames[key], slow.frames[key], rtol=0, atol=1e-15, err_msg=key)
    for key in slow.extras:
        np.testing.assert_array_equal(fast.extras[key], slow.extras[key])
