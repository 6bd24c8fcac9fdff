"""Rotation removes only what the recorder or ROS wrote, oldest first, down to the budget."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from mcap.writer import Writer

from baja_control.deploy.cli import main
from baja_control.deploy.rotate import RECORDER_LIBRARY, mcap_library, recorder_bag_problem, rotate_bags, rotate_logs
from baja_control.recording.mcap_bag import BagWriter

NOW = 1_000_000.0


def recorder_bag(path: Path, mtime: float, close: bool = True, payload: int = 1000) -> Path:
    bag = BagWriter(path)
    cid = bag.add_topic("/x", "std_msgs/msg/String", [])
    bag.write(cid, 1, b"\0\1\0\0" + b"a" * payload)
    if close:
        bag.close()
    else:  # a killed recording: no metadata.yaml, the MCAP header written
        bag.flush()
        bag._fh.close()  # the process dies here
    for p in [*path.rglob("*"), path]:
        os.utime(p, (mtime, mtime))
    return path


def foreign_mcap(path: Path, mtime: float) -> Path:
    path.mkdir()
    with (path / f"{path.name}.mcap").open("wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2", library="someone-else")
        w.finish()
    os.utime(path, (mtime, mtime))
    return path


def test_the_mcap_header_names_the_recorder(tmp_path: Path) -> None:
    bag = recorder_bag(tmp_path / "a", NOW)
    assert mcap_library(bag / "a.mcap") == RECORDER_LIBRARY
    assert recorder_bag_problem(bag) is None
    killed = recorder_bag(tmp_path / "k", NOW, close=False)
    assert not (killed / "metadata.yaml").exists() and recorder_bag_problem(killed) is None
    other = foreign_mcap(tmp_path / "o", NOW)
    assert "someone-else" in (recorder_bag_problem(other) or "")
    (bag / "notes.txt").write_text("mine")
    assert "notes.txt" in (recorder_bag_problem(bag) or "")
    (tmp_path / "plain").mkdir()
    assert recorder_bag_problem(tmp_path / "plain") == "no MCAP file plain.mcap"
    (tmp_path / "fake").mkdir()
    (tmp_path / "fake" / "fake.mcap").write_bytes(b"not an mcap file")
    assert recorder_bag_problem(tmp_path / "fake") is not None


def test_bags_go_oldest_first_down_to_the_count_budget(tmp_path: Path) -> None:
    bags = [recorder_bag(tmp_path / f"run_{i}", NOW - 10_000 + 100 * i) for i in range(5)]
    other = foreign_mcap(tmp_path / "zz_other", NOW - 20_000)  # older than all, not ours
    out = rotate_bags(tmp_path, max_bytes=10**12, max_count=2, now=NOW)
    assert out.removed == [str(b) for b in bags[:3]]
    assert [p.exists() for p in bags] == [False, False, False, True, True]
    assert other.exists() and any("zz_other" in k for k in out.kept_foreign)
    assert out.bag_count == 2


def test_bags_go_down_to_the_byte_budget_but_never_the_newest(tmp_path: Path) -> None:
    bags = [recorder_bag(tmp_path / f"run_{i}", NOW - 10_000 + 100 * i, payload=50_000) for i in range(3)]
    sizes = [sum(f.stat().st_size for f in b.rglob("*")) for b in bags]
    out = rotate_bags(tmp_path, max_bytes=sizes[2] + sizes[1], max_count=100, now=NOW)
    assert out.removed == [str(bags[0])] and out.bag_bytes == sizes[1] + sizes[2]
    out = rotate_bags(tmp_path, max_bytes=1, max_count=100, now=NOW)
    assert out.removed == [str(bags[1])] and bags[2].exists()  # the newest may be recording


def test_a_bag_changed_a_moment_ago_is_kept_and_dry_run_removes_nothing(tmp_path: Path) -> None:
    old = recorder_bag(tmp_path / "run_0", NOW - 10_000)
    recent = recorder_bag(tmp_path / "run_1", NOW - 5)
    recorder_bag(tmp_path / "run_2", NOW - 1)
    dry = rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW, dry_run=True)
    assert dry.removed == [str(old)] and old.exists()
    rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW)
    assert not old.exists() and recent.exists()


def test_logs_beyond_the_budget_or_age_are_removed(tmp_path: Path) -> None:
    files = []
    for i, age in enumerate((90 * 86400, 3000, 2000, 1000)):
        f = tmp_path / f"control_stack_{i}.log"
        f.write_bytes(b"x" * 100)
        os.utime(f, (NOW - age, NOW - age))
        files.append(f)
    launch = tmp_path / "2026-01-01-00-00-00-host-1"
    launch.mkdir()
    (launch / "launch.log").write_bytes(b"y" * 100)
    for p in (launch / "launch.log", launch):
        os.utime(p, (NOW - 500, NOW - 500))
    out = rotate_logs(tmp_path, max_bytes=250, max_age_s=30 * 86400, now=NOW)
    assert out.removed == [str(files[0]), str(files[1]), str(files[2])]
    assert files[3].exists() and launch.exists() and out.log_bytes == 200


def test_the_rotate_command_reads_the_budgets(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    state = tmp_path / "state"
    for i in range(3):
        recorder_bag(state / "bags" / f"run_{i}", 1000.0 + i)
    cfg = tmp_path / "deploy.yaml"
    cfg.write_text(f"state_dir: {state}\nlog_dir: {tmp_path / 'log'}\nbag_budget_count: 1\n")
    assert main(["rotate", "--config", str(cfg), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("would remove") == 2 and len(list((state / "bags").iterdir())) == 3
    assert main(["rotate", "--config", str(cfg)]) == 0
    assert [p.name for p in (state / "bags").iterdir()] == ["run_2"]
