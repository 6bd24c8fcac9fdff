"""The damper_driver node as a process, on python-can's in-process virtual bus: against the
simulated board in the same process (damper_driver_sim: commands reach the coils, a stop of
the commands gives the fail-safe with a /diagnostics ERROR naming the cause, commands
again recover), and with no board at all (BOARD_MISSING reported). Bounded in time, every
process stopped by PID (ProcessGroup)."""

from __future__ import annotations

import json
import uuid
from pathlib import Path

import numpy as np
import pytest

from baja_control.drivers.damper_can import DriverState
from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PROBE = str(HERE / "damper_driver_probe.py")
CAN_YAML = str(REPO / "config" / "can.yaml")
ERROR = 2
COMMAND = [1.2, 0.4, 2.0, 0.0]
AGAIN = [0.5, 0.5, 0.5, 0.5]


#: The timeouts' values are tested on a stepped clock (test/unit/drivers). Here, on a loaded
#: 2-core machine, a process can pause for tens of ms (the simulated board's thread with the
#: driver, or the probe publishing the commands), which must not read as a fault: longer
#: timeouts for this test.
RELAXED = ["-p", "board_timeout_s:=0.5", "-p", "feedback_timeout_s:=0.5", "-p", "command_timeout_s:=0.2"]
COMMAND_TIMEOUT_S = 0.2


def _node_args(module: str, channel: str) -> list[str]:
    # bus.interface stays config/can.yaml's socketcan: the simulated board's variant is always in-process
    return ["-m", module, "--ros-args", "--params-file", CAN_YAML, "-p", f"bus.channel:={channel}", *RELAXED]


def _bring_up(processes: ProcessGroup, node: str = "damper_driver") -> None:
    """Configure and activate the managed driver node, as the launch files do."""
    manager = processes.python("lifecycle", ["-m", "baja_control.nodes.lifecycle_manager", node, "--timeout", "40"])
    assert manager.wait(timeout=60) == 0, processes.log("lifecycle") + processes.log("driver")


def _phase_rows(r: dict, k: int, rows: str = "feedback") -> list[dict]:
    start = r["phases"][k]["t"]
    end = r["phases"][k + 1]["t"] if k + 1 < len(r["phases"]) else float("inf")
    return [x for x in r[rows] if start <= x["t"] < end]


