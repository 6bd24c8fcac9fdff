"""The launch files run as ``ros2 launch`` runs them (the launch Python API in a child
process, test/ros/launch_runner.py), against an ament prefix that lists this checkout as
the package ``baja`` (executables in ``lib/baja`` starting ``python -m <module>``, the
``config`` directory in ``share/baja``):

- ``record:=false`` starts the simulated graph without waiting for a recorder (the
  simulator does not run into its start-up timeout);
- the simulator's exit ends the launch, every process with it;
- a killed damper_driver is respawned and configured and activated again;
- ``namespace`` puts the nodes and topics under it, ``log_level`` reaches every node.

Needs ``launch`` and ``launch_ros`` (a ROS 2 Jazzy install; skipped without them). Bounded
in time; every process started is stopped by PID.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup, ros_env
from baja_sim.testing.runner_watch import pid_alive as _alive

pytest.importorskip("launch_ros", reason="the launch tests need launch and launch_ros (ROS 2 Jazzy)")

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
RUNNER = str(HERE / "launch_runner.py")
SIM_LAUNCH = str(REPO / "launch" / "baja_sim.launch.py")
VEHICLE_LAUNCH = str(REPO / "launch" / "baja_vehicle.launch.py")
STARTED = re.compile(r"\[INFO\] \[([a-z_]+)-(\d+)\]: process started with pid \[(\d+)\]")


@pytest.fixture(scope="module")
def prefix(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An ament prefix with this checkout as the package ``baja``."""
    import ast

    tree = ast.parse((REPO / "setup.py").read_text())
    (nodes,) = [n.value for n in tree.body if isinstance(n, ast.AnnAssign) and getattr(n.target, "id", "") == "NODES"]
    NODES = ast.literal_eval(nodes)  # the executables setup.py declares
    root = tmp_path_factory.mktemp("prefix")
    (root / "share" / "ament_index" / "resource_index" / "packages").mkdir(parents=True)
    (root / "share" / "ament_index" / "resource_index" / "packages" / "baja").write_text("")
    (root / "share" / "baja").mkdir(parents=True)
    (root / "share" / "baja" / "config").symlink_to(REPO / "config")
    lib = root / "lib" / "baja"
    lib.mkdir(parents=True)
    for name, target in NODES.items():
        exe = lib / name
        exe.write_text(f'#!/bin/sh\nexec {sys.executable} -m {target.split(":")[0]} "$@"\n')
        exe.chmod(0o755)
    return root


@pytest.fixture
def launches(
    tmp_path: Path, prefix: Path
) -> Iterator[Callable[..., tuple[subprocess.Popen[bytes], Callable[[], str]]]]:
    group = ProcessGroup(tmp_path / "logs")
    started: list[Callable[[], str]] = []
    env = ros_env({"AMENT_PREFIX_PATH": f"{prefix}:{Path(sys.executable).parents[1]}", "PYTHONUNBUFFERED": "1"})

    def start(launch_file: str, *args: str) -> tuple[subprocess.Popen[bytes], Callable[[], str]]:
        name = f"launch{len(started)}"
        proc = group.python(name, [RUNNER, launch_file, *args], env=env, cwd=tmp_path)
        started.append(lambda: group.log(name))
        return proc, started[-1]

    try:
        yield start
    finally:
        group.close()
        for log in started:  # every process the launches started, by PID, whatever happened
            for pid in pids(log()).values():
                for p in pid:
                    _kill(p)


def pids(log: str) -> dict[str, list[int]]:
    """Executable -> the PIDs it was started with, in order (respawns append)."""
    out: dict[str, list[int]] = {}
    for exe, _n, pid in STARTED.findall(log):
        out.setdefault(exe, []).append(int(pid))
    return out


def _kill(pid: int) -> None:
    if _alive(pid):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def wait_for(
    log: Callable[[], str], what: str | re.Pattern[str], timeout_s: float, proc: subprocess.Popen[bytes]
) -> str:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        text = log()
        if what.search(text) if isinstance(what, re.Pattern) else what in text:
            return text
        if proc.poll() is not None:
            break
        time.sleep(0.2)
    raise AssertionError(f"{what!r} not seen within {timeout_s} s (launch exit {proc.poll()}):\n{log()[-4000:]}")


