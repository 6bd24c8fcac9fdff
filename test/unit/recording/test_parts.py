"""Each recorder start its own bag: the configured path when free, else its next part when a
recorder bag is there; anything else there is refused and left untouched; bag rotation sees
every part as a recorder bag."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from baja_control.deploy.rotate import Entry, classify_bag, rotate_bags
from baja_control.errors import ConfigError
from baja_control.recording.mcap_bag import BagWriter
from baja_control.recording.parts import bag_for_this_start, not_a_recorder_bag
from baja_control.recording.report import RecorderAccount, write_report


def _record(path: Path, report: bool = True) -> Path:
    with BagWriter(path) as bag:
        bag.add_topic("/clock", "rosgraph_msgs/msg/Clock", [])
    if report:
        write_report(path, RecorderAccount())
    return path


def test_a_free_path_is_used_as_it_is(tmp_path) -> None:
    assert bag_for_this_start(tmp_path / "run") == tmp_path / "run"


def test_each_start_after_a_recorder_bag_takes_the_next_free_part(tmp_path) -> None:
    base = tmp_path / "run"
    made = [_record(bag_for_this_start(base)) for _ in range(3)]
    assert made == [base, tmp_path / "run.1", tmp_path / "run.2"]
    for part in made:
        assert not_a_recorder_bag(part) is None
        assert (part / f"{part.name}.mcap").is_file()
    # a killed recording (no metadata, no report) is a recorder bag too
    (base / "metadata.yaml").unlink()
    (base / "recorder_report.yaml").unlink()
    assert bag_for_this_start(base) == tmp_path / "run.3"


def test_rotation_sees_every_part_as_a_recorder_bag(tmp_path) -> None:
    base = tmp_path / "bags" / "run"
    parts = [_record(bag_for_this_start(base), report=False) for _ in range(3)]
    root = os.open(base.parent, os.O_RDONLY | os.O_DIRECTORY)
    try:
        for p in parts:  # rotation sees each part as a recorder bag
            assert isinstance(classify_bag(p.name, root, now=time.time() + 3600.0), Entry)
    finally:
        os.close(root)
    out = rotate_bags(tmp_path / "bags", max_bytes=10**9, max_count=1, now=time.time() + 3600.0)
    assert out.kept_foreign == [] and len(out.removed) == 2 and parts[-1].exists()


@pytest.mark.parametrize(
    "make, why",
    [
        (lambda p: p.write_text("notes"), "not a directory"),
        (lambda p: p.mkdir(), "no MCAP file"),
        (lambda p: (p.mkdir(), (p / f"{p.name}.mcap").write_bytes(b"\x89MCAP0\r\n" + bytes(40))), "no MCAP file"),
        (lambda p: (_record(p), (p / "notes.txt").write_text("mine")), "notes.txt"),
    ],
    ids=["file", "empty_dir", "foreign_mcap", "foreign_file"],
)
def test_anything_else_at_the_path_is_refused_and_left_alone(tmp_path, make, why) -> None:
    base = tmp_path / "run"
    make(base)
    before = sorted((p.name, p.stat().st_size) for p in [base, *(base.iterdir() if base.is_dir() else [])])
    with pytest.raises(ConfigError, match=why) as err:
        bag_for_this_start(base)
    assert str(base) in str(err.value) and "\n" not in str(err.value)
    after = sorted((p.name, p.stat().st_size) for p in [base, *(base.iterdir() if base.is_dir() else [])])
    assert after == before and not (tmp_path / "run.1").exists()


def test_a_symlink_to_a_recorder_bag_is_refused(tmp_path) -> None:
    real = _record(tmp_path / "real")
    (tmp_path / "run").symlink_to(real)
    with pytest.raises(ConfigError, match="not a directory"):
        bag_for_this_start(tmp_path / "run")


def test_another_writers_mcap_is_refused(tmp_path) -> None:
    from mcap.writer import Writer

    base = tmp_path / "run"
    base.mkdir()
    with open(base / "run.mcap", "wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2", library="someone-else")
        w.finish()
    with pytest.raises(ConfigError, match="someone-else"):
        bag_for_this_start(base)
