"""The managed (lifecycle) nodes as processes, walked through their transitions with the
lifecycle services (``~/change_state``, ``~/get_state``) while they are fed: what each state
commands (unconfigured: nothing; inactive: the configured fail-safe; active: the commanded
currents), a configure that fails on a bad parameter, and the measured coils of
``damper/feedback`` in the damper controller's current limit. Bounded in time, every
process stopped by PID (ProcessGroup)."""

from __future__ import annotations

import json
import sys
import uuid
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(HERE))
import lifecycle_probe as probe  # noqa: E402 - the probe's demand and feedback constants

PROBE = str(HERE / "lifecycle_probe.py")
CONTROL_YAML = REPO / "config" / "control.yaml"
CAN_YAML = str(REPO / "config" / "can.yaml")
SHUTDOWN = 4  # DamperCurrentCommand.STATE_FAILSAFE_SHUTDOWN
NOMINAL = 0
HOLD_S = 0.8
#: What each step leaves the node in.
WALK = [
    ("none", "unconfigured"),
    ("configure", "inactive"),
    ("activate", "active"),
    ("hot", "active"),
    ("deactivate", "inactive"),
    ("activate", "active"),
    ("shutdown", "finalized"),
]
#: The fail-safe of the controller for this test: a fixed 'handling' current (not 0 A, so an
#: inactive node's commands cannot be mistaken for a zero demand's).
HANDLING_A = 0.5
#: The driver's fail-safe current for this test [A] (not 0 A, for the same reason).
DRIVER_FAILSAFE_A = 0.3


def _rows(r: dict[str, Any], k: int, settle_s: float = 0.15) -> list[dict[str, Any]]:
    """Messages received in step ``k``, after ``settle_s`` (a transition's last messages in flight)."""
    step = r["steps"][k]
    return [x for x in r["rows"] if step["t"] + settle_s <= x["t"] < step["t_end"]]


def _offline_current() -> tuple[np.ndarray, np.ndarray]:
    """The controller core's current and limit for the probe's demand (the same parameter file)."""
    from baja_control.damper_controller import DamperControllerParams, DamperDemand
    from baja_control.graph.chain import build_chain
    from baja_control.graph.node_params import DamperControllerNodeParams
    from baja_control.params import load_params
    from baja_control.vehicle import load_vehicle_description

    params = load_params(CONTROL_YAML, DamperControllerNodeParams, "damper_controller")
    chain = build_chain(
        load_vehicle_description(params.graph.vehicle_file, ""), damper=params.narrow(DamperControllerParams)
    )
    cmd = chain.damper.step(
        DamperDemand(
            time_s=0.0,
            stamp_s=0.0,
            force_n=np.array(probe.FORCE_N),
            velocity_mps=np.array(probe.VELOCITY_MPS),
            selector=np.zeros(4),
        )
    )
    return np.asarray(cmd.current_a), np.asarray(cmd.current_limit_a)