def _stamp(line_pattern: str, text: str) -> float:
    """The ROS log stamp [s] of the first line matching ``line_pattern``."""
    m = re.search(r"\[(\d+\.\d+)\] \[[^\]]*\]: " + line_pattern, text)
    assert m, line_pattern
    return float(m.group(1))


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_record_false_starts_the_simulated_graph_without_waiting_for_a_recorder(launches) -> None:
    proc, log = launches(SIM_LAUNCH, "record:=false", "mode:=lockstep")
    wait_for(log, re.compile(r"\[vehicle_simulator-\d+\]: process started"), 180, proc)
    t_started = time.time()  # (polled every 0.2 s: at most that late)
    text = wait_for(log, "running ride", 120, proc)
    started = pids(text)
    assert "recorder" not in started and {"control_stack", "sensor_emulator", "vehicle_simulator"} <= set(started)
    assert "lifecycle_manager: /damper_controller active" in text
    # the simulator found every subscriber it waits for: no start-up timeout, and it ran well
    # within its own start-up timeout (30 s, graph.yaml) of its start
    assert "starting before the whole graph was discovered" not in text
    from baja_sim.desk_graph.bringup import required_subscribers

    assert "sim/state:1" in ",".join(
        required_subscribers(
            [REPO / "config" / "vehicle.yaml", REPO / "config" / "control.yaml", REPO / "config" / "graph.yaml"], True
        )
    )
    waited = _stamp("running ride", text) - t_started
    print(f"simulator: running {waited:.1f} s after its start (start-up timeout 30 s)")
    assert waited < 0.5 * 30.0, waited
    assert ProcessGroup.stop(proc, timeout_s=20.0) is not None
    assert not [p for ps in started.values() for p in ps if _alive(p)]


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_the_simulators_exit_ends_the_launch_and_every_process(launches, tmp_path: Path) -> None:
    proc, log = launches(SIM_LAUNCH, "mode:=lockstep", f"bag:={tmp_path / 'bag'}")
    text = wait_for(log, "running ride", 180, proc)
    started = pids(text)
    assert {"recorder", "control_stack", "sensor_emulator", "vehicle_simulator"} <= set(started)
    os.kill(started["vehicle_simulator"][0], signal.SIGKILL)
    code = proc.wait(timeout=60)  # the launch ends by itself
    text = log()
    assert "process[vehicle_simulator-" in text and "shutting down launched system" in text, text[-3000:]
    assert not [p for ps in started.values() for p in ps if _alive(p)], text[-3000:]
    print(f"launch exit code {code}")


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_a_killed_damper_driver_is_respawned_and_brought_up_again(launches, tmp_path: Path) -> None:
    can = tmp_path / "can.yaml"
    can.write_text((REPO / "config" / "can.yaml").read_text().replace("interface: socketcan", "interface: virtual"))
    proc, log = launches(VEHICLE_LAUNCH, "record:=false", "realtime:=false", f"can_params:={can}")
    text = wait_for(log, "lifecycle_manager: /damper_driver active", 120, proc)
    wait_for(log, "lifecycle_manager: /damper_controller active", 120, proc)
    first = pids(text)["damper_driver"][0]
    os.kill(first, signal.SIGKILL)
    text = wait_for(log, re.compile(r"(?s)damper_driver active.*damper_driver active"), 90, proc)
    again = pids(text)["damper_driver"]
    assert len(again) == 2 and again[0] == first and not _alive(first) and _alive(again[1]), again
    assert proc.poll() is None  # the launch goes on: the driver is not required, it is respawned
    started = pids(log())
    assert ProcessGroup.stop(proc, timeout_s=20.0) is not None
    assert not [p for ps in started.values() for p in ps if _alive(p)]


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_namespace_and_log_level_reach_every_node(launches, tmp_path: Path) -> None:
    can = tmp_path / "can.yaml"
    can.write_text((REPO / "config" / "can.yaml").read_text().replace("interface: socketcan", "interface: virtual"))
    proc, log = launches(
        VEHICLE_LAUNCH, "record:=false", "realtime:=false", f"can_params:={can}", "namespace:=car7", "log_level:=warn"
    )
    wait_for(log, "lifecycle_manager: /car7/damper_driver active", 120, proc)
    text = wait_for(log, "lifecycle_manager: /car7/damper_controller active", 120, proc)
    topics = ("control/damper_current", "control/force_demand", "damper/feedback", "control/damper_status")
    lister = subprocess.run(
        [
            sys.executable,
            "-c",
            (
                "import json, sys, time, rclpy\n"
                "want = set(sys.argv[1:])\n"
                "rclpy.init(); n = rclpy.create_node('topic_lister'); end = time.monotonic() + 30\n"
                "while time.monotonic() < end:\n"
                "    rclpy.spin_once(n, timeout_sec=0.2); names = [t for t, _ in n.get_topic_names_and_types()]\n"
                "    if want <= set(names): break\n"
                "print(json.dumps(sorted(names)))\n"
            ),
            *(f"/car7/{t}" for t in topics),
        ],
        capture_output=True,
        text=True,
        timeout=60,
        env=ros_env(),
    )
    names = json.loads(lister.stdout.strip().splitlines()[-1])
    for topic in topics:
        assert f"/car7/{topic}" in names and f"/{topic}" not in names, (topic, names)
    # log_level:=warn: the nodes' INFO lines (their "ready" and "configured") are not printed
    assert "[INFO] [" not in "".join(ln for ln in text.splitlines() if "car7.damper" in ln), text[-3000:]
    started = pids(text)
    assert ProcessGroup.stop(proc, timeout_s=20.0) is not None
    assert not [p for ps in started.values() for p in ps if _alive(p)]


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_live_view_starts_only_when_asked_on_loopback(launches, tmp_path: Path) -> None:
    can = tmp_path / "can.yaml"
    can.write_text((REPO / "config" / "can.yaml").read_text().replace("interface: socketcan", "interface: virtual"))
    proc, log = launches(
        VEHICLE_LAUNCH, "record:=false", "realtime:=false", f"can_params:={can}", "live_view:=true", "live_view_port:=0"
    )
    text = wait_for(log, re.compile(r"live view on ws://127\.0\.0\.1:\d+: \d+ channels"), 120, proc)
    started = pids(text)
    assert "live_view" in started, text[-3000:]
    assert "not loopback" not in text  # bound to loopback by default (no network warning)
    assert ProcessGroup.stop(proc, timeout_s=20.0) is not None
    assert not [p for ps in started.values() for p in ps if _alive(p)]
    # without the argument (the default), no live view process
    proc, log = launches(VEHICLE_LAUNCH, "record:=false", "realtime:=false", f"can_params:={can}")
    text = wait_for(log, "lifecycle_manager: /damper_controller active", 120, proc)
    started = pids(text)
    assert "live_view" not in started and "control_stack" in started
    assert ProcessGroup.stop(proc, timeout_s=20.0) is not None
    assert not [p for ps in started.values() for p in ps if _alive(p)]
