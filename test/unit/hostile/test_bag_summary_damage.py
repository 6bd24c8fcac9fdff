"""A bit flipped in an MCAP file's summary section (schemas, channels, chunk index, statistics,
summary offsets, footer) is damage: the integrity check every reader runs first refuses the bag with
one line naming the file and both CRCs, the validation replay exits 2, and ``bag recover`` rebuilds
the bag from its intact chunks (the recovery the message names)."""

from __future__ import annotations

import shutil

import pytest

from baja_control.errors import BajaError, DataError
from baja_sim.bag.integrity import check_bag
from baja_sim.bag.recover import recover
from baja_sim.cli.main import main

from ._bag_hostile import SAMPLE_BAG
from ._mcap_build import summary_span

MCAP = next(SAMPLE_BAG.glob("*.mcap"))
DATA = MCAP.read_bytes()
SUMMARY_START, FOOTER = summary_span(DATA)
# 25 single-bit flips spread evenly over the summary section and the footer's summary fields
# (summary start, summary offset start, summary CRC): every byte the summary CRC protects or names
POSITIONS = [SUMMARY_START + k * (FOOTER + 9 + 20 - SUMMARY_START) // 25 for k in range(25)]


def _flipped(tmp_path, pos: int, bit: int = 0):
    bag = tmp_path / "bag"
    shutil.copytree(SAMPLE_BAG, bag)
    data = bytearray(DATA)
    data[pos] ^= 1 << bit
    (bag / MCAP.name).write_bytes(bytes(data))
    return bag


def test_the_sample_has_a_summary_crc():
    import struct

    assert SUMMARY_START > 8 and struct.unpack_from("<I", DATA, FOOTER + 9 + 16)[0] != 0


@pytest.mark.parametrize("k", range(len(POSITIONS)))
def test_a_flip_in_the_summary_is_refused(tmp_path, k):
    bag = _flipped(tmp_path, POSITIONS[k], k % 8)
    with pytest.raises(BajaError) as err:
        check_bag(bag)
    msg = str(err.value)
    assert "\n" not in msg and MCAP.name in msg and str(bag) in msg, msg
    assert "baja bag recover" in msg  # the recovery path is named


def test_a_summary_crc_mismatch_names_both_crcs(tmp_path):
    bag = _flipped(tmp_path, SUMMARY_START + 20)  # inside the first summary record
    with pytest.raises(
        DataError, match=r"summary section CRC mismatch \(stored 0x[0-9a-f]{8}, computed 0x[0-9a-f]{8}\)"
    ):
        check_bag(bag)


def test_a_destroyed_footer_record_is_refused(tmp_path):
    bag = _flipped(tmp_path, FOOTER, 3)  # the footer's opcode: the closing magic stays
    with pytest.raises(BajaError, match="not preceded by a footer record"):
        check_bag(bag)


def test_replay_validate_exits_2(tmp_path, capsys):
    bag = _flipped(tmp_path, SUMMARY_START + 20)
    assert main(["replay", str(bag), "--mode", "validate"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "summary section CRC mismatch" in err, err


def test_recover_rebuilds_the_summary_from_the_chunks(tmp_path):
    bag = _flipped(tmp_path, SUMMARY_START + 20)
    report = recover(bag, tmp_path / "recovered")
    assert report["summary_ok"] is False and "CRC mismatch" in report["summary_damage"]
    intact = recover(SAMPLE_BAG, tmp_path / "from_intact")
    assert report["messages"] == intact["messages"] > 0 and report["topics"] == intact["topics"]
    check_bag(tmp_path / "recovered")  # the rebuilt summary passes