def _walk(processes: ProcessGroup, tmp_path: Path, mode: str) -> dict[str, Any]:
    out = tmp_path / f"{mode}.json"
    plan = ",".join(f"{step}:{HOLD_S}" for step, _ in WALK)
    p = processes.python("probe", [PROBE, str(out), mode, plan, "60"])
    assert p.wait(timeout=120) == 0, processes.log("probe") + processes.log("node")
    r = json.loads(out.read_text())
    assert [(s["step"], s["state"]) for s in r["steps"]] == WALK, (r["steps"], processes.log("node"))
    assert all(s["success"] in (None, True) for s in r["steps"]), r["steps"]
    return r


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_damper_controller_walks_its_transitions_and_commands_what_each_state_asks(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    node = processes.python(
        "node",
        [
            "-m",
            "baja_control.nodes.damper_controller",
            "--ros-args",
            "--params-file",
            str(CONTROL_YAML),
            "-p",
            "watchdog.fail_safe_mode:=handling",
            "-p",
            f"watchdog.handling_current_a:={HANDLING_A}",
            # 0.2 s (35 ms on the car): a pause of this busy 2-core machine between two demands
            # must not read as a lost demand here; the watchdog has its own tests
            "-p",
            "watchdog.stale_timeout_s:=0.2",
        ],
    )
    r = _walk(processes, tmp_path, "controller")
    assert node.poll() is None, processes.log("node")  # finalized, still up until stopped
    assert ProcessGroup.stop(node) == 0, processes.log("node")
    expected, model_limit = _offline_current()
    assert expected[1] > 1.7  # FR asks for more than a hot coil can carry (the "hot" step below)

    # unconfigured: nothing commanded (the driver holds its own power-on safe current)
    assert not [x for x in r["rows"] if x["t"] < r["steps"][1]["t"]]
    for k, (step, state) in enumerate(WALK[1:], start=1):
        rows = _rows(r, k)
        if state == "inactive":  # every demand answered with the handling fail-safe, state SHUTDOWN
            assert len(rows) >= 30, (step, len(rows))
            assert all(x["state"] == SHUTDOWN and x["current"] == [HANDLING_A] * 4 for x in rows), (step, rows[:3])
        elif step == "activate":  # the core's currents for the demand
            assert len(rows) >= 30, (step, len(rows))
            assert all(x["state"] == NOMINAL for x in rows), (step, {x["state"] for x in rows})
            assert np.allclose([x["current"] for x in rows], expected, atol=1e-9), (rows[-1], expected)
            assert np.allclose([x["limit"] for x in rows], model_limit), rows[-1]
    # the deactivation and the shutdown each command the fail-safe (at most one nominal
    # command of an earlier demand still in flight before it), and nothing nominal follows
    for k in (4, 6):
        rows = [x for x in r["rows"] if r["steps"][k]["t"] <= x["t"] < r["steps"][k]["t_end"]]
        first = next(i for i, x in enumerate(rows) if x["state"] == SHUTDOWN)
        assert first <= 1 and all(x["state"] == SHUTDOWN and x["current"] == [HANDLING_A] * 4 for x in rows[first:]), (
            rows[:4]
        )
    # finalized: only the shutdown's own fail-safe, the later demands unanswered
    after = [x for x in r["rows"] if x["t"] >= r["steps"][6]["t"] and x["state"] == SHUTDOWN]
    assert len(after) == 1, after

    # measured hot coils (damper/feedback): the limit is the supply over the measured
    # resistance where it is valid, the model's elsewhere; FR's current is lowered to it
    hot = list(_rows(r, 3, settle_s=0.3))
    assert len(hot) >= 20
    v_over_r = probe.HOT_SUPPLY_V / np.array(probe.HOT_OHM)
    want = np.where(probe.HOT_VALID, np.minimum(model_limit, v_over_r), model_limit)
    assert want[1] == pytest.approx(1.6) and want[2] == model_limit[2]
    assert np.allclose([x["limit"] for x in hot], want, atol=1e-12), hot[-1]
    assert np.allclose([x["current"] for x in hot], np.minimum(expected, want), atol=1e-9), hot[-1]
    # without fresh feedback the model's limit again (the next active step)
    assert np.allclose(_rows(r, 5, settle_s=0.4)[-1]["limit"], model_limit)


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_damper_driver_walks_its_transitions_and_sends_what_each_state_asks(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    node = processes.python(
        "node",
        [
            "-m",
            "baja_sim.sim_nodes.damper_driver_sim",
            "--ros-args",
            "--params-file",
            CAN_YAML,
            "-p",
            f"bus.channel:={channel}",
            "-p",
            f"fail_safe_current_a:={DRIVER_FAILSAFE_A}",
            "-p",
            "board_timeout_s:=0.5",
            "-p",
            "feedback_timeout_s:=0.5",
            "-p",
            "command_timeout_s:=0.2",
        ],
    )
    r = _walk(processes, tmp_path, "driver")
    assert ProcessGroup.stop(node) == 0, processes.log("node")
    # unconfigured: no bus, no feedback
    assert not [x for x in r["rows"] if x["t"] < r["steps"][1]["t"]]
    for k, (step, state) in enumerate(WALK[1:6], start=1):
        rows = _rows(r, k, settle_s=0.4)  # the simulated coils follow within 15 ms; the board's status at 100 Hz
        assert rows, step
        want = [DRIVER_FAILSAFE_A] * 4 if state == "inactive" else probe.COMMAND_A
        assert np.allclose(rows[-1]["commanded"], want, atol=5e-4), (step, rows[-1])
        assert np.allclose(rows[-1]["measured"], want, atol=0.0021), (step, rows[-1])
    log = processes.log("node")
    assert "deactivated: fail-safe 0.3 A sent" in log and "shut down (finalized)" in log, log


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_a_bad_parameter_fails_the_configure_and_the_node_stays_unconfigured(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    node = processes.python(
        "node",
        [
            "-m",
            "baja_control.nodes.damper_controller",
            "--ros-args",
            "--params-file",
            str(CONTROL_YAML),
            "-p",
            "watchdog.stale_timeout_s:=-0.5",
        ],
    )
    out = tmp_path / "bad.json"
    p = processes.python("probe", [PROBE, str(out), "controller", f"configure:{HOLD_S}", "60"])
    assert p.wait(timeout=90) == 0, processes.log("probe") + processes.log("node")
    r = json.loads(out.read_text())
    assert r["steps"] == [{**r["steps"][0], "step": "configure", "success": False, "state": "unconfigured"}]
    assert not r["rows"]  # nothing commanded
    assert node.poll() is None
    assert ProcessGroup.stop(node) == 0
    errors = [ln for ln in processes.log("node").splitlines() if "configure failed" in ln]
    assert len(errors) == 1 and "watchdog.stale_timeout_s" in errors[0] and "-0.5" in errors[0], errors


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_baja_graph_run_ends_with_one_line_when_the_damper_controller_fails_to_configure(tmp_path: Path) -> None:
    import subprocess

    from baja_sim.process_group import ros_env

    bad = tmp_path / "bad.yaml"
    bad.write_text("/**/damper_controller:\n  ros__parameters:\n    watchdog:\n      stale_timeout_s: 500.0\n")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "baja_sim.cli.main",
            "graph",
            "run",
            "--duration-s",
            "1",
            "--out",
            str(tmp_path / "bag"),
            "--params-file",
            str(bad),
        ],
        capture_output=True,
        text=True,
        timeout=150,
        env=ros_env(),
    )
    errors = [ln for ln in out.stderr.splitlines() if "error" in ln]
    assert out.returncode != 0 and len(errors) == 1, out.stderr[-3000:]
    assert errors[0].startswith("baja graph run: error: graph: /damper_controller: configure failed: "), errors
    assert "watchdog.stale_timeout_s" in errors[0] and "500.0" in errors[0] and "out of range" in errors[0], errors
    assert "Traceback" not in out.stderr
