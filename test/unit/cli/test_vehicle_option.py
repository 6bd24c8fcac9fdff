"""``--vehicle FILE``: overlays on the default car, later files winning, every file named."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from baja_control.errors import ConfigError
from baja_control.params import load_params
from baja_sim.cli.main import build_parser, main
from baja_sim.cli.vehicle_options import vehicle_from_args
from baja_sim.testing.fragments import mass_fragment
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]
DEFAULT = REPO / "config" / "vehicle.yaml"


_fragment = mass_fragment  # a vehicle overlay: the sprung mass [kg] (and the roll inertia [kg m^2])


def _car(argv):
    args, _ = build_parser().parse_known_args(argv)
    return vehicle_from_args(args)


def test_a_fragment_is_laid_over_the_default_car(tmp_path):
    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    frag = _fragment(tmp_path / "frag.yaml", base.mass.sprung_mass_kg + 12.5)
    car, files = _car(["ride", "--vehicle", str(frag)])
    assert files == [DEFAULT, frag]
    assert car.mass.sprung_mass_kg == pytest.approx(base.mass.sprung_mass_kg + 12.5, abs=1e-12)
    # everything the fragment does not name is the default car's, not the schema's
    assert car.replace(mass=base.mass) == base
    assert car.geometry.wheelbase_m != VehicleParams().geometry.wheelbase_m


def test_later_files_win(tmp_path):
    a = _fragment(tmp_path / "a.yaml", 230.0, inertia=41.0)
    b = _fragment(tmp_path / "b.yaml", 240.0)
    car, files = _car(["ride", "--vehicle", str(a), "--vehicle", str(b)])
    assert files == [DEFAULT, a, b]
    assert car.mass.sprung_mass_kg == 240.0 and car.mass.roll_inertia_kgm2 == 41.0


def test_a_file_without_a_vehicle_section_is_refused_naming_the_option(tmp_path):
    with pytest.raises(ConfigError, match=r"^--vehicle: .*control\.yaml.*vehicle_simulator"):
        _car(["ride", "--vehicle", str(REPO / "config" / "control.yaml")])


def test_the_identify_fragment_runs_as_an_extra_vehicle(tmp_path, capsys):
    # the fragment's own advice says "pass as an extra --vehicle": it must then be accepted
    from baja_sim.identify import output

    frag = _fragment(tmp_path / "identified.yaml", 250.0)
    advice = "# Merge into config/vehicle.yaml, or pass as an extra --vehicle (later files win)."
    assert advice in output._header("inertia", ["x.csv"], "m")
    assert main(["quarter-car", "--vehicle", str(frag), "--duration-s", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["config"] == [str(DEFAULT), str(frag)]


def test_config_show_lists_the_merged_car(tmp_path, capsys):
    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    frag = _fragment(tmp_path / "frag.yaml", 222.0)
    assert main(["config", "show", "vehicle_simulator", "--vehicle", str(frag), "--json"]) == 0
    rows = {r["name"]: r["value"] for r in json.loads(capsys.readouterr().out)}
    assert rows["mass.sprung_mass_kg"] == 222.0
    # the rest is the default car's (config/vehicle.yaml), not the schema's defaults
    assert rows["geometry.wheelbase_m"] == base.geometry.wheelbase_m != VehicleParams().geometry.wheelbase_m
    assert main(["config", "show", "damper_controller", "--vehicle", str(frag)]) == 2
    assert "--vehicle" in capsys.readouterr().err


def test_quarter_car_takes_the_cars_corner(tmp_path):
    from baja_sim.cli.quarter_car_cmd import params_from_args
    from baja_sim.quarter_car import QuarterCarParams, baja_corner

    def params(argv):
        return params_from_args(build_parser().parse_known_args(["quarter-car", *argv])[0])

    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    assert params([]) == (QuarterCarParams(), [])  # the generic corner, no file read
    assert params(["--axle", "front"]) == (baja_corner(base, "front"), [DEFAULT])
    frag = _fragment(tmp_path / "frag.yaml", base.mass.sprung_mass_kg + 40.0)
    heavier, files = params(["--vehicle", str(frag), "--damping-nspm", "321"])
    rear = baja_corner(base, "rear")
    assert files == [DEFAULT, frag] and heavier.damping_nspm == 321.0
    assert heavier.sprung_mass_kg > rear.sprung_mass_kg  # the rear corner of the heavier car
