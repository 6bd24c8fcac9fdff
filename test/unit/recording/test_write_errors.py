"""A bag write that fails (a full disk: ENOSPC, faked by a file whose write raises) ends the
bag cleanly: one error naming the .mcap file and the errno, nothing more written, no
metadata.yaml (an incomplete bag), the chunks written before the error read back byte for
byte, and the recorder's report says incomplete and why."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest

from baja_control.recording import mcap_bag
from baja_control.recording.mcap_bag import BagWriteError, BagWriter
from baja_control.recording.report import RecorderAccount, TopicAccount, write_report

SAMPLE = Path(__file__).resolve().parents[3] / "bags" / "samples" / "synthetic_bump"


def _qos(depth: int) -> dict:
    forever = {"sec": 9223372036, "nsec": 854775807}
    return {
        "history": "keep_last",
        "depth": depth,
        "reliability": "reliable",
        "durability": "volatile",
        "deadline": forever,
        "lifespan": forever,
        "liveliness": "automatic",
        "liveliness_lease_duration": forever,
        "avoid_ros_namespace_conventions": False,
    }


def _sample_rows() -> list[tuple[str, str, int, bytes]]:
    from rosbags.rosbag2 import Reader

    with Reader(SAMPLE) as reader:
        return [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]


class FullDisk:
    """A binary file whose writes raise OSError(ENOSPC) once ``full`` is set (nothing of them written)."""

    def __init__(self, path: Path, mode: str) -> None:
        self._fh = open(path, mode)  # closed through close() (passed on)
        self.full = False
        self.refused = 0

    def write(self, data: bytes) -> int:
        if self.full:
            self.refused += 1
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return self._fh.write(data)

    def __getattr__(self, name: str):
        return getattr(self._fh, name)


@pytest.fixture(scope="module")
def rows():
    return _sample_rows()


@pytest.fixture
def disk(monkeypatch):
    files: list[FullDisk] = []

    def fake_open(path, mode="r", *args, **kwargs):
        f = FullDisk(Path(path), mode)
        files.append(f)
        return f

    monkeypatch.setattr(mcap_bag, "open", fake_open, raising=False)
    return files


def _stream_messages(path: Path) -> list[tuple[int, int, bytes]]:
    """(channel id, log time, data) of every message an MCAP stream reader finds before the file ends."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Message
    from mcap.stream_reader import StreamReader

    out = []
    with open(path, "rb") as fh:
        try:
            for rec in StreamReader(fh, skip_magic=False, validate_crcs=True).records:
                if isinstance(rec, Message):
                    out.append((rec.channel_id, rec.log_time, bytes(rec.data)))
        except EndOfFile:  # no footer: the file ends after the last whole chunk
            pass
    return out


def test_a_full_disk_ends_the_bag_with_one_error_and_keeps_what_was_written(tmp_path, rows, disk) -> None:
    bag = BagWriter(tmp_path / "bag", max_buffer_bytes=20_000, max_buffer_age_s=60.0)
    ids: dict[str, int] = {}
    sent: list[tuple[int, int, bytes]] = []
    error = None
    for topic, msgtype, t, raw in rows:
        if topic not in ids:
            ids[topic] = bag.add_topic(topic, msgtype, [_qos(100)])
        if bag.flush_count == 3:
            disk[0].full = True
        try:
            bag.write(ids[topic], t, raw)
        except BagWriteError as exc:
            error = exc
            break
        sent.append((ids[topic], t, raw))
    assert error is not None, "the full disk was never hit"
    text = str(error)
    assert str(bag.mcap_path) in text and "errno 28" in text and "ENOSPC" in text and "\n" not in text
    assert error.errno == errno.ENOSPC
    size = bag.mcap_path.stat().st_size
    refused = disk[0].refused
    # Nothing more is written: every later call gives the same error without touching the file.
    with pytest.raises(BagWriteError) as again:
        bag.write(ids[rows[0][0]], rows[0][2], rows[0][3])
    assert again.value is error
    with pytest.raises(BagWriteError):
        bag.close()
    assert bag.closed and disk[0].refused == refused and bag.mcap_path.stat().st_size == size
    assert not (tmp_path / "bag" / "metadata.yaml").exists()  # incomplete by definition
    # What the three chunks before the error hold reads back, CRCs checked; the failed one is not counted.
    back = _stream_messages(bag.mcap_path)
    written = sum(bag.message_counts().values())
    assert 0 < written < len(sent) + 1 and len(back) == written
    assert back == sent[:written]


