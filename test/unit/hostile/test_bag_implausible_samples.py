"""NaN, Inf or physically implausible samples inside a bag stop the replay with their topic, field and stamp."""

from __future__ import annotations

import math

import pytest
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from baja_control.errors import DataError
from baja_control.recording.typestore import typestore
from baja_sim.bag.measured import load_measured
from baja_sim.cli.main import main

from ._bag_hostile import SAMPLE_BAG


def _edited(dst, topic, k, edit):
    """The sample with message k of ``topic`` changed by ``edit(msg)``."""
    store = typestore()
    with Reader(SAMPLE_BAG) as reader:
        rows = [(c.topic, c.msgtype, ts, store.deserialize_cdr(raw, c.msgtype)) for c, ts, raw in reader.messages()]
    seen = 0
    w = Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    conns = {}
    for t, ty, ts, msg in rows:
        if t == topic:
            if seen == k:
                edit(msg)
            seen += 1
        if t not in conns:
            conns[t] = w.add_connection(t, ty, typestore=store)
        w.write(conns[t], ts, store.serialize_cdr(msg, ty))
    w.close()
    return dst


def _set_stroke(value):
    def edit(msg):
        msg.damper_stroke_m = msg.damper_stroke_m.copy()
        msg.damper_stroke_m[1] = value

    return edit


def _set_accel(msg):
    msg.linear_acceleration.z = 1e300


CASES = [
    ("/sensors/suspension", _set_stroke(math.nan), "damper_stroke_m"),
    ("/sensors/suspension", _set_stroke(math.inf), "damper_stroke_m"),
    ("/imu/data", _set_accel, "linear_acceleration"),
]


@pytest.mark.parametrize("topic, edit, fld", CASES)
def test_replay_validate_refuses_non_finite_or_implausible(tmp_path, capsys, topic, edit, fld):
    bag = _edited(tmp_path / "bad", topic, 300, edit)
    code = main(["replay", str(bag), "--mode", "validate", "--json"])
    captured = capsys.readouterr()
    assert code == 2, captured.out[:300]
    err = captured.err.strip()
    assert len(err.splitlines()) == 1 and topic in err and fld in err and "3.000" in err  # stamp of sample 300


def test_load_measured_names_the_sample(tmp_path):
    bag = _edited(tmp_path / "bad", "/sensors/suspension", 10, _set_stroke(2.5))  # 2.5 m of damper stroke
    with pytest.raises(DataError, match=r"/sensors/suspension.*damper_stroke_m.*0\.100"):
        load_measured(bag)
