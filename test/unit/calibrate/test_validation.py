"""``baja report study --vehicle FRAGMENT --studies quick``: Table 5-1 seed / before / after /
ensemble, the sensitivity table and the ensemble conclusions, on a reduced grid."""

import json

import pytest

from baja_sim.calibrate import validation as V
from baja_sim.cli.main import main

SMALL_GRID = {
    "ride_skyhook": [
        ("ride", "skyhook", (0.0,), (0.0, 0.075, 0.2, 1.0)),
        ("ride", "skyhook", (1200.0, 4000.0), (0.0,)),
    ],
    "ride_groundhook": [("ride", "groundhook", (0.0, 400.0, 4000.0), (0.0, 1.0))],
    "slc_skyhook": [("single_lane_change", "skyhook", (0.0, 8000.0), (0.2, 0.5, 1.0))],
    "slc_groundhook": [("single_lane_change", "groundhook", (0.0, 8000.0), (0.2, 0.5, 1.0))],
    "slc_passive": [("single_lane_change", "skyhook", (0.0,), (0.2, 0.5, 1.0))],
}
PARAMS = """parameters:
  - {key: steering.steering_arm_m, lo: 0.045, hi: 0.10, source: "test range"}
"""
TARGETS = """targets:
  - {name: mass, experiment: static, metric: total_mass_kg, value: 300.0, sigma: 1.0, unit: kg, source: "test"}
"""


@pytest.mark.timeout(600)
def test_report_validation_quick(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(V, "QUICK_GRID", SMALL_GRID)
    (tmp_path / "p.yaml").write_text(PARAMS)
    (tmp_path / "t.yaml").write_text(TARGETS)
    frag = tmp_path / "fit.yaml"
    assert (
        main(
            [
                "calibrate",
                "--out",
                str(frag),
                "--parameters",
                str(tmp_path / "p.yaml"),
                "--targets",
                str(tmp_path / "t.yaml"),
                "--quick",
                "--quiet",
            ]
        )
        == 0
    )
    capsys.readouterr()
    out = tmp_path / "rep"
    assert (
        main(
            [
                "report",
                "study",
                "--out",
                str(out),
                "--vehicle",
                str(frag),
                "--studies",
                "quick",
                "--validation-duration-s",
                "1.5",
                "--quiet",
                "--json",
            ]
        )
        == 0
    )
    s = json.loads(capsys.readouterr().out)
    md = (out / "report.md").read_text()
    assert "| Table 5-1 figure | seed (ADAMS) | before | after | ensemble range |" in md
    rows = {r["figure"]: r for r in s["validation"]["table"]}
    assert rows["passive optimum Wb [m/s^2]"]["seed"] == pytest.approx(0.9533)
    # the steering arm cannot change a straight ride: exactly the same ride figures before and after
    for k in ("ride baseline Wb [m/s^2]", "passive 7.5 % Wb [m/s^2]", "skyhook 1200 @ 0 % Wb [m/s^2]"):
        assert rows[k]["before"] == rows[k]["after"], k
    sens = {r["figure"]: r["effects"][0] for r in s["validation"]["sensitivity"]}
    assert sens["ride baseline Wb [m/s^2]"]["per_10pct_range"] == 0.0
    # a longer steering arm means less road-wheel angle for the same rack sine: less yaw rate
    assert sens["SLC baseline yaw rate [deg/s]"]["per_10pct_range"] < 0.0
    conc = s["validation"]["conclusions"]
    assert conc and all(0 <= c["ensemble_holds"] <= c["ensemble_size"] for c in conc)
    assert "### Which of the seed's conclusions hold across the ensemble" in md
    assert list(out.glob("vehicle-*.yaml"))


def test_report_refuses_a_missing_vehicle(tmp_path, capsys):
    assert (
        main(
            [
                "report",
                "study",
                "--out",
                str(tmp_path / "r"),
                "--vehicle",
                str(tmp_path / "nope.yaml"),
                "--studies",
                "quick",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "--vehicle: '" in err and "nope.yaml': no such file" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "text, needle",
    [
        ("{", "not JSON"),
        ('{"parameters": []}', "no 'best' entry"),
        (
            (
                '{"parameters": [{"key": "steering.steering_arm_m", "lo": 0.045, "hi": 0.1, '
                '"source": "x"}], "best": {}, "members": [], "summary": {}}'
            ),
            "malformed",
        ),
    ],
)
def test_report_bad_ensemble_file_gives_one_line_error(tmp_path, capsys, text, needle):
    frag = tmp_path / "fit.yaml"
    frag.write_text("/vehicle_simulator:\n  ros__parameters:\n    steering:\n      steering_arm_m: 0.06\n")
    ens = tmp_path / "e.json"
    ens.write_text(text)
    assert (
        main(
            [
                "report",
                "study",
                "--out",
                str(tmp_path / "r"),
                "--vehicle",
                str(frag),
                "--ensemble",
                str(ens),
                "--studies",
                "quick",
                "--quiet",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert needle in err and str(ens) in err and err.count("\n") == 1
