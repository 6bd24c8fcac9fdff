"""bag recover: a bag cut anywhere keeps every complete chunk; rosbags and mcap open the result."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
from rosbags.rosbag2 import StoragePlugin, Writer

from baja_control.errors import FileFormatError
from baja_control.recording.typestore import typestore
from baja_sim.bag.reader import read_messages, topic_summary
from baja_sim.bag.recover import recover, scan_mcap
from baja_sim.testing.mcap_count import complete_record_messages


@pytest.fixture(scope="module")
def big_bag(tmp_path_factory):
    """~3.5 MiB of JointState messages (rosbags closes a chunk above 1 MiB: 3 complete chunks)."""
    store = typestore()
    js, hdr, tm = (
        store.types[n] for n in ("sensor_msgs/msg/JointState", "std_msgs/msg/Header", "builtin_interfaces/msg/Time")
    )
    path = tmp_path_factory.mktemp("big") / "bag"
    w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    conn = w.add_connection("/sensors/extra", "sensor_msgs/msg/JointState", typestore=store)
    for k in range(1750):
        msg = js(
            header=hdr(stamp=tm(sec=k // 100, nanosec=(k % 100) * 10_000_000), frame_id="base_link"),
            name=["a"],
            position=np.full(250, float(k)),
            velocity=np.zeros(0),
            effort=np.zeros(0),
        )
        w.write(conn, k * 10_000_000, store.serialize_cdr(msg, "sensor_msgs/msg/JointState"))
    w.close()
    return path


@pytest.mark.parametrize("fraction", [0.45, 0.8])
def test_cut_bag_keeps_every_complete_chunk(tmp_path, big_bag, fraction):
    data = next(big_bag.glob("*.mcap")).read_bytes()
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "cut.mcap").write_bytes(data[: int(len(data) * fraction)])  # no footer, no metadata.yaml
    expected = complete_record_messages(cut / "cut.mcap")
    assert expected > 0
    report = recover(cut, tmp_path / "rec")
    assert report["messages"] == expected and not report["had_footer"] and report["bytes_discarded"] > 0
    assert topic_summary(tmp_path / "rec")["/sensors/extra"]["count"] == expected
    values = [m.msg.position[0] for m in read_messages(tmp_path / "rec")]
    assert values == [float(k) for k in range(expected)]  # in order, nothing lost before the cut
    with open(next((tmp_path / "rec").glob("*.mcap")), "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary.statistics.message_count == expected


def test_complete_bag_recovers_everything(tmp_path, big_bag):
    report = recover(big_bag, tmp_path / "rec")
    assert report["had_footer"] and report["messages"] == 1750 and report["bytes_discarded"] == 0


def test_scan_counts_chunks_like_mcap(big_bag):
    path = next(big_bag.glob("*.mcap"))
    with open(path, "rb") as fh:
        chunks = sum(isinstance(r, Chunk) for r in StreamReader(fh, emit_chunks=True).records)
    assert scan_mcap(path).complete_chunks == chunks


def test_nothing_to_recover_and_not_mcap(tmp_path, big_bag):
    data = next(big_bag.glob("*.mcap")).read_bytes()
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "a.mcap").write_bytes(data[:5000])
    with pytest.raises(FileFormatError, match="no complete chunk"):
        recover(tmp_path / "a")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "b.mcap").write_bytes(b"not an mcap file")
    with pytest.raises(FileFormatError, match="not an MCAP"):
        recover(tmp_path / "b")


def test_a_killed_recording_is_recovered_with_its_offered_qos(tmp_path):
    """The recorder's writer stopped before its summary (no metadata.yaml): the recovered bag
    offers each topic's QoS again, read from the Channel records in the chunks."""
    import yaml

    from baja_control.recording.mcap_bag import BagWriter

    qos = {
        "history": "keep_last",
        "depth": 7,
        "reliability": "best_effort",
        "durability": "volatile",
        "deadline": {"sec": 0, "nsec": 0},
        "lifespan": {"sec": 0, "nsec": 0},
        "liveliness": "automatic",
        "liveliness_lease_duration": {"sec": 0, "nsec": 0},
        "avoid_ros_namespace_conventions": False,
    }
    store = typestore()
    empty = store.types["std_msgs/msg/Empty"]
    bag = BagWriter(tmp_path / "rec", max_buffer_bytes=100)
    cid = bag.add_topic("/t", "std_msgs/msg/Empty", [qos])
    for k in range(50):
        bag.write(cid, 1000 + k, bytes(store.serialize_cdr(empty(), "std_msgs/msg/Empty")))
    bag.flush()
    bag.abandon()  # as a SIGKILL leaves it: chunks, no summary, no metadata.yaml
    assert not (tmp_path / "rec" / "metadata.yaml").exists()
    report = recover(tmp_path / "rec", tmp_path / "out")
    assert report["messages"] == 50 and report["summary_ok"] is None
    info = yaml.safe_load((tmp_path / "out" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    (topic,) = info["topics_with_message_count"]
    assert topic["message_count"] == 50 and topic["topic_metadata"]["offered_qos_profiles"] == [qos]
