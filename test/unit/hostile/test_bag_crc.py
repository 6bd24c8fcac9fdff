"""Chunk CRCs: written by the importer, checked on every read path; a mismatch is a one-line DataError."""

from __future__ import annotations

import shutil
import struct
import zlib

import pytest
from mcap.records import Chunk, DataEnd
from mcap.stream_reader import StreamReader

from baja_control.errors import DataError
from baja_sim.bag.importer import import_csv
from baja_sim.bag.measured import load_measured
from baja_sim.bag.reader import read_messages
from baja_sim.cli.main import main

from ._bag_hostile import SAMPLE_BAG, SAMPLE_CSV, SEED_MAP


def test_the_importer_writes_chunk_and_data_crcs(tmp_path):
    import_csv(SAMPLE_CSV, SEED_MAP, tmp_path / "bag")
    with open(next((tmp_path / "bag").glob("*.mcap")), "rb") as fh:
        records = list(StreamReader(fh, emit_chunks=True).records)
    chunks = [r for r in records if isinstance(r, Chunk)]
    assert chunks and all(c.uncompressed_crc != 0 for c in chunks)
    assert next(r for r in records if isinstance(r, DataEnd)).data_section_crc != 0


def _first_chunk(data: bytearray) -> tuple[int, int, int]:
    """(record offset, start, size) of the first chunk's records; gives it a CRC when it has none."""
    pos = 8
    while data[pos] != 0x06:
        pos += 9 + struct.unpack_from("<Q", data, pos + 1)[0]
    body = pos + 9
    (n,) = struct.unpack_from("<I", data, body + 28)
    (size,) = struct.unpack_from("<Q", data, body + 32 + n)
    start = body + 40 + n
    assert n == 0  # uncompressed
    if struct.unpack_from("<I", data, body + 24)[0] == 0:
        struct.pack_into("<I", data, body + 24, zlib.crc32(bytes(data[start : start + size])))
    return pos, start, size


@pytest.fixture
def flipped(tmp_path):
    bag = tmp_path / "flipped"
    shutil.copytree(SAMPLE_BAG, bag)
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    offset, start, size = _first_chunk(data)
    data[start + size // 2] ^= 0x04  # one bit of a message's payload
    mcap.write_bytes(bytes(data))
    return bag, offset


@pytest.mark.parametrize(
    "read", [lambda b: load_measured(b), lambda b: list(read_messages(b)), lambda b: load_measured(b, fast=False)]
)
def test_a_flipped_bit_is_a_one_line_data_error(flipped, read):
    bag, offset = flipped
    with pytest.raises(DataError) as err:
        read(bag)
    msg = str(err.value)
    assert "\n" not in msg and "CRC" in msg and str(bag) in msg and f"offset {offset}" in msg
    assert "/sensors/" in msg or "/imu/data" in msg or "/gyro/data" in msg  # the chunk's topics


def test_replay_validate_refuses_a_flipped_bit(flipped, capsys):
    bag, offset = flipped
    assert main(["replay", str(bag), "--mode", "validate"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "CRC" in err and f"offset {offset}" in err
