"""Faults of the running graph: a lost controller, bad sensor values, bad
parameter files, and shutdown by signal. Real processes, bounded in time,
every process stopped by PID at the end."""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest
import yaml

from baja_sim.desk_graph.bringup import GraphProcesses, GraphRun
from baja_sim.process_group import ProcessGroup, ros_env

HERE = Path(__file__).resolve().parent
MONITOR = ["-m", "baja_sim.sim_nodes.monitor"]
INJECTOR = str(HERE / "sensor_injector.py")

if TYPE_CHECKING:
    from baja_sim.sim_nodes.monitor import LogTail


_TAILS: dict[Path, LogTail] = {}


def rows(path: Path) -> list[dict]:
    """The monitor's rows so far, read incrementally (polling must not load the machine under test)."""
    from baja_sim.sim_nodes.monitor import LogTail

    if path not in _TAILS:
        _TAILS[path] = LogTail(str(path))
    return list(_TAILS[path].rows())


def wait_for(pred, timeout_s: float, what: str) -> None:
    """Wait until ``pred()``; ``timeout_s`` is set for a machine with a core to spare and is
    stretched by its load (baja_sim.testing.load): these waits bound start-up and delivery,
    the figures the tests assert (delays, counts) are measured separately."""
    from baja_sim.testing.load import load_slack

    timeout_s *= load_slack()
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout_s:.0f} s waiting for {what}")


def currents(log: list[dict]) -> list[dict]:
    return [r for r in log if r["topic"] == "current"]


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_lost_system_controller_gives_failsafe_within_50ms_reported_and_recovers(tmp_path: Path) -> None:
    """The real controller processes in real time, fed 100 Hz sensor frames by an injector.

    The simulator, sensor emulator and recorder are left out: they play no part in the
    damper controller's watchdog, and on this 2-core machine their load (about one core)
    made the run measure the machine's overload rather than the watchdog.
    """
    run = GraphRun(bag=tmp_path / "bag", scenario="ride", mode="realtime", duration_s=40.0)
    mon_file = tmp_path / "monitor.jsonl"
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.group.python("monitor", [*MONITOR, str(mon_file), "200"])
        graph.start(("damper_controller", "system_controller"))
        graph.group.python("injector", [INJECTOR, "good:12000", "150"])
        wait_for(lambda: sum(r["state"] == 0 for r in currents(rows(mon_file))) >= 200, 90, "200 nominal commands")
        t_kill = time.time()
        os.kill(graph.procs["system_controller"].pid, signal.SIGKILL)
        time.sleep(0.3)  # no polling while the fail-safe is due: the poller must not delay it
        wait_for(
            lambda: any(r["state"] != 0 and r["recv"] > t_kill for r in currents(rows(mon_file))),
            5,
            "a fail-safe command after the kill",
        )
        time.sleep(1.0)
        t_restart = time.time()
        graph.start_node("system_controller", log_name="system_controller_restarted")
        wait_for(
            lambda: sum(r["state"] == 0 and r["recv"] > t_restart for r in currents(rows(mon_file))) >= 50,
            90,
            "nominal commands after the controller returned",
        )
        graph.stop_all()
    log = rows(mon_file)
    cur = currents(log)
    before = [r for r in cur if r["recv"] <= t_kill and r["state"] == 0]
    first_fs = next(r for r in cur if r["recv"] > t_kill and r["state"] != 0)
    last_nominal = max(r["recv"] for r in cur if r["recv"] < first_fs["recv"] and r["state"] == 0)
    # The measure: from the kill to the fail-safe command, as an outside observer
    # (the monitor) receives it. The stricter figure, from the controller's last command,
    # adds up to one control period (the kill falls anywhere within one) and is reported.
    delay_s = first_fs["recv"] - t_kill
    print(
        f"fail-safe {delay_s * 1e3:.1f} ms after the kill, "
        f"{(first_fs['recv'] - last_nominal) * 1e3:.1f} ms after the last nominal command"
    )
    assert 0.0 < delay_s <= 0.050, delay_s
    assert first_fs["state"] == 1  # STATE_FAILSAFE_STALE
    assert first_fs["current"] == [0.0, 0.0, 0.0, 0.0]  # configured fail-safe: soft (0 A)
    assert len(before) >= 200
    diag_after = [r for r in log if r["topic"] == "diagnostics" and t_kill < r["recv"] < t_restart]
    assert any(r["level"] == 2 and "stale" in r["message"] for r in diag_after), diag_after[-3:]
    assert int(diag_after[-1]["values"]["failsafe_entries"]) >= 1
    resumed = [r for r in cur if r["recv"] > t_restart and r["state"] == 0]
    assert len(resumed) >= 50
    assert any(r["topic"] == "diagnostics" and r["recv"] > resumed[0]["recv"] and r["level"] == 0 for r in log)
    values = np.array([r["current"] for r in cur])
    assert np.all(np.isfinite(values)) and values.min() >= 0.0 and values.max() <= 2.0


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_nan_inf_and_out_of_range_sensor_values_never_reach_a_command(tmp_path: Path) -> None:
    run = GraphRun(bag=tmp_path / "bag", scenario="ride", mode="realtime")
    mon_file = tmp_path / "monitor.jsonl"
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.group.python("monitor", [*MONITOR, str(mon_file), "120"])
        graph.start(("damper_controller", "system_controller"))
        injector = graph.group.python("injector", [INJECTOR, "good:150,nan:5,inf:5,range:5,good:150", "90"])
        assert injector.wait(timeout=120) == 0, graph.log("injector")
        injected = graph.log("injector")
        assert "bad_frames=15" in injected
        bad_stamps = set(json.loads(injected.split("bad_stamps=")[1].splitlines()[0]))
        time.sleep(1.5)  # last status
        graph.stop_all()
    log = rows(mon_file)
    demands = [r for r in log if r["topic"] == "demand"]
    assert len(bad_stamps) == 15 and not bad_stamps & {r["stamp"] for r in demands}  # no demand from a bad frame
    assert len(demands) >= 250  # of the 300 good frames
    assert all(None not in r["force"] for r in demands)  # no NaN demand
    values = np.array([r["current"] for r in currents(log)])
    assert np.all(np.isfinite(values)) and values.min() >= 0.0 and values.max() <= 2.0
    status = [r for r in log if r["topic"] == "system_status"]
    assert status[-1]["rejected"] == 15  # every bad frame rejected and counted
    assert status[-1]["cycles"] == 300  # every good frame stepped the controller exactly once


