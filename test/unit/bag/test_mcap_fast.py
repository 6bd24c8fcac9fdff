"""The fast MCAP reader reads what rosbags reads, and gives up (None) on anything else."""

from __future__ import annotations

import shutil
import struct
import zlib

import pytest

from baja_control.errors import DataError, FileFormatError
from baja_sim.bag.mcap_fast import MAGIC, open_fast
from baja_sim.bag.measured import load_measured, read_raw
from baja_sim.bag.reader import open_reader

from .bagtools import rewrite


def _rosbags_view(bag):
    reader = open_reader(bag)
    try:
        conns = [(c.topic, c.msgtype, c.msgcount) for c in reader.connections]
    finally:
        reader.close()
    return conns, read_raw(bag, [c[0] for c in conns])


def test_sample_reads_as_rosbags_reads_it(sample_bag):
    fast = open_fast(sample_bag)
    assert fast is not None
    conns, rows = _rosbags_view(sample_bag)
    assert [(c.topic, c.msgtype, c.msgcount) for c in fast.connections] == conns
    assert fast.rows([c[0] for c in conns]) == rows
    some = ["/imu/data", "/sensors/extra"]
    assert fast.rows(some) == read_raw(sample_bag, some)


def test_a_rewritten_bag_reads_as_rosbags_reads_it(tmp_path, sample_bag):
    # rosbags' own writer: other chunking than the sample, messages of a topic dropped
    bag = rewrite(sample_bag, tmp_path / "b", lambda rows: [r for r in rows if r[0] != "/gyro/data" or r[2] % 3])
    fast = open_fast(bag)
    assert fast is not None
    conns, rows = _rosbags_view(bag)
    assert [(c.topic, c.msgtype, c.msgcount) for c in fast.connections] == conns
    assert fast.rows([c[0] for c in conns]) == rows


def _copy(tmp_path, sample_bag):
    bag = tmp_path / "copy"
    shutil.copytree(sample_bag, bag)
    return bag, next(bag.glob("*.mcap"))


def test_truncated_files_are_left_to_rosbags_damaged_ones_refused(tmp_path, sample_bag):
    bag, mcap = _copy(tmp_path, sample_bag)
    data = mcap.read_bytes()
    assert data[:8] == MAGIC
    mcap.write_bytes(data[: len(data) // 2])
    assert open_fast(bag) is None
    with pytest.raises(FileFormatError):
        load_measured(bag)  # rosbags' path still reports it
    damaged = bytearray(data)
    damaged[-200:] = b"\0" * 200
    mcap.write_bytes(bytes(damaged))
    with pytest.raises(FileFormatError, match="offset"):  # damage is an error, not a fallback
        open_fast(bag)


def test_a_chunk_crc_is_checked(tmp_path, sample_bag):
    bag, mcap = _copy(tmp_path, sample_bag)
    data = bytearray(mcap.read_bytes())
    pos = 8  # the first chunk record (uncompressed in the sample; its CRC is (re)computed here)
    while data[pos] != 0x06:
        pos += 9 + struct.unpack_from("<Q", data, pos + 1)[0]
    body = pos + 9
    (clen_str,) = struct.unpack_from("<I", data, body + 28)
    assert clen_str == 0  # no compression
    (size,) = struct.unpack_from("<Q", data, body + 32)
    records = body + 40
    struct.pack_into("<I", data, body + 24, zlib.crc32(bytes(data[records : records + size])))
    mcap.write_bytes(bytes(data))
    assert open_fast(bag) is not None  # a correct CRC is accepted
    data[records + 5000] ^= 0x01
    mcap.write_bytes(bytes(data))
    with pytest.raises(DataError, match=f"chunk at offset {pos}: CRC mismatch"):
        open_fast(bag)


def test_counts_that_differ_from_metadata_are_left_to_rosbags(tmp_path, sample_bag):
    bag, _ = _copy(tmp_path, sample_bag)
    meta = bag / "metadata.yaml"
    text = meta.read_text()
    assert "message_count: 601" in text
    meta.write_text(text.replace("message_count: 601", "message_count: 602", 1))
    assert open_fast(bag) is None
    with pytest.raises(FileFormatError, match="metadata lists"):
        load_measured(bag)


def test_not_mcap_is_left_to_rosbags(tmp_path, sample_bag):
    bag, _ = _copy(tmp_path, sample_bag)
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text().replace("storage_identifier: mcap", "storage_identifier: sqlite3"))
    assert open_fast(bag) is None
