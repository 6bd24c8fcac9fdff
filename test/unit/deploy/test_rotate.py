"""Rotation removes only what the recorder or the stack wrote, oldest first, down to the budget;
never the bag being written, never through a symlink; everything else is kept and reported.

The bags are written by the recorder's own writer and report (BagWriter, write_report), as the
recorder node writes them (test/ros/test_rotate_recorder.py does it with the node itself)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from mcap.writer import Writer

from baja_control.deploy.cli import main
from baja_control.deploy.rotate import RECORDER_LIBRARY, classify_bag, rotate_bags, rotate_logs
from baja_control.recording.mcap_bag import BagWriter
from baja_control.recording.parts import RECORDER_FILES, mcap_library
from baja_control.recording.report import REPORT_NAME, RecorderAccount, TopicAccount, write_report

NOW = 1_790_000_000.0  # [s] since the epoch (2026)
DAY = 86400.0


def age(path: Path, mtime: float) -> None:
    for p in [*path.rglob("*"), path] if path.is_dir() else [path]:
        os.utime(p, (mtime, mtime), follow_symlinks=False)


def recorder_bag(path: Path, mtime: float, close: bool = True, payload: int = 1000) -> Path:
    """A bag as the recorder node leaves it: BagWriter's .mcap and metadata.yaml, then its report."""
    bag = BagWriter(path)
    cid = bag.add_topic("/x", "std_msgs/msg/String", [])
    bag.write(cid, 1, b"\0\1\0\0" + b"a" * payload)
    if close:
        bag.close()
        write_report(path, RecorderAccount(topics={"/x": TopicAccount(kind="sensor", messages=1)}))
    else:  # a killed recording: no metadata.yaml, the MCAP header written
        bag.flush()
        bag._fh.close()  # the process dies here (the kernel drops the lock)
    age(path, mtime)
    return path


def foreign_mcap(path: Path, mtime: float) -> Path:
    path.mkdir()
    with (path / f"{path.name}.mcap").open("wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2", library="someone-else")
        w.finish()
    age(path, mtime)
    return path


def size(path: Path) -> int:
    return sum(f.lstat().st_size for f in path.rglob("*"))


def why(bag: Path) -> str:
    fd = os.open(bag.parent, os.O_RDONLY | os.O_DIRECTORY)
    try:
        entry = classify_bag(bag.name, fd, NOW)
    finally:
        os.close(fd)
    return entry if isinstance(entry, str) else ""


def test_what_the_recorder_writes_is_a_recorder_bag_and_nothing_else_is(tmp_path: Path) -> None:
    bag = recorder_bag(tmp_path / "a", NOW - DAY)
    assert sorted(p.name for p in bag.iterdir()) == ["a.mcap", "metadata.yaml", REPORT_NAME]
    assert set(RECORDER_FILES) >= {"metadata.yaml", REPORT_NAME}
    assert mcap_library(bag / "a.mcap") == RECORDER_LIBRARY and why(bag) == ""
    killed = recorder_bag(tmp_path / "k", NOW - DAY, close=False)
    assert not (killed / "metadata.yaml").exists() and why(killed) == ""
    (killed / ".metadata.yaml.tmp").write_text("half")  # died inside the atomic write
    assert why(killed) == ""
    assert "someone-else" in why(foreign_mcap(tmp_path / "o", NOW - DAY))
    (bag / "notes.txt").write_text("mine")
    assert "notes.txt" in why(bag)
    (tmp_path / "plain").mkdir()
    assert why(tmp_path / "plain") == "no MCAP file plain.mcap"
    (tmp_path / "fake").mkdir()
    (tmp_path / "fake" / "fake.mcap").write_bytes(b"not an mcap file")
    assert "not an MCAP file" in why(tmp_path / "fake")
    # a symlink is never a recorder file: not as the report, not as the bag itself
    other = recorder_bag(tmp_path / "b", NOW - DAY)
    (other / REPORT_NAME).unlink()
    (other / REPORT_NAME).symlink_to(tmp_path / "a" / "metadata.yaml")
    assert "not regular files" in why(other)
    (tmp_path / "c").symlink_to(tmp_path / "a", target_is_directory=True)
    assert "symlink" in why(tmp_path / "c")


def test_bags_go_oldest_first_down_to_the_count_budget(tmp_path: Path) -> None:
    bags = [recorder_bag(tmp_path / f"run_{i}", NOW - 10_000 + 100 * i) for i in range(5)]
    other = foreign_mcap(tmp_path / "zz_other", NOW - 20_000)  # older than all, not ours
    out = rotate_bags(tmp_path, max_bytes=10**12, max_count=2, now=NOW)
    assert out.removed == [str(b) for b in bags[:3]]
    assert [p.exists() for p in bags] == [False, False, False, True, True]
    assert other.exists() and any("zz_other" in k for k in out.kept_foreign)
    assert out.bag_count == 2 and not out.errors