def test_driver_states_are_the_messages_constants():
    from baja_msgs.msg import DamperFeedback

    for state in DriverState:
        assert getattr(DamperFeedback, f"STATE_{state.name}") == int(state)


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_commands_reach_the_simulated_board_a_stop_gives_the_failsafe_and_commands_recover(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    node = processes.python("driver", _node_args("baja_sim.sim_nodes.damper_driver_sim", channel))
    _bring_up(processes)
    out = tmp_path / "probe.json"
    plan = f"{'/'.join(map(str, COMMAND))}:1.0,none:0.8,{'/'.join(map(str, AGAIN))}:0.8"
    probe = processes.python("probe", [PROBE, str(out), plan, "40"])
    assert probe.wait(timeout=90) == 0, processes.log("probe") + processes.log("driver")
    assert ProcessGroup.stop(node) == 0, processes.log("driver")
    r = json.loads(out.read_text())
    log = processes.log("driver")
    assert "ready: virtual/" in log and "simulated board on virtual/" in log

    # 1. commanding: the board follows, the driver is OK (the last feedback of the phase)
    nominal = _phase_rows(r, 0)
    assert nominal, "no feedback while commanding"
    last = nominal[-1]
    assert last["state"] == DriverState.OK, [
        (round(x["t"] - nominal[0]["t"], 3), x["state"], x["reason"]) for x in nominal if x["state"] != DriverState.OK
    ]
    assert np.allclose(last["commanded"], COMMAND, atol=0.0005)
    assert np.allclose(last["measured"], COMMAND, atol=0.0021), last["measured"]
    # the coils heat with their current (I^2, 30 s thermal constant): 0 A stays at 5 ohm, 2 A is warmest
    r_fl, _, r_rl, r_rr = last["resistance"]
    assert r_rr == pytest.approx(5.0, abs=0.026) and r_rl > r_fl > r_rr and r_rl < 5.5
    assert np.allclose(last["temperature"], 25.0 + (np.array(last["resistance"]) - 5.0) * 46.0 / 2.0)
    assert last["supply"] == pytest.approx(12.0, abs=0.05)
    assert last["bad"] == 0

    # 2. no commands: COMMAND_STALE, the fail-safe (0 A) commanded and reached, ERROR naming it
    stopped = _phase_rows(r, 1)
    stale = [x for x in stopped if x["state"] == DriverState.COMMAND_STALE]
    assert stale, [(x["state"], x["reason"]) for x in stopped]
    assert "command stale" in stale[0]["reason"]
    t_last_cmd = r["phases"][0]["published"][-1]
    first_stale_s = stale[0]["t"] - t_last_cmd
    assert COMMAND_TIMEOUT_S - 0.02 < first_stale_s < COMMAND_TIMEOUT_S + 0.3, first_stale_s
    assert stopped[-1]["state"] == DriverState.COMMAND_STALE, stopped[-1]
    assert np.allclose(stopped[-1]["commanded"], 0.0) and max(stopped[-1]["measured"]) <= 0.002
    errors = [d for d in _phase_rows(r, 1, "diagnostics") if d["level"] == ERROR]
    assert errors and "COMMAND_STALE" in errors[-1]["message"] and "fail-safe 0.0 A" in errors[-1]["message"]

    # 3. commands again: OK at once (no hold for a fresh command), the board follows
    again = _phase_rows(r, 2)
    assert again and again[-1]["state"] == DriverState.OK, [(x["state"], x["reason"]) for x in again[-5:]]
    assert np.allclose(again[-1]["measured"], AGAIN, atol=0.0021)
    assert _phase_rows(r, 2, "diagnostics")[-1]["level"] == 0


@pytest.mark.ros
@pytest.mark.timeout(90)
@pytest.mark.parametrize(
    "bus_args, state, reason, message",
    [
        (
            ["-p", "bus.interface:=virtual"],
            DriverState.BOARD_MISSING,
            "board missing: no frame from the board yet",
            "BOARD_MISSING: board missing",
        ),
        # a SocketCAN link that is not there (not up yet at boot): the node stays up, retries, reports it
        (
            ["-p", "bus.interface:=socketcan", "-p", "bus.channel:=nosuchcan0"],
            DriverState.BUS_OFF,
            "bus-off: parameters 'bus.interface' = 'socketcan', 'bus.channel' = 'nosuchcan0': cannot open the CAN bus",
            "BUS_OFF: bus-off: parameters",
        ),
    ],
)
def test_no_board_or_no_bus_is_reported_and_the_failsafe_commanded(
    processes: ProcessGroup, tmp_path: Path, bus_args, state, reason, message
) -> None:
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    node = processes.python(
        "driver",
        [
            "-m",
            "baja_control.nodes.damper_driver",
            "--ros-args",
            "--params-file",
            CAN_YAML,
            "-p",
            f"bus.channel:={channel}",
            *bus_args,
        ],
    )
    _bring_up(processes)
    out = tmp_path / "probe.json"
    probe = processes.python("probe", [PROBE, str(out), f"{'/'.join(map(str, COMMAND))}:0.6", "40"])
    assert probe.wait(timeout=70) == 0, processes.log("probe") + processes.log("driver")
    assert node.poll() is None, processes.log("driver")  # still running
    assert ProcessGroup.stop(node) == 0, processes.log("driver")
    r = json.loads(out.read_text())
    rows = _phase_rows(r, 0)
    assert rows and all(x["state"] == state for x in rows), {x["state"] for x in rows}
    assert reason in rows[-1]["reason"], rows[-1]["reason"]
    assert np.allclose(rows[-1]["commanded"], 0.0)  # the fail-safe, although 1.2/0.4/2.0/0 A is asked for
    diags = _phase_rows(r, 0, "diagnostics")
    assert diags and all(d["level"] == ERROR for d in diags)
    assert message in diags[-1]["message"], diags[-1]["message"]


@pytest.mark.ros
@pytest.mark.timeout(90)
def test_a_missing_dbc_fails_the_configure_in_one_line(processes: ProcessGroup) -> None:
    """A managed node: the missing DBC is found at configure, which fails with one line naming
    the parameter (the lifecycle manager's exit 1 and its stderr); the node stays up,
    unconfigured, and sends nothing."""
    proc = processes.python(
        "driver",
        [
            "-m",
            "baja_control.nodes.damper_driver",
            "--ros-args",
            "--params-file",
            CAN_YAML,
            "-p",
            "bus.interface:=virtual",
            "-p",
            "dbc_file:=nosuch.dbc",
        ],
    )
    manager = processes.python(
        "lifecycle", ["-m", "baja_control.nodes.lifecycle_manager", "damper_driver", "--timeout", "40"]
    )
    assert manager.wait(timeout=60) == 1, processes.log("lifecycle")
    lines = processes.log("lifecycle").strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: /damper_driver: configure failed: "), lines
    assert "parameter 'dbc_file': 'nosuch.dbc': no such file" in lines[0], lines
    assert proc.poll() is None, processes.log("driver")  # still up, unconfigured
    assert ProcessGroup.stop(proc) == 0, processes.log("driver")
    log = processes.log("driver")
    assert "configure failed: parameter 'dbc_file': 'nosuch.dbc': no such file" in log and "Traceback" not in log, log


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_an_unplugged_adapter_gives_the_failsafe_and_the_driver_reopens_and_recovers(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    fault_after_s, fault_s, retry_s = 1.5, 0.8, 0.2
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    args = [str(HERE / "faulty_bus_driver.py"), str(fault_after_s), str(fault_s)]
    args += _node_args("x", channel)[2:] + ["-p", f"graph.bus_retry_period_s:={retry_s}"]
    node = processes.python("driver", args)
    _bring_up(processes)
    out = tmp_path / "probe.json"
    probe = processes.python("probe", [PROBE, str(out), f"{'/'.join(map(str, COMMAND))}:4.5", "40"])
    assert probe.wait(timeout=90) == 0, processes.log("probe") + processes.log("driver")
    assert ProcessGroup.stop(node) == 0, processes.log("driver")
    r = json.loads(out.read_text())
    log = processes.log("driver")
    rows = r["feedback"]
    lost = [x for x in rows if x["state"] == DriverState.BUS_OFF]
    assert lost and "device lost" in lost[0]["reason"], [(x["state"], x["reason"]) for x in rows[::20]]
    # while the adapter is gone: the fail-safe (0 A) is what the driver commands, from its next
    # command frame on (a heartbeat or the next command); the rows published before that frame,
    # the transition's among them (a loaded machine can publish more than one), still show the
    # last frame's currents, and nothing else
    first = next((k for k, x in enumerate(lost) if np.allclose(x["commanded"], 0.0)), None)
    assert first is not None and all(np.allclose(x["commanded"], 0.0) for x in lost[first:]), lost[:3]
    assert all(np.allclose(x["commanded"], COMMAND, atol=0.0005) for x in lost[:first]), lost[:first]
    # the adapter back: reopened, frames again, the hold, commanding again
    assert rows[-1]["state"] == DriverState.OK and np.allclose(rows[-1]["commanded"], COMMAND, atol=0.0005)
    assert np.allclose(rows[-1]["measured"], COMMAND, atol=0.0021)
    back = [x["t"] for x in rows if x["t"] > lost[-1]["t"] and x["state"] == DriverState.OK]
    assert back
    # out of BUS_OFF within the fault, a retry period and the board's timeout (loaded machine: + 0.5 s)
    assert lost[-1]["t"] - lost[0]["t"] <= fault_s + retry_s + 0.5 + 0.5
    errors = [d for d in r["diagnostics"] if d["level"] == ERROR and "BUS_OFF" in d["message"]]
    assert errors and "device lost" in errors[0]["message"]
    assert "closed, reopening every 0.2 s" in log and "CAN bus open after" in log
    assert "frames flow again" in log


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_after_a_stall_the_driver_sends_no_old_command(processes: ProcessGroup, tmp_path: Path) -> None:
    """The driver stopped (SIGSTOP) while commands came, and the commands stopped before it
    resumed: the command it finds queued is older than command_timeout_s, so it is refused
    (the fail-safe goes on), never sent as if it were new; and it keeps only the newest one."""
    import os
    import signal
    import time

    channel = f"ros-{uuid.uuid4().hex[:8]}"
    node = processes.python("driver", _node_args("baja_sim.sim_nodes.damper_driver_sim", channel))
    _bring_up(processes)
    out = tmp_path / "probe.json"
    probe = processes.python("probe", [PROBE, str(out), f"{'/'.join(map(str, COMMAND))}:1.5,none:4.0", "40"])
    deadline = time.monotonic() + 60
    while "-> OK" not in processes.log("driver"):
        assert time.monotonic() < deadline and probe.poll() is None, processes.log("driver") + processes.log("probe")
        time.sleep(0.02)
    time.sleep(0.3)
    os.kill(node.pid, signal.SIGSTOP)
    try:
        t_stop = time.monotonic()
        time.sleep(2.0)  # the probe stops publishing meanwhile (1.5 s phase)
    finally:
        os.kill(node.pid, signal.SIGCONT)
    t_cont = time.monotonic()
    assert probe.wait(timeout=90) == 0, processes.log("probe") + processes.log("driver")
    assert ProcessGroup.stop(node) == 0, processes.log("driver")
    r = json.loads(out.read_text())
    t_last_cmd = r["phases"][0]["published"][-1]
    assert t_stop < t_last_cmd < t_cont - COMMAND_TIMEOUT_S, "the commands must stop during the stall"
    after = [x for x in r["feedback"] if x["t"] > t_cont]
    assert after, "no feedback after the stall"
    # the queued command was refused: no row after the stall is OK or carries the command (the
    # first row may be one published at the instant of the SIGSTOP and delivered after it)
    assert all(x["state"] != DriverState.OK for x in after[1:]), [(x["state"], x["reason"]) for x in after[:5]]
    assert all(np.allclose(x["commanded"], 0.0) for x in after[1:]), after[:3]
    log = processes.log("driver")
    refused = [ln for ln in log.splitlines() if "refused a command published" in ln]
    assert len(refused) == 1, log[-2000:]  # keep last 1: one old command was queued, not 150
    age_ms = float(refused[0].split("published ")[1].split(" ms")[0])
    assert age_ms >= (t_cont - t_last_cmd) * 1e3 * 0.5  # about as old as the stall made it


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_the_driver_runs_on_the_steady_clock_while_sim_time_stands_still(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    """use_sim_time with no /clock at all (sim time stands at 0): the driver's poll, heartbeat
    and timeouts are on the steady clock, so it commands the board and follows the commands."""
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    node = processes.python(
        "driver", [*_node_args("baja_sim.sim_nodes.damper_driver_sim", channel), "-p", "use_sim_time:=true"]
    )
    _bring_up(processes)
    out = tmp_path / "probe.json"
    probe = processes.python("probe", [PROBE, str(out), f"{'/'.join(map(str, COMMAND))}:1.0,none:0.6", "40"])
    assert probe.wait(timeout=90) == 0, processes.log("probe") + processes.log("driver")
    assert ProcessGroup.stop(node) == 0, processes.log("driver")
    r = json.loads(out.read_text())
    nominal = _phase_rows(r, 0)
    assert nominal and nominal[-1]["state"] == DriverState.OK, [(x["state"], x["reason"]) for x in nominal[-3:]]
    assert np.allclose(nominal[-1]["measured"], COMMAND, atol=0.0021)
    stopped = _phase_rows(r, 1)  # the command timeout, on the steady clock, still fires
    assert stopped and stopped[-1]["state"] == DriverState.COMMAND_STALE, stopped[-1:]
    assert np.allclose(stopped[-1]["commanded"], 0.0)
