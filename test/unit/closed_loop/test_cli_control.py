"""`baja ride|handling|quarter-car` with the control options (in-process, JSON)."""

import json

import pytest

from baja_sim.cli.main import main


def _run(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_ride_skyhook_json_has_the_control_fields_and_beats_the_baseline(capsys):
    base = _run(capsys, ["ride", "--duration-s", "4", "--json"])
    sky = _run(
        capsys,
        [
            "ride",
            "--duration-s",
            "4",
            "--c-fac",
            "0",
            "--law",
            "skyhook",
            "--gain-nspm",
            "1200",
            "--estimator",
            "truth",
            "--json",
        ],
    )
    assert len(sky["mean_current_a"]) == 4 and len(sky["saturation_pct"]) == 4
    assert sky["mode_switches"] == 0 and sky["control"] == "skyhook" and sky["gain_nspm"] == 1200.0
    assert sky["weighted_rms_wb"] < base["weighted_rms_wb"]
    assert "mean_current_a" not in base  # without --law the command is unchanged


def test_ride_model_damper_reports_currents(capsys):
    out = _run(capsys, ["ride", "--duration-s", "3", "--c-fac", "0", "--law", "skyhook", "--damper", "model", "--json"])
    assert out["damper"] == "model" and all(i > 0.0 for i in out["mean_current_a"])


def test_handling_decision_switches_mode(capsys):
    out = _run(capsys, ["handling", "--c-fac", "0.2", "--law", "decision", "--json"])
    assert out["mode_switches"] >= 1 and out["control"] == "decision"


def test_quarter_car_control(capsys):
    base = _run(capsys, ["quarter-car", "--duration-s", "20", "--damping-nspm", "300", "--json"])
    sky = _run(
        capsys,
        [
            "quarter-car",
            "--duration-s",
            "20",
            "--damping-nspm",
            "300",
            "--law",
            "skyhook",
            "--gain-nspm",
            "3000",
            "--json",
        ],
    )
    assert sky["control"] == "skyhook"
    assert sky["body_accel_rms"] < base["body_accel_rms"]


def test_bad_control_option_is_rejected(capsys):
    with pytest.raises(SystemExit):
        main(["ride", "--law", "lqr"])
    assert main(["ride", "--duration-s", "1", "--law", "hybrid", "--bias", "2.0"]) == 2
    assert "bias" in capsys.readouterr().err