def test_a_full_disk_at_close_leaves_an_incomplete_bag(tmp_path, rows, disk) -> None:
    bag = BagWriter(tmp_path / "bag", max_buffer_bytes=1 << 30, max_buffer_age_s=60.0)
    cid = bag.add_topic(rows[0][0], rows[0][1], [_qos(100)])
    for topic, _m, t, raw in rows:
        if topic == rows[0][0]:
            bag.write(cid, t, raw)
    disk[0].full = True
    with pytest.raises(BagWriteError, match="ENOSPC"):
        bag.close()
    assert bag.closed and not (tmp_path / "bag" / "metadata.yaml").exists()
    assert bag.message_counts() == {rows[0][0]: 0}


def test_the_report_of_a_failed_bag_says_incomplete_and_why(tmp_path) -> None:
    import yaml

    acc = RecorderAccount(topics={"/a": TopicAccount(kind="sensor", messages=3)})
    clean = yaml.safe_load(write_report(tmp_path, acc).read_text())["recorder_report"]
    assert clean["complete"] is True and clean["incomplete_reason"] is None and clean["write_errors"] == 0
    acc.write_errors, acc.write_error = 1, "bag file '/x/bag.mcap': write failed: errno 28 ENOSPC (No space left)"
    failed = yaml.safe_load(write_report(tmp_path, acc).read_text())["recorder_report"]
    assert failed["complete"] is False and failed["write_errors"] == 1
    assert failed["incomplete_reason"] == acc.write_error


def test_a_full_disk_at_the_start_is_one_error_and_leaves_nothing_behind(tmp_path, monkeypatch) -> None:
    def no_space(path, mode="r", *args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(mcap_bag, "open", no_space, raising=False)
    with pytest.raises(BagWriteError, match="errno 28 ENOSPC") as err:
        BagWriter(tmp_path / "bag")
    assert "bag.mcap" in str(err.value) and err.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []


def test_the_reports_room_is_kept_from_the_start_and_the_report_written_into_it(tmp_path) -> None:
    import yaml

    from baja_control.recording.report import REPORT_RESERVE_BYTES, reserve_report

    reserve_report(tmp_path)
    tmp = tmp_path / ".recorder_report.yaml.tmp"
    assert tmp.stat().st_blocks * 512 >= REPORT_RESERVE_BYTES  # allocated, not a sparse file
    acc = RecorderAccount(topics={f"/t{i}": TopicAccount(kind="sensor", messages=i) for i in range(20)})
    acc.write_errors, acc.write_error = 1, "bag file 'x.mcap': write failed: errno 28 ENOSPC (No space left on device)"
    path = write_report(tmp_path, acc)
    assert not tmp.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["recorder_report.yaml"]
    body = yaml.safe_load(path.read_text())["recorder_report"]
    assert body["complete"] is False and body["topics"]["/t19"]["messages"] == 19
    assert path.stat().st_size < REPORT_RESERVE_BYTES and b"\0" not in path.read_bytes()  # no reserved tail
    assert body == acc.to_mapping(tmp_path)["recorder_report"]


def test_an_unused_bag_is_discarded_and_one_with_messages_is_not(tmp_path, rows) -> None:
    from baja_control.errors import ConfigError

    empty = BagWriter(tmp_path / "empty")
    empty.discard()
    assert list(tmp_path.iterdir()) == []
    used = BagWriter(tmp_path / "used")
    cid = used.add_topic(rows[0][0], rows[0][1], [_qos(100)])
    used.write(cid, rows[0][2], rows[0][3])
    with pytest.raises(ConfigError, match="holds messages"):
        used.discard()
    used.close()
    assert (tmp_path / "used" / "used.mcap").exists() and (tmp_path / "used" / "metadata.yaml").exists()
