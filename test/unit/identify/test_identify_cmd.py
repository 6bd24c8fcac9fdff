"""`baja identify` in-process: JSON output, written config, plots, clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from baja_control.params import load_params
from baja_sim.cli.main import main
from baja_sim.identify.synthetic import SyntheticUnit
from baja_sim.vehicle_params import VehicleParams


def run_json(capsys, argv):
    rc = main(argv)
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(out.out)


def test_cg_command(tmp_path, capsys, rng, bench):
    src = bench.write_tilt(tmp_path / "tilt.csv", rng)
    out = tmp_path / "cfg" / "cg.yaml"
    data = run_json(capsys, ["identify", "cg", str(src), "--json", "--out", str(out), "--plot", str(tmp_path)])
    assert data["cg_from_front_pivot_m"] == pytest.approx(bench.B_TRUE, abs=0.003)
    assert data["cg_height_m"] == pytest.approx(bench.H_TRUE, abs=0.012)
    assert data["files"] == [str(out), str(tmp_path / "identify_cg.png")] and (tmp_path / "identify_cg.png").is_file()
    assert load_params(out, VehicleParams, "vehicle_simulator").mass.cg_height_m == pytest.approx(
        data["cg_height_m"], abs=1e-5
    )


def test_inertia_command_without_out_returns_yaml(tmp_path, capsys, rng, bench):
    paths = bench.write_pitch_runs(tmp_path, rng, n=3, deflection_noise_m=1e-5, force_noise_n=1.0)
    data = run_json(capsys, ["identify", "inertia", *map(str, paths), "--json"])
    assert data["runs"] == 3 and data["axis"] == "pitch"
    assert data["inertia_kgm2"] == pytest.approx(bench.I_PITCH_TRUE, abs=0.4)
    assert "pitch_inertia_kgm2:" in data["yaml"]


def test_unit_command_uses_corner_metadata(tmp_path, capsys, bench):
    paths = bench.write_rig(tmp_path, np.random.default_rng(2), SyntheticUnit(), freqs=(0.01, 0.5, 1.0, 2.0))
    out = tmp_path / "unit.yaml"
    data = run_json(capsys, ["identify", "unit", *map(str, paths), "--json", "--out", str(out)])
    assert data["corner"] == "rear" and data["preload_ok"] is True
    assert data["preload_expected_n"] == pytest.approx(791.7, abs=0.05)
    assert data["damper_extrapolated"][0] and data["damper_extrapolated"][-1]
    params = load_params(out, VehicleParams, "vehicle_simulator")
    assert params.spring.precharge_rear_pa == pytest.approx(5.0e5, rel=0.01)


def test_text_output_prints_the_fragment(tmp_path, capsys, rng, bench):
    src = bench.write_tilt(tmp_path / "tilt.csv", rng)
    assert main(["identify", "cg", str(src)]) == 0
    assert "/vehicle_simulator:" in capsys.readouterr().out


def test_bad_data_exits_2_with_message(tmp_path, capsys):
    bad = tmp_path / "few.csv"
    bad.write_text("# mass_kg: 251.71\n# lift_arm_m: 1.6\n# lift_height_m: 0.35\nangle_deg,force_n\n0,950\n10,850\n")
    assert main(["identify", "cg", str(bad), "--json"]) == 2
    err = capsys.readouterr().err
    assert "baja identify: error:" in err and "distinct lift angle" in err


def test_missing_metadata_is_named(tmp_path, capsys):
    bad = tmp_path / "nomass.csv"
    bad.write_text("# lift_arm_m: 1.6\n# lift_height_m: 0.35\nangle_deg,force_n\n0,950\n5,900\n10,850\n15,800\n")
    assert main(["identify", "cg", str(bad)]) == 2
    assert "'# mass_kg: <value>' missing" in capsys.readouterr().err
