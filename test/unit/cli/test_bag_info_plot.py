"""``baja bag info`` and ``baja bag plot`` on the shipped sample bag, a recorded one and damaged ones."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
import yaml

from baja_control.errors import ConfigError, FileFormatError
from baja_sim.bag.info import bag_info
from baja_sim.bag.plot import field_units, plot_bag, unit_of
from baja_sim.cli.main import main

SAMPLE = Path(__file__).resolve().parents[3] / "bags" / "samples" / "synthetic_bump"


@pytest.fixture
def bag(tmp_path):
    out = tmp_path / "bag"
    shutil.copytree(SAMPLE, out)
    return out


def test_info_holds_what_the_metadata_says(bag):
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    info = bag_info(bag)
    span = meta["duration"]["nanoseconds"] / 1e9
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
    assert info.messages == meta["message_count"] == sum(counts.values())
    assert {t.name: t.messages for t in info.topics} == counts
    for t in info.topics:
        assert t.rate_hz == pytest.approx((counts[t.name] - 1) / span)
    assert dict(info.files) == {p.name: p.stat().st_size for p in bag.iterdir() if p.is_file()}
    assert info.integrity == "ok" and info.recorder is None


def test_info_reads_the_recorders_account(bag):
    report = {
        "recorder_report": {
            "version": 1,
            "bag": str(bag),
            "complete": False,
            "incomplete_reason": "disk full (ENOSPC) writing x.mcap",
            "write_errors": 1,
            "messages_total": 2900,
            "lost_total": 7,
            "lost_clock": 0,
            "flushes": 3,
            "max_queue_length": 4,
            "topics": {},
        }
    }
    (bag / "recorder_report.yaml").write_text(yaml.safe_dump(report))
    rec = bag_info(bag).recorder
    assert rec is not None and not rec.complete and rec.lost_total == 7 and rec.messages_total == 2900
    assert "ENOSPC" in (rec.incomplete_reason or "")


def test_a_damaged_index_is_described_with_the_integrity_line_and_exit_1(bag, capsys):
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    # the footer (before the 8-byte magic): opcode, length, summary_start u64, summary_offset_start
    # u64, summary_crc u32; a bit flipped inside the summary section breaks its CRC
    summary_start = int.from_bytes(data[-8 - 20 : -8 - 12], "little")
    assert 0 < summary_start < len(data) - 40
    data[summary_start + 10] ^= 0x10
    mcap.write_bytes(bytes(data))
    assert main(["bag", "info", str(bag)]) == 1
    out = capsys.readouterr().out
    assert "integrity  " in out and "CRC" in out and "baja bag recover" in out
    assert main(["bag", "info", str(bag), "--json"]) == 1
    assert "CRC" in json.loads(capsys.readouterr().out)["integrity"]


def test_a_truncated_file_is_one_line_pointing_at_recover(bag, capsys):
    mcap = next(bag.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[:-300])
    with pytest.raises(FileFormatError, match="baja bag recover"):
        bag_info(bag)
    assert main(["bag", "info", str(bag)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_units_come_from_the_definitions_comment_else_the_si_suffix():
    text = "# Commanded current [A], 0 <= current_a <= max.\nfloat64[4] current_a\nfloat64 stroke_m\nuint8 X=1\n"
    units = field_units(text)
    assert units == {"current_a": "A"}
    assert unit_of("stroke_m", units) == "m"
    assert unit_of("angular_velocity.x", {}) == "rad/s"
    assert unit_of("mystery", {}) == "unit not stated"


def test_plot_writes_one_figure_per_topic_and_only_over_its_own(bag, tmp_path):
    out = tmp_path / "figs"
    files = plot_bag(bag, out)
    names = sorted(Path(f).name for f in files)
    assert names == sorted(t.name.strip("/").replace("/", "_") + ".png" for t in bag_info(bag).topics)
    assert all(Path(f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for f in files)
    assert plot_bag(bag, out, ["/imu/data"]) == [str(out / "imu_data.png")]  # its own figure: replaced
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "imu_data.png").write_text("a user's figure")
    with pytest.raises(ConfigError, match="was not written by"):
        plot_bag(bag, mine, ["/imu/data"])
    assert (mine / "imu_data.png").read_text() == "a user's figure"
    assert not list(mine.glob(".*.tmp"))


def test_plot_names_an_unknown_topic_and_the_ones_there(bag, tmp_path, capsys):
    assert main(["bag", "plot", str(bag), "--out", str(tmp_path / "f"), "--topic", "/nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "/nope" in err[0] and "/imu/data" in err[0]