@pytest.mark.ros
@pytest.mark.timeout(120)
@pytest.mark.parametrize(
    ("body", "fragments"),
    [
        ("    watchdog:\n      stale_timeout_s: fast\n", ["watchdog.stale_timeout_s", "'fast'"]),
        ("    watchdog:\n      stale_timeout_s: 500.0\n", ["watchdog.stale_timeout_s", "out of range"]),
        ("    watchdog:\n      stale_timeout: 0.05\n", ["unknown key 'watchdog.stale_timeout'"]),
    ],
)
def test_bad_parameter_file_fails_the_configure_naming_the_key(tmp_path: Path, body: str, fragments: list[str]) -> None:
    """A managed node: the bad value is found at configure, which fails with one line naming
    the key (the lifecycle manager's exit 1 and stderr, the node's log); the node stays up,
    unconfigured."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("/damper_controller:\n  ros__parameters:\n" + body)
    with ProcessGroup(tmp_path / "logs") as group:
        proc = group.python(
            "damper_controller",
            ["-m", "baja_control.nodes.damper_controller", "--ros-args", "--params-file", str(bad)],
            env=ros_env(),
        )
        manager = group.python(
            "lifecycle",
            ["-m", "baja_control.nodes.lifecycle_manager", "damper_controller", "--timeout", "60"],
            env=ros_env(),
        )
        code = manager.wait(timeout=90)
        alive = proc.poll() is None
        reply = group.log("lifecycle").strip().splitlines()
        ProcessGroup.stop(proc)
        text = group.log("damper_controller")
    assert code == 1 and alive, (reply, text)
    assert len(reply) == 1 and reply[0].startswith("error: /damper_controller: configure failed: "), reply
    for fragment in fragments:
        assert fragment in reply[0], reply
        assert fragment in text, text
    assert "Traceback" not in text


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_sigint_and_sigterm_stop_every_node_cleanly_and_the_bag_is_closed(tmp_path: Path) -> None:
    from mcap.reader import make_reader

    from baja_sim.bag.reader import topic_summary

    bag = tmp_path / "bag"
    run = GraphRun(bag=bag, scenario="ride", mode="lockstep", duration_s=120.0)
    mon_file = tmp_path / "monitor.jsonl"
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.group.python("monitor", [*MONITOR, str(mon_file), "200"])
        graph.start()
        wait_for(lambda: len(currents(rows(mon_file))) >= 100, 120, "100 commands")
        sigs = {
            "vehicle_simulator": signal.SIGTERM,
            "sensor_emulator": signal.SIGINT,
            "control_stack": signal.SIGTERM,
            "recorder": signal.SIGTERM,
        }
        assert set(sigs) == set(run.processes)
        for node, sig in sigs.items():
            os.kill(graph.procs[node].pid, sig)
            if node == "control_stack":
                graph.procs[node].wait(timeout=20)  # the recorder must still be there for its last command
        codes = {node: graph.procs[node].wait(timeout=20) for node in sigs}
        logs = {node: graph.log(node) for node in sigs}
    assert codes == dict.fromkeys(sigs, 0), "\n".join(f"{n}: {codes[n]}\n{t[-1500:]}" for n, t in logs.items())
    assert "bag closed" in logs["recorder"]
    counts = {t: v["count"] for t, v in topic_summary(bag).items()}
    assert counts["/control/damper_current"] >= 100
    # SIGTERM: the damper controller's last command is the fail-safe, not the last nominal current
    from baja_msgs.msg import DamperCurrentCommand
    from baja_sim.bag.reader import read_messages

    last = [m.msg for m in read_messages(bag, ["/control/damper_current"])][-1]
    assert last.failsafe_state == DamperCurrentCommand.STATE_FAILSAFE_SHUTDOWN
    assert list(last.current_a) == [0.0, 0.0, 0.0, 0.0]
    (mcap_file,) = bag.glob("*.mcap")
    with open(mcap_file, "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary is not None and summary.statistics.message_count == sum(counts.values())


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_parameters_carry_units_and_invalid_updates_are_rejected_with_a_reason(tmp_path: Path) -> None:
    import subprocess

    with ProcessGroup(tmp_path / "logs") as group:
        group.python("damper_controller", ["-m", "baja_control.nodes.damper_controller"], env=ros_env())
        out = subprocess.run(
            [
                sys.executable,
                str(HERE / "param_client.py"),
                "damper_controller",
                "watchdog.stale_timeout_s",
                "-1.0",
                "watchdog.fail_safe_mode",
                "sporty",
                "watchdog.stale_timeout_s",
                "0.04",
            ],
            capture_output=True,
            text=True,
            timeout=90,
            env=ros_env(),
        )
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    desc = result["descriptors"][0]
    assert desc.startswith("[s]") and "source:" in desc  # unit and source in the descriptor
    low, mode, valid = result["results"]
    assert not low["successful"] and "out of range" in low["reason"].lower() and "-1.0" in low["reason"]
    assert not mode["successful"] and "sporty" in mode["reason"] and "fail_safe_mode" in mode["reason"]
    # A valid value is taken by the unconfigured node: its configure applies it (refused once
    # configured: test/ros/test_runtime_params.py).
    assert valid["successful"], valid


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_a_sample_stamped_an_hour_ahead_is_rejected_and_control_goes_on(tmp_path: Path) -> None:
    """One future stamp must not stop control for good (every later sample looking late, the
    watchdog re-armed forever): it is rejected, counted and reported; control continues."""
    run = GraphRun(bag=tmp_path / "bag", scenario="ride", mode="realtime")
    mon_file = tmp_path / "monitor.jsonl"
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.group.python("monitor", [*MONITOR, str(mon_file), "120"])
        graph.start(("control_stack",))
        injector = graph.group.python("injector", [INJECTOR, "good:150,future:1,good:150", "90"])
        assert injector.wait(timeout=120) == 0, graph.log("injector")
        future = json.loads(graph.log("injector").split("bad_stamps=")[1].splitlines()[0])

        def status_after_the_last_demand() -> bool:  # it counts every cycle the monitor heard
            log = rows(mon_file)
            last = max(r["recv"] for r in log if r["topic"] == "demand")
            return any(r["topic"] == "system_status" and r["recv"] > last + 1.0 for r in log)

        wait_for(status_after_the_last_demand, 10, "a status after the last demand")
        graph.stop_all()
    log = rows(mon_file)
    demands = [r for r in log if r["topic"] == "demand"]
    cur = currents(log)
    assert len(future) == 1 and all(abs(r["stamp"] - future[0]) > 1.0 for r in demands + cur)
    # the good samples after the future one: stamped after it was sent (the injector stamps it
    # an hour ahead of its wall clock); counted by stamp, not as the monitor's 151st demand on,
    # since on a loaded machine the monitor may miss some of the first 150
    sent_s = future[0] - 3600.0
    after = [r for r in cur if r["state"] == 0 and r["stamp"] > sent_s]
    assert len(after) >= 120  # the 150 good samples after the future one are answered
    status = [r for r in log if r["topic"] == "system_status"]
    # one sample rejected, and a cycle for every other one the controller took: each demand the
    # monitor heard is one, at most the 300 good samples sent (its best-effort, depth-10 sensor
    # subscription drops samples while a loaded machine holds it off longer than 10 periods)
    assert status[-1]["rejected"] == 1 and len(demands) <= status[-1]["cycles"] <= 300, (len(demands), status[-1])


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_killed_controller_leaves_the_plant_on_its_own_safe_command(tmp_path: Path) -> None:
    """SIGKILL gives the damper controller no chance to command anything: the simulated plant,
    like the real current-driver board, falls back to its safe command after its timeout."""
    run = GraphRun(bag=tmp_path / "bag", scenario="ride", mode="realtime", duration_s=8.0, damper="model")
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.start()
        wait_for(lambda: "running ride" in graph.log("vehicle_simulator"), 120, "the simulation to start")
        time.sleep(3.0)
        before = graph.log("vehicle_simulator").count("the plant falls back to its safe command")
        os.kill(graph.procs["control_stack"].pid, signal.SIGKILL)
        assert graph.procs["vehicle_simulator"].wait(timeout=60) == 0
        sim_log = graph.log("vehicle_simulator")
        graph.stop_all()
        report = yaml.safe_load((tmp_path / "run" / "simulator_report.yaml").read_text())
    after = sim_log.count("the plant falls back to its safe command")
    assert after == before + 1, sim_log[-2000:]  # once after the kill, and it stays safe
    assert report["plant_timeouts"] == after


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_a_sensor_clock_running_ahead_does_not_delay_the_failsafe(tmp_path: Path) -> None:
    """Samples stamped 40 ms ahead (within the tolerance, accepted): when they stop, the
    fail-safe follows the last receipt by the watchdog timeout (35 ms), not by the timeout
    plus the clock's lead (75 ms), because freshness is judged on the receiver's clock too."""
    run = GraphRun(bag=tmp_path / "bag", scenario="ride", mode="realtime")
    mon_file = tmp_path / "monitor.jsonl"
    with GraphProcesses(run, tmp_path / "run") as graph:
        graph.group.python("monitor", [*MONITOR, str(mon_file), "120"])
        graph.start(("control_stack",))
        injector = graph.group.python("injector", [INJECTOR, "ahead:300", "90"])
        assert injector.wait(timeout=120) == 0, graph.log("injector")
        time.sleep(1.0)
        graph.stop_all()
    log = rows(mon_file)
    cur = currents(log)
    nominal = [r for r in cur if r["state"] == 0]
    assert len(nominal) >= 250
    last_sample = max(r["recv"] for r in log if r["topic"] == "sample")
    first_fs = next(r for r in cur if r["state"] == 1 and r["recv"] > last_sample)
    delay_s = first_fs["recv"] - last_sample
    print(f"fail-safe {delay_s * 1e3:.1f} ms after the last sample (stamps 40 ms ahead)")
    assert 0.030 <= delay_s <= 0.060, delay_s
