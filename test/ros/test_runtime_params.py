"""Runtime parameters over the real parameter services, on the control stack as a process:
``use_sim_time`` and the parameters configure reads are refused while the damper controller
is active; the system controller's gains are refused while the dampers are commanded, taken
(validated as the file is, logged) once the damper controller is deactivated, and the
structural parameters are read-only. Bounded in time, every process stopped by PID."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CONTROL_YAML = str(REPO / "config" / "control.yaml")


def _lifecycle(processes: ProcessGroup, name: str, transitions: str) -> None:
    p = processes.python(
        name,
        [
            "-m",
            "baja_control.nodes.lifecycle_manager",
            "damper_controller",
            "--transitions",
            transitions,
            "--timeout",
            "40",
        ],
    )
    assert p.wait(timeout=60) == 0, processes.log(name) + processes.log("stack")


def _set(processes: ProcessGroup, name: str, node: str, *pairs: str) -> list[dict[str, Any]]:
    p = processes.python(name, [str(HERE / "param_client.py"), node, *pairs])
    assert p.wait(timeout=90) == 0, processes.log(name)
    return json.loads(processes.log(name).strip().splitlines()[-1])["results"]


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_use_sim_time_is_refused_while_active_and_gains_change_through_deactivate_set_activate(
    processes: ProcessGroup,
) -> None:
    import threading

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from baja_control.graph.topics import SYSTEM_STATUS
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import ControllerStatus

    processes.python("stack", ["-m", "baja_control.nodes.control_stack", "--ros-args", "--params-file", CONTROL_YAML])
    # control/system_status, as the recorder takes it: the tuning must be on it (so in the bag)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    status: list[str] = []
    listener = rclpy.create_node("status_listener", context=ctx)
    listener.create_subscription(
        ControllerStatus, SYSTEM_STATUS.name, lambda m: status.append(m.message), qos_for(SYSTEM_STATUS)
    )
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(listener)
    spinner = threading.Thread(target=ex.spin, daemon=True)
    spinner.start()
    try:
        _walk(processes)
    finally:
        ex.shutdown()
        listener.destroy_node()
        rclpy.shutdown(context=ctx)
        spinner.join(timeout=5.0)
    tuned = [m for m in status if m.startswith("tuned: law.gain_nspm = 1500.0 (was ")]
    assert tuned, status[-5:]


def _walk(processes: ProcessGroup) -> None:
    _lifecycle(processes, "up", "configure,activate")

    sim, timeout = _set(
        processes, "set1", "damper_controller", "use_sim_time", "true", "watchdog.stale_timeout_s", "0.04"
    )
    assert not sim["successful"] and "use_sim_time" in sim["reason"] and "active" in sim["reason"], sim
    assert not timeout["successful"] and "configure" in timeout["reason"], timeout

    gain, fixed = _set(
        processes, "set2", "system_controller", "law.gain_nspm", "1500.0", "graph.sync_tolerance_s", "0.001"
    )
    assert not gain["successful"] and "deactivate" in gain["reason"], gain
    assert not fixed["successful"] and "read-only" in fixed["reason"], fixed

    _lifecycle(processes, "down", "deactivate")
    ok, bad = _set(processes, "set3", "system_controller", "law.gain_nspm", "1500.0", "law.gain_nspm", "-5.0")
    assert ok["successful"], ok
    assert not bad["successful"] and "-5.0" in bad["reason"] and "gain_nspm" in bad["reason"], bad
    _lifecycle(processes, "again", "activate")
    (sim_again,) = _set(processes, "set4", "damper_controller", "use_sim_time", "true")
    assert not sim_again["successful"], sim_again

    log = processes.log("stack")
    assert "parameters changed: law.gain_nspm = 1500.0 (was " in log, log[-3000:]
    # the damper controller kept its own clock: it is still on the system clock (no demand
    # "stamped 1.8e9 s ahead")
    assert "ahead of this node's clock" not in log
