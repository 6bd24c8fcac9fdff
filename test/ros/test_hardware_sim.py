"""``baja graph run --hardware-sim``: the car's damper driver and the simulated current-driver
board (damper_driver_sim, a managed node brought up with the damper controller) in the graph.

One short real-time ride through the command line (module fixture): the bag has the board's
feedback at its status rate, the measured coil currents follow the commanded ones with the
board's first-order 15 ms response (closed form below), the driver ends the scenario OK with
no fail-safe entry, and the printed summary carries the board's figures. A run without the
flag has no feedback. Bounded in time; every process is started and stopped by PID
(baja_sim.process_group, through the bringup); ROS traffic stays on the loopback
(test/conftest.py).
"""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

from baja_control.drivers.damper_can import DriverState
from baja_sim.bag.reader import read_messages, topic_summary
from baja_sim.desk_graph.bringup import GraphRun, run_graph

DURATION_S = 3.0
#: The board's status period [s] (config/can/damper_driver.dbc: both status frames every 10 ms).
STATUS_PERIOD_S = 0.01
#: The coil's first-order response time [s] (config/vehicle.yaml mr_damper.response_time_s,
#: seed Ch. 3.1 "< 15 ms", the simulated board's time constant).
TAU_S = 0.015
#: Resolution of a current in the command and in the status frame [A] (1 mA each, DBC): the
#: board regulates to a command rounded to 1 mA and reports its current to 1 mA.
QUANTUM_A = 0.001
#: The driver's fault timeouts are tested on a stepped clock (test/unit/drivers) and as a
#: process (test/ros/test_damper_driver.py); here, on a loaded 2-core machine, the control
#: stack or the driver's process can pause for tens of ms, which the shipped 50 ms would
#: rightly call a fault: this run gives them more room, as test_damper_driver does.
RELAXED = """/**/damper_driver:
  ros__parameters:
    command_timeout_s: 0.2
    board_timeout_s: 0.5
    feedback_timeout_s: 0.5
"""


