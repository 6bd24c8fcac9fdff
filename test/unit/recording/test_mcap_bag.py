"""The raw-CDR bag writer: what it writes reads back byte for byte through rosbags, the mcap
library (CRCs validated) and the project's readers; CRCs catch a flipped byte; metadata.yaml is
written last and atomically; an existing path is refused; the offered QoS profiles round-trip."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import pytest
import yaml

from baja_control.errors import ConfigError
from baja_control.recording import mcap_bag
from baja_control.recording.mcap_bag import BagWriter
from baja_control.recording.typestore import typestore

REPO = Path(__file__).resolve().parents[3]
SAMPLE = REPO / "bags" / "samples" / "synthetic_bump"


def _qos(depth: int, reliability: str = "reliable", lease_ns: int = 2**63 - 1) -> dict:
    return {
        "history": "keep_last",
        "depth": depth,
        "reliability": reliability,
        "durability": "volatile",
        "deadline": {"sec": 9223372036, "nsec": 854775807},
        "lifespan": {"sec": 9223372036, "nsec": 854775807},
        "liveliness": "automatic",
        "liveliness_lease_duration": {"sec": lease_ns // 10**9, "nsec": lease_ns % 10**9},
        "avoid_ros_namespace_conventions": False,
    }


def _sample_rows() -> list[tuple[str, str, int, bytes]]:
    """(topic, msgtype, log time, CDR bytes) of the shipped sample bag, in log-time order (rosbags)."""
    from rosbags.rosbag2 import Reader

    with Reader(SAMPLE) as reader:
        return [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]


def _write(path: Path, rows, qos_for=lambda topic: [_qos(100)], **kwargs) -> dict[str, int]:
    ids: dict[str, int] = {}
    with BagWriter(path, **kwargs) as bag:
        for topic, msgtype, t, raw in rows:
            if topic not in ids:
                ids[topic] = bag.add_topic(topic, msgtype, qos_for(topic))
            bag.write(ids[topic], t, raw)
    return ids


@pytest.fixture(scope="module")
def rows() -> list[tuple[str, str, int, bytes]]:
    rows = _sample_rows()
    assert len({r[0] for r in rows}) >= 4 and len(rows) > 1000
    return rows


@pytest.mark.parametrize("compression", ["none", "zstd"])
def test_round_trip_through_rosbags_byte_for_byte(tmp_path, rows, compression):
    from rosbags.rosbag2 import Reader

    # a small buffer: many chunks, so chunk boundaries are exercised too
    _write(tmp_path / "bag", rows, compression=compression, max_buffer_bytes=20_000)
    with Reader(tmp_path / "bag") as reader:
        back = [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert reader.ros_distro == "jazzy"
        store = typestore()
        digests = {c.topic: c.digest for c in reader.connections}
    assert back == rows
    assert counts == {t: sum(r[0] == t for r in rows) for t in counts}
    for topic, msgtype, *_ in rows[:50]:
        assert digests[topic] == store.hash_rihs01(msgtype)


def test_round_trip_through_mcap_with_crc_validation(tmp_path, rows):
    from mcap.reader import make_reader

    _write(tmp_path / "bag", rows, max_buffer_bytes=20_000)
    with open(tmp_path / "bag" / "bag.mcap", "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary.statistics.chunk_count > 5
        back = [(ch.topic, sc.name, m.log_time, m.data) for sc, ch, m in reader.iter_messages(log_time_order=True)]
        for ch in summary.channels.values():
            schema = summary.schemas[ch.schema_id]
            assert ch.message_encoding == "cdr" and schema.encoding == "ros2msg"
            assert schema.data.decode() == typestore().generate_msgdef(schema.name, ros_version=2)[0]
            assert ch.metadata["topic_type_hash"] == typestore().hash_rihs01(schema.name)
    assert back == rows


def test_round_trip_through_the_project_readers(tmp_path, rows):
    from baja_sim.bag.measured import read_raw
    from baja_sim.bag.reader import read_messages, topic_summary

    _write(tmp_path / "bag", rows)
    topics = sorted({r[0] for r in rows})
    assert read_raw(tmp_path / "bag", topics) == [(t, ts, raw, mt) for t, mt, ts, raw in rows]
    summary = topic_summary(tmp_path / "bag")
    assert {t: v["count"] for t, v in summary.items()} == {t: sum(r[0] == t for r in rows) for t in topics}
    first = next(read_messages(tmp_path / "bag", topics=["/sensors/suspension"]))
    ref = next(r for r in rows if r[0] == "/sensors/suspension")
    assert first.log_time_ns == ref[2]
    assert typestore().serialize_cdr(first.msg, ref[1]) == ref[3]


def test_every_chunk_carries_its_crc_and_a_flipped_byte_is_caught(tmp_path, rows):
    from mcap.reader import make_reader
    from mcap.stream_reader import CRCValidationError

    _write(tmp_path / "bag", rows[:400], max_buffer_bytes=10_000)
    path = tmp_path / "bag" / "bag.mcap"
    buf = bytearray(path.read_bytes())
    pos, chunks = 8, []
    while pos < len(buf) - 8:
        op, length = struct.unpack_from("<BQ", buf, pos)
        if op == 0x06:  # Chunk: start, end, uncompressed size, uncompressed crc, compression, records
            _s, _e, size, crc, n = struct.unpack_from("<QQQII", buf, pos + 9)
            comp = bytes(buf[pos + 41 : pos + 41 + n]).decode()
            (rec_len,) = struct.unpack_from("<Q", buf, pos + 41 + n)
            records_at = pos + 49 + n
            assert comp == "" and rec_len == size
            assert crc == zlib.crc32(bytes(buf[records_at : records_at + rec_len])) != 0
            chunks.append(records_at + rec_len // 2)
        pos += 9 + length
    assert len(chunks) > 2
    buf[chunks[1]] ^= 0x10
    path.write_bytes(bytes(buf))
    with open(path, "rb") as fh, pytest.raises(CRCValidationError, match="Chunk"):
        list(make_reader(fh, validate_crcs=True).iter_messages())


def test_offered_qos_profiles_round_trip(tmp_path, rows):
    from rosbags.interfaces import QosDurability, QosHistory, QosReliability
    from rosbags.rosbag2 import Reader
    from rosbags.rosbag2.metadata import dump_qos_v9

    profiles = {
        t: [_qos(7 + i, "best_effort" if i % 2 else "reliable", lease_ns=1_500_000_000 + i)]
        for i, t in enumerate(sorted({r[0] for r in rows}))
    }
    profiles["/imu/data"].append(_qos(1))  # two publishers on one topic
    _write(tmp_path / "bag", rows[:300], qos_for=lambda topic: profiles[topic])
    with Reader(tmp_path / "bag") as reader:
        for conn in reader.connections:
            got = conn.ext.offered_qos_profiles
            assert dump_qos_v9(got) == profiles[conn.topic]
            assert got[0].history == QosHistory.KEEP_LAST and got[0].durability == QosDurability.VOLATILE
            assert got[0].reliability in (QosReliability.RELIABLE, QosReliability.BEST_EFFORT)
    # the same profiles in the MCAP channel metadata (what ros2 bag play reads from the storage)
    from mcap.reader import make_reader

    with open(tmp_path / "bag" / "bag.mcap", "rb") as fh:
        for ch in make_reader(fh).get_summary().channels.values():
            assert yaml.safe_load(ch.metadata["offered_qos_profiles"]) == profiles[ch.topic]


def test_metadata_has_rosbags_v9_layout(tmp_path, rows):
    from rosbags.rosbag2 import StoragePlugin, Writer

    ref = Writer(tmp_path / "ref", version=9, storage_plugin=StoragePlugin.MCAP)
    ref.open()
    conn = ref.add_connection(rows[0][0], rows[0][1], typestore=typestore())
    ref.write(conn, rows[0][2], rows[0][3])
    ref.close()
    _write(tmp_path / "bag", rows[:1])
    mine = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    theirs = yaml.safe_load((tmp_path / "ref" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert set(mine) == set(theirs) and mine["version"] == 9 and mine["ros_distro"] == "jazzy"
    assert set(mine["topics_with_message_count"][0]["topic_metadata"]) == set(
        theirs["topics_with_message_count"][0]["topic_metadata"]
    )
    for key in ("duration", "starting_time", "message_count", "storage_identifier"):
        assert mine[key] == theirs[key], key


def test_metadata_is_written_last_and_atomically(tmp_path, rows, monkeypatch):
    seen = {}
    real = mcap_bag.write_text_atomic

    def spy(path, text, force=False):
        mcap = path.parent / f"{path.parent.name}.mcap"
        seen["mcap_closed"] = mcap.read_bytes().endswith(b"\x89MCAP0\r\n")
        seen["metadata_before"] = path.exists()
        real(path, text, force=force)

    monkeypatch.setattr(mcap_bag, "write_text_atomic", spy)
    bag = BagWriter(tmp_path / "bag", max_buffer_bytes=5_000)
    cid = bag.add_topic(rows[0][0], rows[0][1], [_qos(10)])
    for _topic, _type, t, raw in rows[:200]:
        bag.write(cid, t, raw)
    assert bag.flush_count > 0 and (tmp_path / "bag" / "bag.mcap").stat().st_size > 5_000
    assert not (tmp_path / "bag" / "metadata.yaml").exists(), "a bag being written must not look complete"
    bag.close()
    assert seen == {"mcap_closed": True, "metadata_before": False}
    assert sorted(p.name for p in (tmp_path / "bag").iterdir()) == ["bag.mcap", "metadata.yaml"]


def test_buffer_is_flushed_by_age(tmp_path, rows, monkeypatch):
    clock = [100.0]
    monkeypatch.setattr(mcap_bag.time, "monotonic", lambda: clock[0])
    bag = BagWriter(tmp_path / "bag", max_buffer_bytes=1 << 30, max_buffer_age_s=0.5)
    cid = bag.add_topic(rows[0][0], rows[0][1], [])
    bag.write(cid, 1, rows[0][3])
    clock[0] += 0.4
    bag.write(cid, 2, rows[0][3])
    assert bag.buffered == 2 and bag.flush_count == 0
    clock[0] += 0.2  # the oldest buffered message is now 0.6 s old
    bag.write(cid, 3, rows[0][3])
    assert bag.buffered == 0 and bag.flush_count == 1
    bag.close()


@pytest.mark.parametrize("existing", ["dir", "file"])
def test_an_existing_path_is_refused_and_left_alone(tmp_path, existing):
    path = tmp_path / "bag"
    if existing == "dir":
        path.mkdir()
        (path / "notes.txt").write_text("keep")
    else:
        path.write_text("keep")
    with pytest.raises(ConfigError, match=str(path)):
        BagWriter(path)
    assert (path / "notes.txt" if existing == "dir" else path).read_text() == "keep"


def test_bad_calls_give_project_errors(tmp_path, rows):
    bag = BagWriter(tmp_path / "bag")
    with pytest.raises(ConfigError, match="no_such_pkg/msg/X"):
        bag.add_topic("/x", "no_such_pkg/msg/X", [])
    with pytest.raises(ConfigError, match="depth"):
        bag.add_topic("/y", rows[0][1], [{k: v for k, v in _qos(1).items() if k != "depth"}])
    cid = bag.add_topic("/z", rows[0][1], [])
    with pytest.raises(ConfigError, match="already registered"):
        bag.add_topic("/z", rows[0][1], [])
    with pytest.raises(ConfigError, match="channel id 99"):
        bag.write(99, 0, b"")
    with pytest.raises(ConfigError, match="-5"):
        bag.write(cid, -5, rows[0][3])
    bag.close()
    with pytest.raises(ConfigError, match="closed"):
        bag.add_topic("/w", rows[0][1], [])


def test_the_data_section_crc_catches_a_flip_outside_the_chunks(tmp_path, rows):
    from mcap.stream_reader import CRCValidationError, StreamReader

    _write(tmp_path / "bag", rows[:400], max_buffer_bytes=10_000)
    path = tmp_path / "bag" / "bag.mcap"
    buf = bytearray(path.read_bytes())
    pos, index_at, data_end_crc, data_end_at = 8, None, None, None
    while pos < len(buf) - 8:
        op, length = struct.unpack_from("<BQ", buf, pos)
        if op == 0x07 and index_at is None:  # a MessageIndex record: not covered by any chunk CRC
            index_at = pos + 9 + length - 1
        if op == 0x0F:  # DataEnd
            (data_end_crc,) = struct.unpack_from("<I", buf, pos + 9)
            data_end_at = pos
            break
        pos += 9 + length
    assert index_at is not None and data_end_crc == zlib.crc32(bytes(buf[:data_end_at])) != 0
    buf[index_at] ^= 0x01
    with open(path, "wb") as fh:
        fh.write(bytes(buf))
    with open(path, "rb") as fh, pytest.raises(CRCValidationError, match="DataEnd"):
        list(StreamReader(fh, validate_crcs=True).records)
