"""graph run's verdict on a run (baja_sim.desk_graph.run_check): a run that is not what it claims
(recorder losses, lockstep timeouts, missing or stale commands) is reported as a problem,
and a clean one is not. Small bags written by the car-side writer, no ROS."""

from __future__ import annotations

from pathlib import Path

import yaml
from rclpy.serialization import serialize_message

from baja_control.nodes.convert import to_time
from baja_control.recording.mcap_bag import BagWriter
from baja_control.recording.report import RecorderAccount, TopicAccount, write_report
from baja_msgs.msg import DamperCurrentCommand, DamperForceDemand, VehicleState
from baja_sim.desk_graph.run_check import check_run

N = 20


def _bag(tmp_path: Path, samples: int = N, states: tuple[int, ...] = (), lost: int = 0) -> Path:
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    ids = {
        t: w.add_topic(t, ty, [])
        for t, ty in (
            ("/sim/state", "baja_msgs/msg/VehicleState"),
            ("/sim/truth_block", "baja_msgs/msg/TruthBlock"),
            ("/control/force_demand", "baja_msgs/msg/DamperForceDemand"),
            ("/control/damper_current", "baja_msgs/msg/DamperCurrentCommand"),
        )
    }
    from baja_msgs.msg import TruthBlock

    for k in range(samples):
        stamp = to_time(0.01 * k)
        for topic, cls in (
            ("/sim/state", VehicleState),
            ("/sim/truth_block", TruthBlock),
            ("/control/force_demand", DamperForceDemand),
        ):
            m = cls()
            m.header.stamp = stamp
            w.write(ids[topic], k * 10_000_000, serialize_message(m))
        c = DamperCurrentCommand()
        c.header.stamp = stamp
        c.failsafe_state = states[k] if k < len(states) else DamperCurrentCommand.STATE_NOMINAL
        w.write(ids["/control/damper_current"], k * 10_000_000, serialize_message(c))
    w.close()
    account = RecorderAccount(topics={"/sim/state": TopicAccount(kind="state", messages=samples, sequence_gaps=lost)})
    write_report(bag, account)
    return bag


def _sim_report(run: Path, samples: int = N, timeouts: int = 0) -> Path:
    run.mkdir(parents=True, exist_ok=True)
    (run / "simulator_report.yaml").write_text(
        yaml.safe_dump(
            {
                "samples": samples,
                "mode": "lockstep",
                "lockstep_timeouts": timeouts,
                "realtime_overruns": 0,
                "plant_timeouts": 0,
                "rejected_commands": 0,
            }
        )
    )
    return run


def test_a_clean_lockstep_run_has_no_problem(tmp_path: Path) -> None:
    bag = _bag(tmp_path)
    report = check_run(bag, _sim_report(bag / "run"), "lockstep")
    assert report["problems"] == [] and report["nominal_commands"] == N


def test_recorder_losses_make_the_run_fail(tmp_path: Path) -> None:
    bag = _bag(tmp_path, lost=7)
    problems = check_run(bag, _sim_report(bag / "run"), "lockstep")["problems"]
    assert any("lost 7 messages" in p for p in problems), problems


def test_lockstep_timeouts_make_the_run_fail(tmp_path: Path) -> None:
    bag = _bag(tmp_path)
    problems = check_run(bag, _sim_report(bag / "run", timeouts=2), "lockstep")["problems"]
    assert any("2 lockstep waits timed out" in p for p in problems), problems


def test_a_stale_command_or_a_missing_sample_makes_a_lockstep_run_fail(tmp_path: Path) -> None:
    stale = _bag(tmp_path / "a", states=(0, 0, DamperCurrentCommand.STATE_FAILSAFE_STALE))
    problems = check_run(stale, _sim_report(stale / "run"), "lockstep")["problems"]
    assert any("19 nominal commands for 20 samples" in p for p in problems), problems
    short = _bag(tmp_path / "b", samples=N - 1)
    problems = check_run(short, _sim_report(short / "run"), "lockstep")["problems"]
    assert any("/sim/state: 19 messages for 20 samples" in p for p in problems), problems


def test_real_time_late_answers_are_reported_not_failed(tmp_path: Path) -> None:
    bag = _bag(tmp_path, states=(0, DamperCurrentCommand.STATE_FAILSAFE_STALE))
    report = check_run(bag, _sim_report(bag / "run"), "realtime")
    assert report["problems"] == [] and report["failsafe_commands"] == {1: 1}


def test_a_missing_recorder_report_is_a_problem(tmp_path: Path) -> None:
    bag = _bag(tmp_path)
    (bag / "recorder_report.yaml").unlink()
    problems = check_run(bag, _sim_report(bag / "run"), "lockstep")["problems"]
    assert any("recorder's report is missing" in p for p in problems), problems