@pytest.fixture(scope="module")
def hw(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """One real-time run through ``baja graph run --hardware-sim --json``: the summary and the bag."""
    from baja_sim.cli.main import main

    work = tmp_path_factory.mktemp("hwsim")
    bag = work / "ride"
    relaxed = work / "relaxed.yaml"
    relaxed.write_text(RELAXED)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(
            ["graph", "run", "--hardware-sim", "--mode", "realtime", "--duration-s", str(DURATION_S)]
            + ["--params-file", str(relaxed), "--out", str(bag), "--json"]
        )
    assert code == 0, err.getvalue()[-3000:]
    return {"bag": bag, "summary": json.loads(out.getvalue())}


def _span(bag: Path) -> tuple[int, int]:
    """The scenario's span [ns, recorder clock]: first to last nominal command."""
    t = [m.log_time_ns for m in read_messages(bag, ["/control/damper_current"]) if m.msg.failsafe_state == 0]
    return t[0], t[-1]


def _feedback(bag: Path) -> list[Any]:
    t0, t1 = _span(bag)
    return [m for m in read_messages(bag, ["/damper/feedback"]) if t0 < m.log_time_ns < t1]


def first_order_lag(
    t_cmd: npt.NDArray[np.float64], cmd: npt.NDArray[np.float64], t: npt.NDArray[np.float64], tau_s: float
) -> npt.NDArray[np.float64]:
    """i(t) of di/dt = (c(t) - i) / tau, c(t) = cmd[k] from t_cmd[k] on (held), i = 0 before
    t_cmd[0] (the board's safe current before the first command): per segment
    i(t) = c_k + (i_k - c_k) exp(-(t - t_k) / tau), i_k the current at t_k. Shapes: t_cmd (n,),
    cmd (n, 4), t (m,) -> (m, 4)."""
    i_k = np.zeros_like(cmd)
    for k in range(1, len(t_cmd)):
        decay = np.exp(-(t_cmd[k] - t_cmd[k - 1]) / tau_s)
        i_k[k] = cmd[k - 1] + (i_k[k - 1] - cmd[k - 1]) * decay
    k = np.searchsorted(t_cmd, t, side="right") - 1
    before = k < 0
    k = np.maximum(k, 0)
    out = cmd[k] + (i_k[k] - cmd[k]) * np.exp(-np.maximum(t - t_cmd[k], 0.0)[:, None] / tau_s)
    out[before] = 0.0
    return np.asarray(out, dtype=np.float64)


def _pairs(bag: Path) -> tuple[npt.NDArray[np.float64], ...]:
    """The commands (the recorder's receive times [s], currents [A]) and the feedback of the
    span (stamps [s], measured currents [A])."""
    commands = list(read_messages(bag, ["/control/damper_current"]))
    t_cmd = np.array([m.log_time_ns for m in commands], dtype=float) * 1e-9
    cmd = np.array([m.msg.current_a for m in commands], dtype=float)
    feedback = _feedback(bag)
    stamps = np.array([m.msg.header.stamp.sec + m.msg.header.stamp.nanosec * 1e-9 for m in feedback])
    measured = np.array([m.msg.measured_current_a for m in feedback], dtype=float)
    return t_cmd, cmd, stamps, measured


def _median_distance_a(bag: Path, tau_s: float, where: npt.NDArray[np.bool_] | None = None) -> float:
    """Median over the (feedback, coil) pairs (those of ``where``, if given) of |measured -
    closed form at the stamp| [A]: the stamp is the status frame's reception (the interface's
    timestamp: on the in-process bus the board's send, when it measured the current), the
    commands act from the recorder's receipt (the driver sends each as it receives it, and the
    board dates it by its time on the bus)."""
    t_cmd, cmd, stamps, measured = _pairs(bag)
    distance = np.abs(measured - first_order_lag(t_cmd, cmd, stamps, tau_s))
    return float(np.median(distance if where is None else distance[where]))


def _lag_shows(bag: Path) -> npt.NDArray[np.bool_]:
    """The pairs at which the board's lag changes the current by more than the two roundings
    (of the command and the report): just after a command changed. Elsewhere every candidate
    time constant gives the same current, so only these pairs tell them apart."""
    t_cmd, cmd, stamps, _measured = _pairs(bag)
    lag = first_order_lag(t_cmd, cmd, stamps, TAU_S) - first_order_lag(t_cmd, cmd, stamps, 1e-6)
    return np.asarray(np.abs(lag) > 2 * QUANTUM_A)


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_feedback_is_recorded_at_the_boards_status_rate(hw: dict[str, Any]) -> None:
    feedback = _feedback(hw["bag"])
    t0, t1 = _span(hw["bag"])
    rate = len(feedback) / ((t1 - t0) * 1e-9)
    # one feedback per status pair (both frames every 10 ms); a poll that takes two periods'
    # frames at once publishes one message, so a little under 100 Hz on a loaded machine
    assert 0.85 / STATUS_PERIOD_S <= rate <= 1.05 / STATUS_PERIOD_S, rate
    last = feedback[-1].msg
    assert last.lost_frames == 0 and last.bad_checksum_frames == 0 and last.send_errors == 0
    assert hw["summary"]["board"]["feedback_messages"] == len(feedback)
    assert hw["summary"]["board"]["feedback_rate_hz"] == pytest.approx(rate, rel=0.05)


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_measured_currents_follow_the_commands_with_the_boards_first_order_lag(hw: dict[str, Any]) -> None:
    feedback = _feedback(hw["bag"])
    # the supply limit I <= V / R stays out of the way (12 V over the reported resistances
    # exceeds every command), so the board's response is the pure lag of the closed form
    r = np.array([m.msg.coil_resistance_ohm for m in feedback], dtype=float)
    supply = np.array([m.msg.supply_voltage_v for m in feedback], dtype=float)
    cmd = np.array([m.msg.current_a for m in read_messages(hw["bag"], ["/control/damper_current"])])
    assert np.min(supply[:, None] / r) > cmd.max() > 0.5, (supply.min(), r.max(), cmd.max())
    # at the frames' own times (the status frame's reception, the command frame's time on the
    # bus: see _median_distance_a) at least half of the (feedback, coil) pairs lie on the closed
    # form within the two roundings, of the command and of the report (1 mA each, DBC); the rest
    # carry the run's unobserved delays between the recorder's and the driver's receipt of a
    # command, which a loaded machine stretches
    assert _median_distance_a(hw["bag"], TAU_S) <= 2 * QUANTUM_A
    # the run tells the board's time constant from others: of no lag at all (the measured
    # current = the command), a third faster or slower and three times slower, the board's
    # own gives the smallest median distance between the measured currents and the closed
    # form at the feedback stamps, over the pairs where the lag shows (a median: a pause of the
    # machine moves some pairs far from every candidate alike)
    candidates = (1e-6, 2.0 / 3.0 * TAU_S, TAU_S, 4.0 / 3.0 * TAU_S, 3.0 * TAU_S)
    shows = _lag_shows(hw["bag"])
    assert shows.any()  # the commands changed: the run can tell the time constants apart
    distances = [_median_distance_a(hw["bag"], tau, shows) for tau in candidates]
    assert int(np.argmin(distances)) == candidates.index(TAU_S), dict(zip(candidates, distances))
    # the summary's tracking figure, mean |measured - commanded| over the OK feedback, is the
    # lag's: with the closed form at the stamps in place of the measured currents it may move
    # by no more than the mean distance between the two (the triangle inequality), a few mA
    # against a figure of tenths of an ampere
    commands = list(read_messages(hw["bag"], ["/control/damper_current"]))
    t_cmd = np.array([m.log_time_ns for m in commands], dtype=float) * 1e-9
    ok = [m.msg for m in feedback if m.msg.state == DriverState.OK]
    stamps = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in ok])
    lag = first_order_lag(t_cmd, cmd, stamps, TAU_S)
    commanded = np.array([m.commanded_current_a for m in ok])
    predicted = float(np.mean(np.abs(lag - commanded)))
    bound = float(np.mean(np.abs(np.array([m.measured_current_a for m in ok]) - lag)))
    figure = hw["summary"]["board"]["mean_abs_current_error_a"]
    assert abs(figure - predicted) <= bound + 1e-12, (figure, predicted, bound)


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_driver_ends_the_scenario_ok_without_a_failsafe_entry(hw: dict[str, Any]) -> None:
    import yaml

    from baja_control.drivers.params import DamperDriverNodeParams
    from baja_control.params import load_params_files

    feedback = _feedback(hw["bag"])
    states = [m.msg.state for m in feedback]
    assert states[-1] == DriverState.OK and feedback[-1].msg.failsafe_entries == 0
    # the driver took the first command before the recorder logged the first feedback of the span
    assert np.mean(np.array(states) == DriverState.OK) >= 0.99, set(states)
    board = hw["summary"]["board"]
    assert board["state_at_end"] == "OK" and board["failsafe_entries"] == 0
    assert board["state_after_stop"] in {s.name for s in DriverState}
    # the driver ran with config/can.yaml and this test's timeouts (the run's own record)
    run = hw["bag"] / "run"
    names = yaml.safe_load((run / "param_files.yaml").read_text())["nodes"]["damper_driver"]
    used = load_params_files([run / n for n in names], DamperDriverNodeParams, "damper_driver")
    assert used.command_timeout_s == 0.2 and used.heartbeat_period_s == 0.02 and used.bus.interface == "virtual"
    assert hw["summary"]["run_report"]["problems"] == []


