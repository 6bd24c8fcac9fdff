"""A step of the car computer's own system clock while the car graph runs
(``baja car run --hardware-sim --computer-clock FILE``).

On the vehicle, chrony/NTP or a GPS fix steps CLOCK_REALTIME (ROS time, the middleware's source
times, SocketCAN's frame timestamps); CLOCK_MONOTONIC does not move; the data logger and the
damper board keep their own clocks. Here the car processes and the rig's CAN hub (the
computer's SocketCAN) run with libfaketime (:mod:`baja_sim.desk_graph.computer_clock`); the
simulated logger and board read only the monotonic clock. This machine's clock is not touched.

The clock steps +2 s, back -2 s, then +60 ms (just over the bridge's 50 ms ``max_stamp_lag_s``,
beyond the controller's 35 ms ``stale_timeout_s``) and +45 ms (between the two: a step the
bridge's resync never caught, its stamps late until its drift term caught up, ~13 s). What the
configured timeouts say:
- the logger's clock did not step, so the bridge keeps its logger-to-computer mapping (no
  "offset measured again"): its stamps follow the computer's clock at once, and it reports each
  step (a log line; a WARN and ``clock_steps`` in /diagnostics);
- so the damper controller judges every sample as fresh as it is: a step costs at most the
  samples in flight across it (stamped on one side, judged on the other: a stale or a
  future-rejected one): a fail-safe, if entered at all, ends with the next fresh sample, within
  ``stale_timeout_s`` plus the bridge's resync window (``resync_cycles`` logger periods: what a
  mapping on the stepped clock took before it was measured again), and control goes on; the
  bridge's own record (next) says the mapping needed no resync;
- the board is never commanded a current outside the damper's rating (config/vehicle.yaml);
- the bridge's recorded /diagnostics count the steps, and its logger-to-computer offset moves
  by each step and by nothing else.

Bounded in time; loopback only; every process stopped by PID.
"""

from __future__ import annotations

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
CONFIG = REPO / "config"
BAG = REPO / "bags" / "samples" / "synthetic_bump"
NOMINAL = 0  # baja_msgs/DamperCurrentCommand STATE_NOMINAL
#: The clock's offsets in turn [s] (>= 0: see computer_clock) and how long each is held [s].
OFFSETS_S = (2.0, 0.0, 0.06, 0.105)
HOLD_S = 4.0
DIAGNOSTICS = "/diagnostics"
#: How long after a step its effect may start [s]: every process reads the stepped clock at
#: once; the bridge sees it at its next frame (the logger's 10 ms cycle), the probe hears of
#: it within its own delivery delay (a loaded machine's: 0.2 s is generous).
EFFECT_S = 0.2
#: How far the bridge's logger offset may move without a step [s]: it follows the smallest
#: reception delay (a loaded machine's) within max_clock_drift; far below the smallest step.
MAPPING_JITTER_S = 0.01


def _params(name: str, node: str) -> dict:
    return yaml.safe_load((CONFIG / name).read_text())[f"/**/{node}"]["ros__parameters"]


