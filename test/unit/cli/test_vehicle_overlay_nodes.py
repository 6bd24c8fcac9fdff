"""``--vehicle`` for the node commands (files only, no ROS): the controllers of ``replay`` /
``hil`` run on the recorded car with the overlays laid over it; ``graph run`` names its law."""

from __future__ import annotations

from pathlib import Path

import yaml

from baja_control.control.params import SystemControllerParams
from baja_control.params import load_params, load_params_files, node_section, read_yaml
from baja_sim.bag.replay import _param_files
from baja_sim.cli.graph_cmd import _law
from baja_sim.desk_graph.vehicle_link import VEHICLE_READERS
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]


def test_the_controllers_get_the_recorded_car_with_the_overlay(tmp_path):
    bag = tmp_path / "bag"  # an imported drive: no run/ folder, the configuration's car
    bag.mkdir()
    work = tmp_path / "work"
    frag = tmp_path / "frag.yaml"
    frag.write_text("/vehicle_simulator:\n  ros__parameters:\n    mass:\n      sprung_mass_kg: 233.0\n")
    files = _param_files(bag, work, (), (frag,))
    link = work / "vehicle_link.yaml"
    for node in VEHICLE_READERS:
        section = node_section(read_yaml(link), node, str(link))
        assert section["graph"]["vehicle_file"] == str((work / "vehicle.yaml").resolve())
    assert all(fs[-1] == link for fs in files.values())  # last: the overlays win over --params-file
    car = load_params(work / "vehicle.yaml", VehicleParams, "vehicle_simulator")
    base = load_params(REPO / "config" / "vehicle.yaml", VehicleParams, "vehicle_simulator")
    assert car.mass.sprung_mass_kg == 233.0
    assert car.replace(mass=base.mass) == base
    # without overlays nothing is added
    assert not any(link in fs for fs in _param_files(bag, tmp_path / "w2", ()).values())


def test_graph_run_names_the_law_its_controller_ran(tmp_path):
    run = tmp_path / "bag" / "run"
    run.mkdir(parents=True)
    (run / "00-control.yaml").write_text((REPO / "config" / "control.yaml").read_text())
    expected = load_params(REPO / "config" / "control.yaml", SystemControllerParams, "system_controller").law
    assert _law(tmp_path / "bag", "") == {
        "control": expected.law,
        "gain_nspm": expected.gain_nspm,
        "bias": expected.bias,
    }
    (run / "overrides.yaml").write_text(
        yaml.safe_dump({"/system_controller": {"ros__parameters": {"law": {"law": "groundhook", "gain_nspm": 500.0}}}})
    )
    law = _law(tmp_path / "bag", "")
    assert law["control"] == "groundhook" and law["gain_nspm"] == 500.0
    files = [run / "00-control.yaml", run / "overrides.yaml"]
    assert load_params_files(files, SystemControllerParams, "system_controller").law.law == "groundhook"