@pytest.mark.ros
@pytest.mark.timeout(300)
def test_a_run_without_the_flag_has_no_board(tmp_path: Path) -> None:
    result = run_graph(GraphRun(bag=tmp_path / "plain", scenario="ride", mode="lockstep", duration_s=1.0))
    counts = {t: v["count"] for t, v in topic_summary(result.bag).items()}
    assert counts["/control/damper_current"] > 0 and "/damper/feedback" not in counts
    assert "board" not in result.report and "damper_driver_sim" not in result.return_codes


def test_each_run_has_its_own_board_channel_and_waits_for_the_driver(tmp_path: Path) -> None:
    """The run files (no process): the driver reads config/can.yaml, then the run's virtual
    channel; the simulator waits for one more subscriber of the commands (the driver)."""
    from baja_control.drivers.params import DamperDriverNodeParams
    from baja_control.params import load_params_files
    from baja_control.params.registry import params_file_warnings
    from baja_sim.desk_graph.bringup import write_run_files
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams

    def files(name: str, hardware_sim: bool) -> dict[str, list[Path]]:
        run = GraphRun(bag=tmp_path / name, hardware_sim=hardware_sim)
        assert ("damper_driver_sim" in run.processes) is hardware_sim
        return write_run_files(run, tmp_path / f".{name}.run")

    a, b, plain = files("a", True), files("b", True), files("plain", False)
    chan = [load_params_files(f["damper_driver"], DamperDriverNodeParams, "damper_driver").bus for f in (a, b)]
    assert chan[0].interface == chan[1].interface == "virtual" and chan[0].channel != chan[1].channel
    assert "damper_driver" not in plain
    # the driver finds its own section and nothing misspelled among its files
    assert params_file_warnings([str(f) for f in a["damper_driver"]], "damper_driver") == []

    def required(f: dict[str, list[Path]]) -> dict[str, int]:
        sim = load_params_files(f["vehicle_simulator"], VehicleSimulatorParams, "vehicle_simulator").sim
        return dict(sim.required())

    with_board, without = required(a), required(plain)
    assert with_board["control/damper_current"] == without["control/damper_current"] + 1
    assert {k: v for k, v in with_board.items() if k != "control/damper_current"} == {
        k: v for k, v in without.items() if k != "control/damper_current"
    }
