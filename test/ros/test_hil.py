"""The HIL rehearsal as processes (``baja_sim.hardware.hil.run_hil``): the repository's sample
drive as CAN logger frames into the car's daq_bridge, the composed controllers
(control_stack) and the car's damper_driver against the simulated board, the board's command
frames checked against the offline chain on the same samples. A clean drive, and a drive whose
frames stop (the damper controller's watchdog fail-safe must reach the board's frames).

Bounded in time; every process is started and stopped by PID (ProcessGroup inside run_hil),
python-can's virtual bus is in-process and DDS discovery is localhost only (test/conftest.py).
Nothing here asserts a speed: the latencies are reported, not tested. On a loaded 2-core
development machine a process pauses now and then for 40-100 ms (measured: the driver saw no
command for 90 ms once, the damper controller a demand 40 ms old), which with the car's
timeouts (35 ms watchdog, 50 ms driver command timeout) is a fail-safe, correctly, but not a
fault of the chain under test: these tests run with longer timeouts (:data:`RELAXED`, passed
as an extra parameter file, to the offline chain too). ``baja hil`` uses the car's values.

Tolerance of the current comparison: the command frame carries each current in 1 mA steps
(config/can/damper_driver.dbc, rounded to nearest), so a frame can differ from the command by
0.5 mA; the messages between the nodes are float64 and lossless. Samples and frames are aligned
by the command's stamp (each frame is tied to the command that caused it), so there is no
one-sample alignment slack to allow for: a one-sample shift is shown to break the comparison.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from baja_control.drivers.damper_frames import DamperDbc
from baja_control.params.paths import resolve_config

REPO = Path(__file__).resolve().parents[2]
SAMPLE_BAG = REPO / "bags" / "samples" / "synthetic_bump"
DRIVE_SAMPLES = 601  # bags/samples/README.md: 6 s at 100 Hz
STOP_AFTER_S = 2.0
#: Timeouts that a scheduling pause of the loaded test machine does not reach (see the module doc).
RELAXED = {
    "/**/damper_controller": {"ros__parameters": {"watchdog": {"stale_timeout_s": 0.3}}},
    # the rig plays the logger from a Python thread, which a loaded machine pauses between and
    # within cycles (measured: up to 112 ms between two cycles beside a CPU hog); the bridge's
    # cycle timeout at its upper bound and its stale timeout at the watchdog's relaxed one
    "/**/daq_bridge": {"ros__parameters": {"cycle_timeout_s": 0.1, "stale_timeout_s": 0.3}},
    "/**/damper_driver": {
        "ros__parameters": {"command_timeout_s": 0.5, "board_timeout_s": 0.5, "feedback_timeout_s": 0.5}
    },
}
STALE_TIMEOUT_S = 0.3


@pytest.fixture(scope="module")
def relaxed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    import yaml

    path = tmp_path_factory.mktemp("params") / "relaxed.yaml"
    path.write_text(yaml.safe_dump(RELAXED))
    return path


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("hil") / "synthetic_bump"
    shutil.copytree(SAMPLE_BAG, out)
    return out


def _stale_current_a() -> np.ndarray:
    """The damper controller's fail-safe current, from its core with a stale demand."""
    from baja_control.damper_controller import DamperControllerParams, DamperDemand
    from baja_control.graph.chain import build_chain
    from baja_control.graph.node_params import DamperControllerNodeParams
    from baja_control.params.loader import load_params_files
    from baja_control.vehicle import load_vehicle_description

    files = [resolve_config("control.yaml")]
    p = load_params_files(files, DamperControllerNodeParams, "damper_controller")
    core = build_chain(load_vehicle_description(p.graph.vehicle_file), damper=p.narrow(DamperControllerParams)).damper
    t_out = p.watchdog.stale_timeout_s * 2  # the demand is this old
    cmd = core.step(DamperDemand(t_out, 0.0, np.full(4, 500.0), np.full(4, 0.3), np.zeros(4)))
    return np.asarray(cmd.current_a)


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_a_clean_drive_gives_the_offline_currents_on_the_board_frames(bag: Path, relaxed: Path, tmp_path: Path) -> None:
    from baja_sim.hardware.hil import offline_currents, run_hil

    work = tmp_path / "work"
    r = run_hil(bag, work=work, params_files=(relaxed,))
    tol = r["current_tolerance_a"]
    assert tol == pytest.approx(0.0005, abs=1e-8)
    assert r["samples_published"] == r["cycles_played"] == DRIVE_SAMPLES
    assert r["samples"] > 0.95 * DRIVE_SAMPLES, r
    assert r["max_current_diff_a"] <= tol, r
    assert r["failsafe_commands"] == 0, r
    # every frame good, no cycle lost or incomplete; stale once (the end of the drive). Not asserted:
    # clock_resets, which counts a player that fell more than 50 ms behind its own timestamps for 10
    # cycles (a pause of the rig on a loaded machine): the bridge then measures the offset again
    bridge = {
        k: v for k, v in r["bridge_counters"].items() if k not in ("frames", "samples", "stale_events", "clock_resets")
    }
    assert all(v == 0 for v in bridge.values()), bridge
    assert r["bridge_counters"]["stale_events"] == 1
    assert r["bridge_counters"]["frames"] == 13 * DRIVE_SAMPLES
    assert r["board"]["accepted"] == r["driver_counters"]["frames_sent"] > 0  # every frame taken by the board
    assert sum(r["board"][k] for k in ("checksum", "range", "length", "counter", "unknown")) == 0
    assert r["latency_p50_ms"] is not None and 0.0 < r["latency_p50_ms"] <= r["latency_p99_ms"]

    # independent of evaluate(): the frames, decoded here, against the offline currents, aligned by
    # stamp -- and shifted by one sample, which must be far outside the tolerance
    record = json.loads((work / "record.json").read_text())
    from baja_sim.bag.replay import _param_files

    files = _param_files(bag, tmp_path / "files", (relaxed,))
    expected = offline_currents(record["published"], files)
    stamps = [int(p["stamp_ns"]) for p in record["published"]]
    dbc = DamperDbc(resolve_config("can/damper_driver.dbc"))
    first: dict[int, np.ndarray] = {}
    for _t, stamp, state, _driver, data in record["frames"]:
        if stamp is not None and state == 0 and stamp not in first:
            first[stamp] = np.asarray(dbc.decode_command(bytes.fromhex(data)).current_a)
    aligned = [np.max(np.abs(first[s] - expected[s])) for s in stamps if s in first]
    shifted = [np.max(np.abs(first[a] - expected[b])) for a, b in zip(stamps[1:], stamps) if a in first]
    assert max(aligned) <= tol
    assert max(shifted) > 100 * tol  # the currents change from sample to sample: the check can fail
    assert np.mean([np.max(c) for c in expected.values()]) > 0.05  # and they are not all 0 A


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_when_the_frames_stop_the_watchdog_failsafe_reaches_the_board_frames(
    bag: Path, relaxed: Path, tmp_path: Path
) -> None:
    from baja_sim.hardware.hil import run_hil

    r = run_hil(
        bag, work=tmp_path / "work", stop_after_s=STOP_AFTER_S, tail_s=STALE_TIMEOUT_S + 0.5, params_files=(relaxed,)
    )
    period = 0.01
    assert r["cycles_played"] == round(STOP_AFTER_S / period)
    assert r["failsafe_commands"] == 0 and r["max_current_diff_a"] <= r["current_tolerance_a"]
    # the fail-safe reached the frames: the damper controller's stale-demand current on all four channels
    assert r["failsafe_frames_after_stop"] > 0, r
    assert np.allclose(r["failsafe_current_a"], _stale_current_a(), atol=r["current_tolerance_a"])
    # not before the watchdog's timeout counted from the newest sample's stamp (causality)
    assert r["failsafe_after_last_stamp_ms"] >= STALE_TIMEOUT_S * 1e3 - 1.0, r["failsafe_after_last_stamp_ms"]
    # it came from the damper controller through the driver: the driver itself never left OK,
    # and the board kept taking valid commands (its own 100 ms timeout never struck)
    assert r["driver_counters"]["failsafe_entries"] == 0, r["driver_transitions"]
    assert r["board"]["accepted"] == r["driver_counters"]["frames_sent"]
    assert r["bridge_counters"]["stale_events"] == 1
