"""A `baja graph run` bag carries the car's speed and validates against the model.

Lockstep graph run (deterministic), passive control with the ideal plant (the MR force is
0, as in the open-loop validation model), sensor noise, bias and quantisation off by
parameter: the validation replays the run's own car, road and sensor settings with the
recorded CVT secondary speed as the speed program, so every channel must come back as
recorded, to round-off. A wrong speed scale (the CVT reduction ratio off by 1 %) must
show in the figures.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from baja_sim.bag.validate import validate_drive
from baja_sim.desk_graph.bringup import GraphRun, run_graph
from baja_sim.sensors.params import GROUPS

DURATION_S = 5.0
#: Round-trip tolerance: RMS error <= REL_TOL x max(|measured|, 1 SI unit) per channel. The
#: graph and the validation compute the same model with the same numbers; what remains is
#: round-off through the 1 kHz integration and the low-pass (seen: <= 4e-10 m/s^2).
REL_TOL = 1e-6


def _ideal_sensors(path: Path) -> Path:
    zero = {"noise_std": 0.0, "bias_std": 0.0, "quantum": 0.0}
    path.write_text(yaml.safe_dump({"/**/sensor_emulator": {"ros__parameters": {g: dict(zero) for g in GROUPS}}}))
    return path


def _tolerance(values: np.ndarray) -> float:
    return REL_TOL * max(float(np.max(np.abs(values))), 1.0)


@pytest.mark.ros
@pytest.mark.timeout(240)
@pytest.mark.parametrize("sensor_input", ["daq", "per_sensor"])
def test_a_graph_run_bag_validates_with_near_zero_error(tmp_path: Path, sensor_input: str) -> None:
    bag = tmp_path / "ride"
    run_graph(
        GraphRun(
            bag=bag,
            scenario="ride",
            mode="lockstep",
            duration_s=DURATION_S,
            control="passive",
            sensor_input=sensor_input,
            extra_params=(_ideal_sensors(tmp_path / "ideal.yaml"),),
        )
    )
    result = validate_drive(bag, speed_source="cvt")
    assert result.inputs["made_by"] == "baja graph run" and result.inputs["road"] == "belgian_block"
    assert result.inputs["speed_from"] == "cvt_secondary_speed" and result.inputs["cvt_reduction_ratio"] == 8.0
    assert result.inputs["samples"] == int(round(DURATION_S / 0.01)) + 1
    # the speed is recorded: about the ride's 25 km/h (config/graph.yaml), from both sensors
    v = result.measured["vbox_speed"]
    assert 24.0 / 3.6 < float(np.mean(v)) < 26.0 / 3.6
    assert "cvt_secondary_speed" in result.measured
    # every channel the bag has comes back as recorded
    assert len(result.metrics) == 32, sorted(result.metrics)
    worst = {n: m["rms_error"] for n, m in result.metrics.items()}
    print({n: f"{e:.2e}" for n, e in sorted(worst.items(), key=lambda kv: -kv[1])[:6]})
    bad = {n: e for n, e in worst.items() if not e <= _tolerance(result.measured[n])}
    assert not bad, bad
    # ... and it can fail: a 1 % wrong speed scale (CVT ratio) drives the model 1 % slower
    wrong = validate_drive(bag, speed_source="cvt", cvt_ratio=8.0 * 1.01)
    off = {n: m["rms_error"] for n, m in wrong.metrics.items() if m["rms_error"] > _tolerance(wrong.measured[n])}
    assert "vbox_speed" in off and "damper_stroke_rl" in off and "body_accel_rear_middle_z" in off, off
    speed_err = wrong.metrics["vbox_speed"]["rms_error"]
    # the model runs at v / 1.01 against the recorded v: an error of about v (1 - 1/1.01)
    assert speed_err == pytest.approx(float(np.mean(v)) * (1 - 1 / 1.01), rel=0.1)