def test_bags_go_down_to_the_byte_budget_but_never_the_newest(tmp_path: Path) -> None:
    bags = [recorder_bag(tmp_path / f"run_{i}", NOW - 10_000 + 100 * i, payload=50_000) for i in range(3)]
    sizes = [size(b) for b in bags]
    out = rotate_bags(tmp_path, max_bytes=sizes[2] + sizes[1], max_count=100, now=NOW)
    assert out.removed == [str(bags[0])] and out.bag_bytes == sizes[1] + sizes[2]
    out = rotate_bags(tmp_path, max_bytes=1, max_count=100, now=NOW)
    assert out.removed == [str(bags[1])] and bags[2].exists()
    assert out.kept_active == [f"{bags[2]}: the newest bag"] and out.bag_bytes == sizes[2]


def test_the_bag_being_recorded_is_kept_however_old_its_files_look(tmp_path: Path) -> None:
    # The writer's lock, not the file times: an open bag whose files look a day old.
    old = recorder_bag(tmp_path / "run_0", NOW - 3 * DAY)
    writer = BagWriter(tmp_path / "run_1")
    cid = writer.add_topic("/x", "std_msgs/msg/String", [])
    writer.write(cid, 1, b"\0\1\0\0abc")
    writer.flush()
    age(tmp_path / "run_1", NOW - 2 * DAY)
    recorder_bag(tmp_path / "run_2", NOW - DAY)  # newer, closed: the lock alone protects run_1
    try:
        out = rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW)
        assert out.removed == [str(old)]
        assert any(k.startswith(f"{tmp_path / 'run_1'}: ") and "locked" in k for k in out.kept_active)
        assert (tmp_path / "run_1" / "run_1.mcap").exists()
    finally:
        writer.close()
    age(tmp_path / "run_1", NOW - 2 * DAY)
    assert rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW).removed == [str(tmp_path / "run_1")]


def test_a_bag_changed_a_moment_ago_is_kept_and_dry_run_removes_nothing(tmp_path: Path) -> None:
    old = recorder_bag(tmp_path / "run_0", NOW - 10_000)
    recent = recorder_bag(tmp_path / "run_1", NOW - 5)  # e.g. its report written after the lock went
    recorder_bag(tmp_path / "run_2", NOW - 1)
    dry = rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW, dry_run=True)
    assert dry.removed == [str(old)] and old.exists()
    out = rotate_bags(tmp_path, max_bytes=1, max_count=1, now=NOW)
    assert not old.exists() and recent.exists()
    assert any(k.startswith(str(recent)) and "changed 5 s ago" in k for k in out.kept_active)


def test_a_symlinked_bag_directory_or_bag_is_never_followed(tmp_path: Path) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    targets = [recorder_bag(elsewhere / f"run_{i}", NOW - DAY + i) for i in range(3)]
    docs = tmp_path / "Documents"
    docs.mkdir()
    (docs / "thesis.tex").write_text("years of work")
    bags = tmp_path / "bags"
    bags.symlink_to(elsewhere, target_is_directory=True)
    out = rotate_bags(bags, max_bytes=1, max_count=1, now=NOW)
    assert out.removed == [] and all(t.exists() for t in targets)
    assert out.kept_foreign == [f"{bags}: a symlink (not followed); nothing below it rotated"]
    real = tmp_path / "real"
    real.mkdir()
    for i, target in enumerate((targets[0], docs)):
        (real / f"link_{i}").symlink_to(target, target_is_directory=True)
    mine = [recorder_bag(real / f"run_{i}", NOW - DAY + i) for i in range(2)]
    out = rotate_bags(real, max_bytes=1, max_count=1, now=NOW)
    assert out.removed == [str(mine[0])]
    assert targets[0].exists() and (docs / "thesis.tex").exists() and (real / "link_1").is_symlink()
    assert sum("symlink" in k for k in out.kept_foreign) == 2


def launch_dir(root: Path, stamp: str, pid: int, mtime: float, files: tuple[str, ...] = ("launch.log",)) -> Path:
    path = root / f"{stamp}-000000-carpc-{pid}"
    path.mkdir()
    for name in files:
        (path / name).write_bytes(b"y" * 100)
    age(path, mtime)
    return path


