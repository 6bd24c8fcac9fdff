"""The ensemble file's base car: the --vehicle overlays (a list) over the default car, or one
named base file (files of an earlier release)."""

from __future__ import annotations

from pathlib import Path

from baja_control.params import load_params
from baja_sim.studies.report.ensemble import _space
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]
ROW = {"key": "mass.unsprung_mass_front_kg", "lo": 7.0, "hi": 18.0, "source": "test"}


def _frag(path: Path, mass: float) -> Path:
    path.write_text(f"/vehicle_simulator:\n  ros__parameters:\n    mass:\n      sprung_mass_kg: {mass}\n")
    return path


def test_a_list_of_overlays_is_laid_over_the_default_car(tmp_path):
    frag = _frag(tmp_path / "frag.yaml", 231.0)
    space = _space({"base_config": [str(frag)], "parameters": [ROW]}, tmp_path / "x.json")
    default = load_params(REPO / "config" / "vehicle.yaml", VehicleParams, "vehicle_simulator")
    assert space.base.mass.sprung_mass_kg == 231.0
    assert space.base.replace(mass=default.mass) == default


def test_one_named_file_is_the_base_itself(tmp_path):
    whole = tmp_path / "car.yaml"
    whole.write_text((REPO / "config" / "vehicle.yaml").read_text())
    space = _space({"base_config": str(whole), "parameters": [ROW]}, tmp_path / "x.json")
    assert space.base == load_params(whole, VehicleParams, "vehicle_simulator")
    assert _space({"base_config": None, "parameters": [ROW]}, tmp_path / "x.json").base == space.base
