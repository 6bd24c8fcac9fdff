"""A small sweep's points equal single ride/handling runs with the same settings (the API's
single runs, which ``baja ride`` / ``baja handling`` print: load_vehicle, control_settings,
run_ride / run_handling)."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from baja_sim.api import ControlChoice, HandlingSpec, RideSpec, control_settings, load_vehicle, run_handling, run_ride
from baja_sim.cli.main import main
from baja_sim.studies.sweep import SweepSpec, evaluate_points


def _single_ride(control, gain, c_fac, damper, duration):
    settings = control_settings(ControlChoice(control, gain, None, damper, "truth"))
    return run_ride(RideSpec(duration_s=duration), load_vehicle(c_fac=c_fac), settings).summary


def _close(a, b, rtol=1e-7):
    assert np.allclose(np.asarray(a, float), np.asarray(b, float), rtol=rtol, atol=1e-9)


def test_cli_sweep_points_equal_single_ride_runs(tmp_path, capsys):
    out = tmp_path / "sw"
    rc = main(
        [
            "sweep",
            "--scenario",
            "ride",
            "--law",
            "skyhook",
            "--gains-nspm",
            "0:1500:1500",
            "--c-fac",
            "0.1",
            "--duration-s",
            "1.5",
            "--out",
            str(out),
            "--quiet",
            "--json",
        ]
    )
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 2 and summary["control"] == "skyhook" and summary["scenario"] == "ride"
    assert summary["files"] == [str(out / "sweep.csv"), str(out / "sweep.json")]  # no --plot: no figures
    assert [Path(f).name for f in summary["config"]] == ["vehicle.yaml", "control.yaml"]  # the files it read
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert list(rows[0])[:5] == ["control", "gain_nspm", "c_fac", "bias", "damper"]
    recs = json.loads((out / "sweep.json").read_text())
    for row, rec in zip(rows, recs):
        single = _single_ride("skyhook", float(row["gain_nspm"]), 0.1, "ideal", 1.5)
        for k, v in single.items():
            if k in ("mean_current_a", "saturation_pct", "mode_switches", "watchdog_events"):
                continue  # damper-controller statistics: not produced by the batched kernel
            if k.startswith("drive_"):
                continue  # the drive's figures come from the kernel's aux rows, which the batch does not keep
            assert k in rec, k
            if isinstance(v, str):
                assert rec[k] == v
            else:
                _close(rec[k], v)
        assert "weighted_rms_wb_FL" not in row and "wheel_rms_RR" in row
    # gain changes the result (the sweep did not run the same point twice)
    assert recs[0]["weighted_rms_wb"] != recs[1]["weighted_rms_wb"]


def test_model_damper_point_equals_single_run():
    spec = SweepSpec("ride", "skyhook", (1200.0,), (0.0,), damper="model", duration_s=1.5)
    rec = evaluate_points(spec, spec.points())[0]
    single = _single_ride("skyhook", 1200.0, 0.0, "model", 1.5)
    assert rec["weighted_rms_wb"] == single["weighted_rms_wb"]
    assert rec["mean_current_a"] == single["mean_current_a"]
    assert rec["damper"] == "model"


def test_handling_points_equal_single_handling_run():
    spec = SweepSpec("single_lane_change", "groundhook", (4000.0,), (0.5,))
    rec = evaluate_points(spec, spec.points())[0]
    settings = control_settings(ControlChoice("groundhook", 4000.0, None, "ideal", "truth"), handling=True)
    single = run_handling(HandlingSpec("single_lane_change"), load_vehicle(c_fac=0.5), settings).summary
    for k in ("yaw_rate_max_deg_s", "roll_max_deg", "lateral_accel_max_g", "contact_loss_pct", "tyre_force_min_n"):
        _close(rec[k], single[k])
    assert rec["trace"]["time_s"].size == 601  # 6 s at 100 Hz


def test_spec_validation():
    from baja_control.errors import ConfigError

    with pytest.raises(ConfigError):
        SweepSpec("ride", "skyhook", (0.0,), (1.5,))
    with pytest.raises(ConfigError):
        SweepSpec("bump", "skyhook", (0.0,), (0.5,))
    with pytest.raises(ConfigError):
        SweepSpec("ride", "decision", (0.0,), (0.5,))


def test_cli_grid_error_is_reported(capsys, tmp_path):
    out = tmp_path / "x"
    rc = main(
        ["sweep", "--scenario", "ride", "--law", "skyhook", "--gains-nspm", "0:100", "--c-fac", "0", "--out", str(out)]
    )
    assert rc == 2
    assert "--gains-nspm" in capsys.readouterr().err
    assert not out.exists()  # nothing written for a bad grid


@pytest.mark.parametrize(
    "test,control,bias",
    [("ride", "hybrid", 0.3), ("single_lane_change", "skyhook", None), ("ride", "groundhook", None)],
)
def test_point_settings_equal_control_settings(test, control, bias):
    from baja_sim.studies.sweep import point_settings

    spec = SweepSpec(test, control, (0.0, 1200.0, 8000.0), (0.0, 0.5), bias=bias)
    pts = spec.points()
    for p, st in zip(pts, point_settings(spec, pts)):
        assert st == control_settings(ControlChoice(p.control, p.gain, p.bias, p.damper, p.estimator), spec.handling)