def rcl_log(root: Path, exe: str, pid: int, mtime: float, size: int = 100) -> Path:
    path = root / f"{exe}_{pid}_{int(mtime * 1000)}.log"
    path.write_bytes(b"x" * size)
    age(path, mtime)
    return path


def dead(_pid: int) -> bool:
    return False


def test_the_stacks_logs_beyond_the_budget_or_age_go_and_nothing_else(tmp_path: Path) -> None:
    files = [rcl_log(tmp_path, "control_stack", 100 + i, NOW - a) for i, a in enumerate((90 * DAY, 3000, 2000, 1000))]
    launch = launch_dir(tmp_path, "2026-01-01-00-00-00", 99, NOW - 500, ("launch.log", "control_stack-1-stdout.log"))
    foreign = [tmp_path / "notes.txt", tmp_path / "control_stack.log", tmp_path / "jazzy"]
    for f in foreign[:2]:
        f.write_text("keep me")
    foreign[2].mkdir()
    (foreign[2] / "setup.bash").write_text("")
    odd_launch = launch_dir(tmp_path, "2026-01-02-00-00-00", 98, NOW - 90 * DAY, ("launch.log", "core"))
    for p in [*foreign, odd_launch]:
        age(p, NOW - 400 * DAY)
    out = rotate_logs(tmp_path, max_bytes=300, max_age_s=30 * DAY, now=NOW, alive=dead)
    # the 90-day-old one by age; then the oldest while over 300 B (400 + 200 B of launch's)
    assert out.removed == [str(files[0]), str(files[1]), str(files[2])]
    assert files[3].exists() and launch.exists() and out.log_bytes == 300
    assert all(p.exists() for p in [*foreign, odd_launch])
    kept = "\n".join(out.kept_foreign)
    assert all(str(p) in kept for p in [*foreign, odd_launch]) and "'core'" in kept


def test_a_log_of_a_running_process_or_of_another_user_is_kept(tmp_path: Path) -> None:
    running = rcl_log(tmp_path, "recorder", os.getpid(), NOW - 40 * DAY)
    out = rotate_logs(tmp_path, max_bytes=1, max_age_s=30 * DAY, now=NOW)  # the real pid check
    assert out.removed == [] and running.exists()
    assert out.kept_active == [f"{running}: its writer (pid {os.getpid()}) is running"]
    out = rotate_logs(tmp_path, max_bytes=1, max_age_s=30 * DAY, now=NOW, uid=os.geteuid() + 1, alive=dead)
    assert out.removed == [] and "owned by uid" in out.kept_foreign[0]


def test_a_symlinked_ros_log_directory_is_never_followed(tmp_path: Path) -> None:
    # log_dir/ros -> a home folder: files named like the stack's logs there are not touched
    home = tmp_path / "home" / "Documents"
    home.mkdir(parents=True)
    lookalike = rcl_log(home, "control_stack", 7, NOW - 90 * DAY)
    (tmp_path / "log").mkdir()
    ros = tmp_path / "log" / "ros"
    ros.symlink_to(home, target_is_directory=True)
    out = rotate_logs(ros, max_bytes=1, max_age_s=1.0, now=NOW, alive=dead)
    assert out.removed == [] and lookalike.exists() and "symlink" in out.kept_foreign[0]
    # and inside a real ros/ a symlink named like a log is kept as it is
    real = tmp_path / "log2"
    real.mkdir()
    (real / "control_stack_1_1000000000000.log").symlink_to(lookalike)
    out = rotate_logs(real, max_bytes=1, max_age_s=1.0, now=NOW, alive=dead)
    assert out.removed == [] and (real / "control_stack_1_1000000000000.log").is_symlink() and lookalike.exists()


def test_the_rotate_command_reads_the_budgets(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    state = tmp_path / "state"
    for i in range(3):
        recorder_bag(state / "bags" / f"run_{i}", 1000.0 + i)
    (state / "bags" / "holiday_photos").mkdir()
    cfg = tmp_path / "deploy.yaml"
    cfg.write_text(f"state_dir: {state}\nlog_dir: {tmp_path / 'log'}\nbag_budget_count: 1\n")
    assert main(["rotate", "--config", str(cfg), "--dry-run"]) == 0
    text = capsys.readouterr().out
    assert text.count("would remove") == 2 and len(list((state / "bags").iterdir())) == 4
    assert "kept (not the recorder's or the stack's)" in text and "holiday_photos" in text
    assert main(["rotate", "--config", str(cfg)]) == 0
    assert sorted(p.name for p in (state / "bags").iterdir()) == ["holiday_photos", "run_2"]
