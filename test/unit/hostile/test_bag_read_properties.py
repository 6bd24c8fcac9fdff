"""Property: random bytes, truncations and bit flips of a small valid bag give a result or one of the
project's errors (never another exception) from the readers and from ``bag recover``."""

from __future__ import annotations

import shutil
import struct
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baja_control.errors import BajaError
from baja_sim.bag.measured import load_measured
from baja_sim.bag.reader import read_messages
from baja_sim.bag.recover import recover

from ._bag_hostile import SAMPLE_BAG

MCAP = next(SAMPLE_BAG.glob("*.mcap")).read_bytes()


def _without_crcs(data: bytes) -> bytes:
    """The same file with its chunk and data-section CRCs set to 0 ('not computed'), as older writers left them."""
    out, pos = bytearray(data), 8
    while pos + 9 <= len(out):
        op, length = struct.unpack_from("<BQ", out, pos)
        if op == 0x06:
            struct.pack_into("<I", out, pos + 9 + 24, 0)
        elif op == 0x0F:
            struct.pack_into("<I", out, pos + 9, 0)
            break
        pos += 9 + length
    return bytes(out)


MCAP_NO_CRC = _without_crcs(MCAP)
META = (SAMPLE_BAG / "metadata.yaml").read_text()
SETTINGS = settings(max_examples=25, deadline=20000, suppress_health_check=[HealthCheck.too_slow])


def _all_readers(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "bag"
        bag.mkdir()
        (bag / "synthetic_bump.mcap").write_bytes(data)
        (bag / "metadata.yaml").write_text(META)
        for read in (load_measured, lambda b: sum(1 for _ in read_messages(b)), lambda b: recover(b, Path(d) / "rec")):
            try:
                read(bag)
            except BajaError as exc:
                assert "\n" not in str(exc), str(exc)[:400]
            shutil.rmtree(Path(d) / "rec", ignore_errors=True)


@SETTINGS
@given(st.binary(max_size=4000))
def test_random_bytes(data):
    _all_readers(b"\x89MCAP0\r\n" + data)


@SETTINGS
@given(st.integers(0, len(MCAP)))
def test_truncations(cut):
    _all_readers(MCAP[:cut])


@SETTINGS
@given(st.lists(st.tuples(st.integers(0, len(MCAP) - 1), st.integers(0, 7)), min_size=1, max_size=10), st.booleans())
def test_bit_flips(flips, crcs):
    data = bytearray(MCAP if crcs else MCAP_NO_CRC)
    for pos, bit in flips:
        data[pos] ^= 1 << bit
    _all_readers(bytes(data))
