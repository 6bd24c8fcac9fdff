"""A bag written with another layout of a message: a one-line error naming bag, topic and difference;
``bag recover`` keeps the bag's own schema records."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from baja_control.errors import DataError
from baja_control.recording.typestore import baja_msg_dir, typestore
from baja_sim.bag.measured import load_measured
from baja_sim.bag.recover import recover
from baja_sim.cli.main import main

from ._bag_hostile import SAMPLE_BAG

SUSP = "baja_msgs/msg/SuspensionSensors"


def _old_store():
    """Today's types, except SuspensionSensors with float32 strokes (an older layout)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for path in sorted(baja_msg_dir().glob("*.msg")):
        text = path.read_text()
        if path.stem == "SuspensionSensors":
            text = text.replace("float64[4] damper_stroke_m", "float32[4] damper_stroke_m")
            assert "float32[4] damper_stroke_m" in text
        types.update(get_types_from_msg(text, f"baja_msgs/msg/{path.stem}"))
    store.register(types)
    return store


@pytest.fixture
def old_bag(tmp_path):
    new, old = typestore(), _old_store()
    dst = tmp_path / "old"
    with Reader(SAMPLE_BAG) as reader:
        rows = [(c.topic, c.msgtype, ts, raw) for c, ts, raw in reader.messages()]
    w = Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    conns = {}
    for t, ty, ts, raw in rows:
        if t not in conns:
            conns[t] = w.add_connection(t, ty, typestore=old)
        if ty == SUSP:
            m = new.deserialize_cdr(raw, ty)
            m = old.types[SUSP](
                header=m.header,
                damper_stroke_m=m.damper_stroke_m.astype(np.float32),
                steering_rack_m=m.steering_rack_m,
                channel_status=m.channel_status,
            )
            raw = old.serialize_cdr(m, ty)
        w.write(conns[t], ts, raw)
    w.close()
    return dst


@pytest.mark.parametrize("mode", ["validate", "controller"])
def test_replay_of_an_old_layout_is_a_one_line_error(tmp_path, capsys, old_bag, mode):
    args = ["replay", str(old_bag), "--mode", mode] + (["--work", str(tmp_path / "w")] if mode == "controller" else [])
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(old_bag) in err and "/sensors/suspension" in err and "float32" in err and "float64" in err


def test_load_measured_of_an_old_layout(old_bag):
    with pytest.raises(DataError, match="damper_stroke_m"):
        load_measured(old_bag)


def test_recover_keeps_the_bags_own_schema(tmp_path, old_bag):
    src = next(old_bag.glob("*.mcap"))
    cut = tmp_path / "cut"
    cut.mkdir()
    data = src.read_bytes()
    (cut / "cut.mcap").write_bytes(data[: len(data) - 300])  # the writer died before the footer
    recover(cut, tmp_path / "rec")
    with open(next((tmp_path / "rec").glob("*.mcap")), "rb") as fh:
        schemas = {s.name: s.data for s in make_reader(fh).get_summary().schemas.values()}
    with open(src, "rb") as fh:
        original = {s.name: s.data for s in make_reader(fh).get_summary().schemas.values()}
    assert b"float32[4] damper_stroke_m" in schemas[SUSP]
    assert schemas == original
