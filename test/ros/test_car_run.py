"""``baja car run --hardware-sim``: the car graph of config/car/car_graph.yaml, every car process its
own OS process, against the simulated board and logger on loopback virtual CAN (socketcand).

One run, in order:
- samples flow end to end: the board accepts command frames with the controller's currents
  (not the fail-safe) while the logger plays the drive;
- the logger goes silent: the damper controller goes to its fail-safe (stale demand) and holds
  it until the logger is back, the board is commanded the fail-safe current (0 A,
  config/can.yaml); then nominal commands come back (the controller's states are read by a
  probe on control/damper_current and damper/feedback: a 0 A frame alone says nothing, the
  drive commands 0 A on every corner much of the time);
- control_stack is killed (SIGKILL): the driver puts the board to the fail-safe (a mode-SAFE
  frame, or 0 A once it left OK) before the board would time out on its own; the runner ends
  with exit code 1 (a required process);
- every process the runner started is gone (by PID), and the bag was closed with its report.

A second run: the recorder is killed (SIGKILL): it is respawned after its delay into a bag
part of its own (``run_001.1``) while damper control goes on (no fail-safe frame, no board
time-out, the control stack not restarted); the damper driver is killed: respawned and
re-activated; a double SIGINT closes the new part with its report.

Bounded in time; loopback only; every process stopped by PID.
"""

from __future__ import annotations

import itertools
import json
import os
import signal
import sys
import time
from pathlib import Path

import pytest
import yaml

from baja_sim.process_group import ProcessGroup, ros_env
from baja_sim.testing.runner_watch import jsonl_rows as _rows
from baja_sim.testing.runner_watch import pid_alive as _alive
from baja_sim.testing.runner_watch import wait_for as _wait

REPO = Path(__file__).resolve().parents[2]
BAG = REPO / "bags" / "samples" / "synthetic_bump"
MODE_SAFE = 0
NOMINAL, STALE = 0, 1  # baja_msgs/DamperCurrentCommand STATE_NOMINAL, STATE_FAILSAFE_STALE
DRIVER_OK = 0  # baja_control.drivers.damper_can.DriverState.OK