def _episodes(cmds: list[dict], t0: float, t1: float) -> list[tuple[float, float]]:
    """The controller's fail-safe episodes starting in [t0, t1): (first fail-safe command, the
    next nominal one) on the probe's monotonic clock (inf: none came)."""
    out, start = [], None
    for r in cmds:
        if r["fs"] != NOMINAL and start is None and t0 <= r["t"] < t1:
            start = r["t"]
        elif r["fs"] == NOMINAL and start is not None:
            out.append((start, r["t"]))
            start = None
    if start is not None:
        out.append((start, float("inf")))
    return out


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_a_step_of_the_car_computers_clock_neither_trips_nor_blinds_the_control(tmp_path: Path) -> None:
    from baja_control.vehicle import load_vehicle_description
    from baja_sim.bag.reader import read_messages
    from baja_sim.desk_graph.computer_clock import set_offset

    watchdog = _params("control.yaml", "damper_controller")["watchdog"]
    stale_s = float(watchdog["stale_timeout_s"])
    logger_period_s = 0.01  # config/can/daq_logger.dbc: the logger's cycle
    resync_s = int(_params("can.yaml", "daq_bridge")["resync_cycles"]) * logger_period_s
    i_max = load_vehicle_description("vehicle.yaml").mr_damper.max_current_a

    clock = tmp_path / "computer_clock"
    set_offset(clock, 0.0)
    out = tmp_path / "run"
    group = ProcessGroup(tmp_path / "logs")
    probe = tmp_path / "probe.jsonl"
    group.python("probe", ["-m", "baja_sim.testing.command_probe", "--out", str(probe)])
    argv = ["-m", "baja_sim.cli.main", "car", "run", str(BAG), "--hardware-sim", "--out", str(out)]
    argv += ["--realtime", "off", "--computer-clock", str(clock)]
    proc = group.python("runner", argv, env=ros_env())
    events, rig = out / "events.jsonl", out / "rig.jsonl"
    started: list[int] = []
    steps: list[tuple[float, float]] = []  # (monotonic time of the step, step [s])
    try:
        _wait(lambda: any(e["ev"] == "up" for e in _rows(events)), 180, "the bring-up", proc)
        started = [e["pid"] for e in _rows(events) if e["ev"] == "start"]
        t_up = next(e["t"] for e in _rows(events) if e["ev"] == "up")
        _wait(
            lambda: sum(1 for r in _rows(probe) if r["k"] == "cmd" and r["t"] > t_up and r["fs"] == NOMINAL) >= 100,
            60,
            "the controller's nominal commands",
            proc,
        )
        offset = 0.0
        for new in OFFSETS_S:
            t_step = time.monotonic()
            set_offset(clock, new)
            steps.append((t_step, new - offset))
            offset = new
            time.sleep(HOLD_S)
            assert proc.poll() is None, group.log("runner")[-2000:]
        os.kill(proc.pid, signal.SIGINT)
        assert proc.wait(timeout=120) == 0, group.log("runner")[-2000:]
    finally:
        group.close()
        started = [e["pid"] for e in _rows(events) if e["ev"] == "start"]
        for pid in started:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
    assert not [p for p in started if _alive(p)]
    # no process died on the way (each started once: none respawned)
    names = [e["process"] for e in _rows(events) if e["ev"] == "start"]
    assert len(names) == len(set(names)), names

    cmds = [r for r in _rows(probe) if r["k"] == "cmd"]
    board = [r for r in _rows(rig) if r["ev"] == "cmd"]
    bridge_log = (out / "logs" / "daq_bridge.log").read_text(errors="replace")
    report = []
    for k, (t_step, step) in enumerate(steps):
        t_next = steps[k + 1][0] if k + 1 < len(steps) else t_step + HOLD_S
        # what the step can cause starts at once (every process reads the stepped clock)
        eps = _episodes(cmds, t_step - stale_s, t_step + EFFECT_S)
        longest = max((b - a for a, b in eps), default=0.0)
        report.append(f"step {step:+.3f} s: {len(eps)} fail-safe episode(s), longest {longest * 1e3:.1f} ms")
        # a fail-safe, if the step causes one at all, ends once fresh samples are judged fresh:
        # within the stale timeout plus the bridge's resync window (the most a mapping on the
        # stepped clock could take; the bridge's logs below show it needs none). A loaded
        # machine's own stale demands end the same way: with the next fresh sample
        assert longest <= stale_s + resync_s, report[-1]
        # and control goes on
        assert any(r["fs"] == NOMINAL for r in cmds if t_step + EFFECT_S < r["t"] < t_next), report[-1]
    background = _episodes(cmds, steps[0][0] - 10.0, steps[-1][0] + HOLD_S)
    report.append(f"{len(background)} fail-safe episode(s) in all, steps and background")
    print("; ".join(report))
    # the board took every command frame within the damper's rating
    assert board and all(abs(a) <= i_max + 1e-9 for r in board for a in r["a"])
    # the bridge: each step reported with its size, the logger mapping kept (the logger's clock
    # did not step: its offset is never measured again)
    seen = [float(x.split()[0]) for x in bridge_log.split("system clock stepped ")[1:]]
    assert len(seen) == len(steps) and all(abs(a - b) < 1e-3 for a, (_t, b) in zip(seen, steps, strict=True))
    assert "offset measured again" not in bridge_log, bridge_log[-2000:]
    # the recorded /diagnostics of the bridge: the steps counted, and its logger -> computer
    # offset moved by each step and by nothing else (within the delivery jitter it follows)
    levels = [0.0]
    for _t, step in steps:
        levels.append(levels[-1] + step)
    offsets, counted, warned = [], 0, set()
    for m in read_messages(out / "bags" / "run_001", [DIAGNOSTICS]):
        for st in m.msg.status:
            kv = {v.key: v.value for v in st.values}
            if st.name.startswith("daq_bridge") and kv.get("offset_s") not in (None, "None"):
                offsets.append(float(kv["offset_s"]))
                counted = max(counted, int(kv["clock_steps"]))
                if st.message.startswith("system clock stepped"):
                    warned.add((st.level, st.message))
    assert counted == len(steps) and offsets
    # each step a WARN of its own (one status period)
    assert len(warned) == len(steps) and {lv for lv, _m in warned} == {1}, warned
    off0 = offsets[0]
    assert all(min(abs(o - off0 - lv) for lv in levels) < MAPPING_JITTER_S for o in offsets)
    assert all(any(abs(o - off0 - lv) < MAPPING_JITTER_S for o in offsets) for lv in levels)  # each one seen


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-q", "-s"]))
