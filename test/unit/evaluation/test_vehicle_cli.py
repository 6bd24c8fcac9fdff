"""baja ride / handling / quarter-car in-process (short runs)."""

from __future__ import annotations

import json

from baja_sim.cli.main import main


def _run(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_ride_json_keys(capsys) -> None:
    out = _run(capsys, ["ride", "--road", "iso8608:C", "--duration-s", "2", "--speed-kmh", "20", "--json"])
    for key in ("weighted_rms_wb", "weighted_rms_wk", "wheel_rms", "contact_loss_pct", "vdv_wb"):
        assert key in out
    assert len(out["wheel_rms"]) == 4 and len(out["contact_loss_pct"]) == 4
    assert out["weighted_rms_wb"] > 0


def test_handling_json_keys(capsys) -> None:
    out = _run(capsys, ["handling", "--scenario", "single_lane_change", "--c-fac", "0.5", "--json"])
    for key in (
        "yaw_rate_max_deg_s",
        "roll_max_deg",
        "lateral_accel_max_g",
        "longitudinal_accel_max_g",
        "contact_loss_pct",
        "lateral_offset_max_m",
    ):
        assert key in out
    assert out["c_fac"] == 0.5
    assert out["lateral_offset_max_m"] > 1.0


def test_quarter_car_json_keys(capsys) -> None:
    out = _run(capsys, ["quarter-car", "--duration-s", "20", "--json"])
    for key in (
        "body_accel_rms",
        "weighted_rms_wk",
        "suspension_travel_rms_m",
        "tyre_deflection_rms_m",
        "dynamic_tyre_load_rms_n",
    ):
        assert out[key] > 0


def test_bad_c_fac_is_an_error(capsys) -> None:
    assert main(["ride", "--road", "flat", "--duration-s", "1", "--c-fac", "1.5"]) == 2
    assert "c_fac" in capsys.readouterr().err


def test_ride_plot_writes_pngs(capsys, tmp_path) -> None:
    out = _run(
        capsys, ["ride", "--road", "bump", "--duration-s", "2", "--speed-kmh", "15", "--json", "--plot", str(tmp_path)]
    )
    assert len(out["files"]) == 2
    for p in out["files"]:
        with open(p, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