def _failsafe(row: dict) -> bool:
    return row["mode"] == MODE_SAFE or all(a == 0.0 for a in row["a"])


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_the_car_graph_runs_end_to_end_survives_a_silent_logger_and_stops_on_a_dead_stack(tmp_path: Path) -> None:
    from baja_sim.hardware.can_hub import send_fault

    out = tmp_path / "run"
    group = ProcessGroup(tmp_path / "logs")
    probe = tmp_path / "probe.jsonl"
    group.python("probe", ["-m", "baja_sim.testing.command_probe", "--out", str(probe)])
    proc = group.python(
        "runner",
        ["-m", "baja_sim.cli.main", "car", "run", str(BAG), "--hardware-sim", "--out", str(out), "--realtime", "off"],
        env=ros_env(),
    )
    events = out / "events.jsonl"
    rig = out / "rig.jsonl"
    started: list[int] = []
    try:
        _wait(lambda: any(e["ev"] == "up" for e in _rows(events)), 180, "the bring-up", proc)
        port = json.loads((out / "rig_ready.json").read_text())["port"]
        t_up = next(e["t"] for e in _rows(events) if e["ev"] == "up")
        # end to end: the controller's nominal commands (probe) and its currents at the board
        _wait(
            lambda: (
                sum(1 for r in _rows(rig) if r["ev"] == "cmd" and r["t"] > t_up and not _failsafe(r)) >= 50
                and sum(1 for r in _rows(probe) if r["k"] == "cmd" and r["t"] > t_up and r["fs"] == NOMINAL) >= 50
            ),
            60,
            "controller currents at the board",
            proc,
        )
        # -- the logger goes silent, then comes back
        send_fault(port, ["logger_silent", "on"])
        _wait(lambda: any(r["ev"] == "fault" for r in _rows(rig)), 10, "the fault applied", proc)
        t_silent = next(r["t"] for r in _rows(rig) if r["ev"] == "fault")
        _wait(
            lambda: any(r["k"] == "cmd" and r["t"] > t_silent and r["fs"] == STALE for r in _rows(probe)),
            30,
            "the controller's fail-safe (stale demand)",
            proc,
        )
        time.sleep(1.0)
        send_fault(port, ["logger_silent", "off"])
        _wait(lambda: sum(r["ev"] == "fault" for r in _rows(rig)) >= 2, 10, "the logger back", proc)
        t_back = [r["t"] for r in _rows(rig) if r["ev"] == "fault"][1]
        _wait(
            lambda: any(r["k"] == "cmd" and r["t"] > t_back and r["fs"] == NOMINAL for r in _rows(probe)),
            30,
            "nominal commands again",
            proc,
        )
        cmds = [r for r in _rows(probe) if r["k"] == "cmd" and t_silent < r["t"] < t_back]
        first = next(k for k, r in enumerate(cmds) if r["fs"] != NOMINAL)
        # once in the fail-safe, the controller holds it until the logger is back
        assert all(r["fs"] == STALE for r in cmds[first:])
        t_decided = cmds[first]["t"]
        board = [r for r in _rows(rig) if r["ev"] == "cmd" and t_decided < r["t"] < t_back]
        # ... and the board is commanded the fail-safe current (0 A, config/can.yaml) meanwhile
        assert board and _failsafe(board[-1])
        print(f"logger silent -> the controller's fail-safe: {(t_decided - t_silent) * 1e3:.1f} ms")
        # -- the control stack dies
        starts = {e["process"]: e["pid"] for e in _rows(events) if e["ev"] == "start"}
        started = list(starts.values())
        os.kill(starts["control_stack"], signal.SIGKILL)
        t_kill = time.monotonic()
        code = proc.wait(timeout=120)
        assert code == 1, group.log("runner")[-2000:]
        ev = _rows(events)
        stack_exit = next(e for e in ev if e["ev"] == "exit" and e["process"] == "control_stack")
        assert stack_exit["code"] == -signal.SIGKILL
        rows = _rows(rig)
        # the board is put to the fail-safe by the driver (a mode-SAFE or 0 A frame after the
        # driver left OK), not by its own time-out
        left_ok = [r["t"] for r in _rows(probe) if r["k"] == "fb" and r["t"] > t_kill and r["st"] != DRIVER_OK]
        after = [r for r in rows if r["ev"] == "cmd" and r["t"] > t_kill]
        safe = [r["t"] for r in after if r["mode"] == MODE_SAFE or (left_ok and r["t"] >= left_ok[0] and _failsafe(r))]
        timeouts = [r["t"] for r in rows if r["ev"] == "board_timeout" and r["t"] > t_kill]
        assert safe and (not timeouts or safe[0] < timeouts[0])
        print(f"control_stack killed -> fail-safe frame at the board: {(safe[0] - t_kill) * 1e3:.1f} ms")
        assert "required process control_stack exited" in group.log("runner")
        # every process the runner started is gone, by PID
        assert not [p for p in started if _alive(p)]
        bag = out / "bags" / "run_001"
        assert (bag / "metadata.yaml").exists() and (bag / "recorder_report.yaml").exists()
    finally:
        group.close()
        for pid in started:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_a_killed_recorder_and_driver_respawn_and_a_double_stop_still_closes_the_bag(tmp_path: Path) -> None:
    """The recorder killed: respawned after its delay into the bag part run_001.1, control
    uninterrupted (no mode-SAFE frame, no board time-out, control_stack started once). The
    damper driver killed: respawned after its delay, re-activated by the supervisor, the
    controller's currents reach the board again. Then two SIGINTs 20 ms apart (systemd and
    launch both signal): the runner, and through it every node, finishes its first close; the
    recorder's report and metadata are written; exit 0; every PID gone."""
    out = tmp_path / "run"
    group = ProcessGroup(tmp_path / "logs")
    proc = group.python(
        "runner",
        ["-m", "baja_sim.cli.main", "car", "run", str(BAG), "--hardware-sim", "--out", str(out), "--realtime", "off"],
        env=ros_env(),
    )
    events, rig = out / "events.jsonl", out / "rig.jsonl"
    started: list[int] = []
    try:
        _wait(lambda: any(e["ev"] == "up" for e in _rows(events)), 180, "the bring-up", proc)
        starts = {e["process"]: e["pid"] for e in _rows(events) if e["ev"] == "start"}
        started = list(starts.values())
        bags = out / "bags"
        # -- the recorder dies: it comes back into a bag of its own; control goes on
        # killed once control runs (the board takes the controller's frames, not the safe mode
        # of the start) and the first bag has started, its report's room kept
        _wait(lambda: (bags / "run_001" / ".recorder_report.yaml.tmp").exists(), 60, "the first bag", proc)
        _wait(
            lambda: any(r["ev"] == "cmd" and r["mode"] != MODE_SAFE for r in _rows(rig)),
            60,
            "the controller's frames",
            proc,
        )
        os.kill(starts["recorder"], signal.SIGKILL)
        t_rec = time.monotonic()
        part = bags / "run_001.1"
        _wait(lambda: (part / "run_001.1.mcap").exists(), 120, "the recorder's second bag part", proc)
        rec_starts = [e for e in _rows(events) if e["ev"] == "start" and e["process"] == "recorder"]
        assert len(rec_starts) == 2 and rec_starts[1]["t"] - t_rec >= 1.0 - 0.1  # the car graph's respawn delay
        started.append(rec_starts[1]["pid"])
        t_part = time.monotonic()
        time.sleep(1.0)
        ev = _rows(events)
        assert not [e for e in ev if e.get("process") == "control_stack" and e["ev"] != "start"]
        assert sum(e["ev"] == "start" and e.get("process") == "control_stack" for e in ev) == 1
        cmds = [r for r in _rows(rig) if r["ev"] == "cmd" and t_rec <= r["t"] <= t_part + 1.0]
        # the driver never commanded its fail-safe, and the controller's frames kept coming: the
        # longest gap is far below the recorder's down window (its respawn delay, 1 s), which a
        # graph stopped with the recorder would have spanned (a start on this loaded machine,
        # without real-time priorities, can still delay a few frames)
        assert cmds and not [r for r in cmds if r["mode"] == MODE_SAFE]
        gap = max(b["t"] - a["t"] for a, b in itertools.pairwise(cmds))
        down = rec_starts[1]["t"] - t_rec
        assert gap < 0.5 * down, f"command frames stopped for {gap:.3f} s while the recorder was down {down:.2f} s"
        print(f"recorder killed -> restarted into a new part after {down:.2f} s; {len(cmds)} frames, gap {gap:.3f} s")
        # -- the damper driver dies
        os.kill(starts["damper_driver"], signal.SIGKILL)
        t_kill = time.monotonic()
        sup = out / "logs" / "lifecycle_supervisor.log"
        _wait(lambda: sup.exists() and "/damper_driver re-activated" in sup.read_text(), 120, "re-activation", proc)
        respawns = [e for e in _rows(events) if e["ev"] == "start" and e["process"] == "damper_driver"]
        assert len(respawns) == 2 and respawns[1]["t"] - t_kill >= 2.0 - 0.1  # the car graph's respawn delay
        started.append(respawns[1]["pid"])
        t_re = time.monotonic()
        _wait(
            lambda: any(r["ev"] == "cmd" and r["t"] > t_re and not _failsafe(r) for r in _rows(rig)),
            60,
            "controller currents through the respawned driver",
            proc,
        )
        assert proc.poll() is None  # a respawned process is not a required one
        os.kill(proc.pid, signal.SIGINT)
        time.sleep(0.02)
        os.kill(proc.pid, signal.SIGINT)
        assert proc.wait(timeout=120) == 0, group.log("runner")[-2000:]
        # the killed recording keeps its chunks (no metadata: incomplete); the new part is closed
        # (and the report's room, kept from its start)
        assert sorted(p.name for p in (bags / "run_001").iterdir()) == [".recorder_report.yaml.tmp", "run_001.mcap"]
        assert (part / "metadata.yaml").exists()
        report = yaml.safe_load((part / "recorder_report.yaml").read_text())["recorder_report"]
        assert report["complete"] is True and report["messages_total"] > 0
        assert not [p for p in started if _alive(p)]
    finally:
        group.close()
        for pid in started:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-q", "-s"]))
