"""Rotation on what the recorder node itself writes: its bags (every file of a closed one,
recorder_report.yaml included, is the recorder's) and its rcl log; the bag being recorded is
kept however old its files look, foreign files and symlinks beside them are kept and reported.
Bounded in time; the recorders are started and stopped by PID (ProcessGroup)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from baja_control.deploy.rotate import RCL_LOG, classify_bag, rotate_bags, rotate_logs
from baja_control.recording.report import REPORT_NAME
from baja_sim.process_group import ProcessGroup, ros_env

DAY = 86400.0


def _wait(cond, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def _recorder(processes: ProcessGroup, name: str, bag: Path, log_dir: Path):
    proc = processes.python(
        name,
        ["-m", "baja_control.nodes.recorder", "--ros-args", "-r", f"__ns:=/rot_{name}"]
        + ["-p", f"bag_path:={bag}", "-p", "include_clock:=false"],
        env=ros_env({"ROS_LOG_DIR": str(log_dir)}),
    )
    _wait(lambda: "recording" in processes.log(name) or proc.poll() is not None, 90.0, f"recorder {name} to start")
    assert proc.poll() is None, processes.log(name)
    return proc


def _age(path: Path, t: float) -> None:
    for p in [*path.rglob("*"), path]:
        os.utime(p, (t, t), follow_symlinks=False)


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_rotation_removes_the_recorders_bags_and_logs_and_nothing_else(processes: ProcessGroup, tmp_path: Path) -> None:
    bags, logs = tmp_path / "bags", tmp_path / "ros_log"
    bags.mkdir()
    logs.mkdir()
    first = _recorder(processes, "a", bags / "run_a", logs)
    assert ProcessGroup.stop(first) == 0, processes.log("a")
    closed = bags / "run_a"
    assert sorted(p.name for p in closed.iterdir()) == sorted(["run_a.mcap", "metadata.yaml", REPORT_NAME])

    # foreign things beside the bags: a note, someone's folder, a symlink to the closed bag
    (bags / "notes.txt").write_text("tyre pressures")
    (bags / "photos").mkdir()
    (bags / "photos" / "car.jpg").write_bytes(b"\xff\xd8")
    (bags / "link").symlink_to(closed, target_is_directory=True)
    running = _recorder(processes, "b", bags / "run_b", logs)
    now = time.time()
    try:
        # the running bag looks older than the closed one: only its writer's lock protects it
        _age(closed, now - 1 * DAY)
        _age(bags / "run_b", now - 2 * DAY)
        out = rotate_bags(bags, max_bytes=1, max_count=1, now=now)
        assert out.removed == []
        assert any(k.startswith(f"{bags / 'run_b'}: ") and "locked" in k for k in out.kept_active), out
        assert f"{closed}: the newest bag" in out.kept_active
        kept = "\n".join(out.kept_foreign)
        assert all(str(bags / n) in kept for n in ("notes.txt", "photos", "link"))
        # the running recorder's rcl log: its pid is alive, so it is kept however old
        own = [p for p in logs.iterdir() if RCL_LOG.match(p.name)]
        assert len(own) == 2, sorted(p.name for p in logs.iterdir())
        for p in own:
            os.utime(p, (now - 40 * DAY, now - 40 * DAY))
        out = rotate_logs(logs, max_bytes=1, max_age_s=30 * DAY, now=now)
        assert any(f"pid {running.pid}" in k for k in out.kept_active), out
        assert [Path(p).name for p in out.removed] == [p.name for p in own if f"_{running.pid}_" not in p.name]
    finally:
        assert ProcessGroup.stop(running) == 0, processes.log("b")
    # closed now (metadata.yaml and the report written): a recorder bag, removed whole
    _age(bags / "run_b", now - 2 * DAY)
    fd = os.open(bags, os.O_RDONLY | os.O_DIRECTORY)
    try:
        entry = classify_bag("run_b", fd, now)
    finally:
        os.close(fd)
    assert not isinstance(entry, str) and sorted(entry.files) == sorted(["run_b.mcap", "metadata.yaml", REPORT_NAME])
    out = rotate_bags(bags, max_bytes=1, max_count=1, now=now)
    assert out.removed == [str(bags / "run_b")] and not (bags / "run_b").exists()
    assert closed.exists() and (bags / "notes.txt").exists() and (bags / "photos" / "car.jpg").exists()
    assert (bags / "link").is_symlink()
