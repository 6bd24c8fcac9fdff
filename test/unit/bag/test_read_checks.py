"""The bag reader (rosbags, after the integrity check): damage is an error naming the offset, a
chunk CRC is checked, counts that differ from metadata.yaml are refused, a SQLite3 bag label
goes to rosbags' own storage plugin."""

from __future__ import annotations

import shutil
import struct
import zlib

import pytest

from baja_control.errors import BajaError, DataError, FileFormatError
from baja_sim.bag.measured import load_measured, read_raw

MAGIC = b"\x89MCAP0\r\n"


def _copy(tmp_path, sample_bag):
    bag = tmp_path / "copy"
    shutil.copytree(sample_bag, bag)
    return bag, next(bag.glob("*.mcap"))


def test_truncated_files_and_damaged_ones_are_refused(tmp_path, sample_bag):
    bag, mcap = _copy(tmp_path, sample_bag)
    data = mcap.read_bytes()
    assert data[:8] == MAGIC
    mcap.write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError):
        load_measured(bag)
    damaged = bytearray(data)
    damaged[-200:] = b"\0" * 200
    mcap.write_bytes(bytes(damaged))
    with pytest.raises(FileFormatError, match="offset"):  # where: the integrity check before reading
        load_measured(bag)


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
    assert len(load_measured(bag)) == 601  # a correct CRC is accepted
    data[records + 5000] ^= 0x01
    mcap.write_bytes(bytes(data))
    with pytest.raises(DataError, match=f"chunk at offset {pos}: CRC mismatch"):
        load_measured(bag)


def test_counts_that_differ_from_metadata_are_refused(tmp_path, sample_bag):
    bag, _ = _copy(tmp_path, sample_bag)
    meta = bag / "metadata.yaml"
    text = meta.read_text()
    assert "message_count: 601" in text
    meta.write_text(text.replace("message_count: 601", "message_count: 602", 1))
    with pytest.raises(FileFormatError, match="metadata lists"):
        load_measured(bag)


def test_a_bag_labelled_sqlite3_is_read_as_sqlite3(tmp_path, sample_bag):
    bag, _ = _copy(tmp_path, sample_bag)
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text().replace("storage_identifier: mcap", "storage_identifier: sqlite3"))
    with pytest.raises(BajaError):  # an MCAP file is no SQLite3 database: one line, no traceback
        read_raw(bag, ["/imu/data"])
