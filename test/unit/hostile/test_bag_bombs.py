"""A chunk whose compressed data expands far beyond the size its header states is refused once the
stated size is passed, not after the whole expansion is in memory (lz4 and zstd, on the integrity
check every reader runs first and on ``bag recover``); a stated size beyond what the reader takes is
refused before anything is allocated for it.

Memory is measured with tracemalloc (the decompressors return Python bytes, which it traces): the
bombs expand to 64 MiB, the bound allowed is a few decompression steps of 1 MiB."""

from __future__ import annotations

import struct
import tracemalloc

import pytest

from baja_control.errors import FileFormatError
from baja_sim.bag.integrity import check_bag
from baja_sim.bag.mcap_scan import MAX_CHUNK_BYTES
from baja_sim.bag.recover import recover

from ._mcap_build import chunk, inner_records, mcap_file, write_bag

EXPANDS_TO = 64 << 20  # bytes the bomb's data decompresses to
STATED = 100  # bytes its chunk header states
PEAK_LIMIT = 16 << 20  # bytes: a few 1 MiB steps and the file, far below the expansion


def _peak(fn) -> tuple[object, int]:
    tracemalloc.start()
    try:
        try:
            out: object = fn()
        except Exception as exc:  # the refusal is the result under test
            out = exc
        return out, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.fixture(params=["lz4", "zstd"])
def bomb(request, tmp_path):
    raw = inner_records() + b"\0" * EXPANDS_TO
    return write_bag(tmp_path / "bomb", mcap_file([chunk(raw, request.param, stated_size=STATED)])), tmp_path


def test_the_integrity_check_stops_at_the_stated_size(bomb):
    bag, _tmp = bomb
    err, peak = _peak(lambda: check_bag(bag))
    assert peak < PEAK_LIMIT, f"{peak / 2**20:.1f} MiB traced for a chunk stating {STATED} bytes"
    assert isinstance(err, FileFormatError), err
    msg = str(err)
    assert "\n" not in msg and f"more than the {STATED} bytes its header states" in msg and "bomb.mcap" in msg


def test_recover_stops_at_the_stated_size(bomb):
    bag, tmp = bomb
    err, peak = _peak(lambda: recover(bag, tmp / "recovered"))
    assert peak < PEAK_LIMIT, f"{peak / 2**20:.1f} MiB traced for a chunk stating {STATED} bytes"
    assert isinstance(err, FileFormatError) and "nothing to recover" in str(err), err
    assert f"more than the {STATED} bytes" in str(err)
    assert not (tmp / "recovered").exists()


@pytest.mark.parametrize("compression", ["lz4", "zstd"])
def test_a_stated_size_beyond_the_limit_is_refused_unread(tmp_path, compression):
    raw = inner_records()
    bag = write_bag(tmp_path / "big", mcap_file([chunk(raw, compression, stated_size=MAX_CHUNK_BYTES + 1)]))
    with pytest.raises(FileFormatError, match=f"states {MAX_CHUNK_BYTES + 1} bytes decompressed, more than"):
        check_bag(bag)


@pytest.mark.parametrize("compression", ["lz4", "zstd"])
def test_honest_compressed_chunks_are_read_whole(tmp_path, compression):
    """The bounded decompression gives back every byte of honest chunks, over many steps too (3 MiB)."""
    big = inner_records(3) + struct.pack("<BQ", 0x05, 22 + 3 * 2**20) + struct.pack("<HIQQ", 1, 9, 1500, 1500)
    big += b"\x07" * (3 * 2**20)
    bag = write_bag(tmp_path / "ok", mcap_file([chunk(inner_records(), compression), chunk(big, compression)]))
    check_bag(bag)
    report = recover(bag, tmp_path / "recovered")
    assert report["messages"] == 3 + 4 and not report["bad_chunks"], report


@pytest.mark.parametrize("compression", ["lz4", "zstd"])
def test_a_chunk_shorter_than_stated_is_damage(tmp_path, compression):
    raw = inner_records()
    bag = write_bag(tmp_path / "short", mcap_file([chunk(raw, compression, stated_size=len(raw) + 1)]))
    with pytest.raises(FileFormatError, match=rf"offset \d+: .*{len(raw) + 1}"):
        check_bag(bag)
