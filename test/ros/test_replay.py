"""Bag replay with real processes: controller regression on a recorded graph run, the imported
synthetic drive through the controllers, and recovery of a bag whose recorder was SIGKILLed."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader

from baja_sim.bag.reader import topic_summary
from baja_sim.bag.recover import recover
from baja_sim.bag.replay import replay_controller
from baja_sim.desk_graph.bringup import GraphProcesses, GraphRun, run_graph
from baja_sim.testing.mcap_count import complete_record_messages

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "bags" / "samples" / "synthetic_bump"


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_controller_replay_reproduces_a_recorded_graph_run(tmp_path: Path) -> None:
    bag = tmp_path / "run"
    run_graph(GraphRun(bag=bag, scenario="ride", mode="lockstep", duration_s=1.0))
    result = replay_controller(bag, work=tmp_path / "replay", allow_incomplete=True)
    assert result["player"]["timeouts"] == 0
    assert result["commanded"]["commands"] == result["samples"]
    losses = result["skipped_incomplete_samples_s"] + result["missing_sample_holes_s"]
    reg = result["regression"] if not losses else result["regression_before_first_input_loss"]
    # deterministic controllers, same inputs and parameter files: identical commands
    assert reg["reproduced"], reg
    assert reg["current"]["common"] >= 0.9 * result["samples"] or losses
    assert reg["current"]["max_abs_diff"] <= 1e-6 and reg["force_demand"]["max_abs_diff"] <= 1e-6


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_imported_drive_through_the_controllers(tmp_path: Path) -> None:
    result = replay_controller(SAMPLE, work=tmp_path / "replay")
    assert "regression" not in result  # an imported drive has no commands to compare with
    cmd = result["commanded"]
    assert result["samples"] == 601 and cmd["commands"] == 601 and result["player"]["timeouts"] == 0
    assert all(0.0 <= c <= 2.0 for c in cmd["max_current_a"]) and cmd["failsafe_commands"] == 0


@pytest.mark.ros
@pytest.mark.timeout(150)
def test_recover_a_bag_whose_recorder_was_sigkilled(tmp_path: Path) -> None:
    bag = tmp_path / "killed"
    graph = GraphProcesses(GraphRun(bag=bag, scenario="ride", mode="lockstep", duration_s=8.0), tmp_path / "run")
    try:
        graph.start()
        mcap = bag / "killed.mcap"
        deadline = time.monotonic() + 90.0
        while time.monotonic() < deadline and not (mcap.exists() and mcap.stat().st_size > 1_100_000):
            assert graph.procs["vehicle_simulator"].poll() is None, graph.log("vehicle_simulator")[-2000:]
            time.sleep(0.05)
        assert mcap.exists() and mcap.stat().st_size > 1_100_000, "the recorder wrote no chunk in time"
        os.kill(graph.procs["recorder"].pid, signal.SIGKILL)
        graph.procs["recorder"].wait(timeout=5.0)
        size_at_kill = mcap.stat().st_size
    finally:
        graph.stop_all()
        graph.close()
    assert not (bag / "metadata.yaml").exists()
    expected = complete_record_messages(mcap)  # messages in the complete chunks, by the mcap library
    report = recover(bag, tmp_path / "recovered")
    print(
        f"size at kill {size_at_kill} B, chunks {report['complete_chunks']}, "
        f"messages {report['messages']}, discarded tail {report['bytes_discarded']} B"
    )
    assert report["messages"] == expected > 0 and not report["had_footer"]
    counts = {t: v["count"] for t, v in topic_summary(tmp_path / "recovered").items()}
    assert sum(counts.values()) == expected and counts["/sensors/daq"] > 0
    with open(next((tmp_path / "recovered").glob("*.mcap")), "rb") as fh:
        assert make_reader(fh).get_summary().statistics.message_count == expected
