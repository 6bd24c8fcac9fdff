"""The one loader of the plant's vehicle file (baja_sim.api.load_vehicle), as the replay and
the sample bags use it: what baja_control.params.load_params builds, and its errors."""

from __future__ import annotations

import re

import pytest

from baja_control.errors import ConfigError
from baja_control.params import load_params
from baja_control.params.paths import resolve_config
from baja_sim.api import load_vehicle
from baja_sim.vehicle_params import VehicleParams

from .conftest import SAMPLES


@pytest.mark.parametrize("path", [resolve_config("vehicle.yaml"), SAMPLES / "synthetic_bump.vehicle.yaml"])
def test_same_params_as_load_params(path):
    assert load_vehicle(path) == load_params(path, VehicleParams, "vehicle_simulator")


def test_c_fac_is_applied_and_checked():
    assert load_vehicle(c_fac=0.2).passive_damper.c_fac == 0.2
    with pytest.raises(ConfigError, match="c_fac"):
        load_vehicle(c_fac=1.5)


def test_errors_are_load_params_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("/vehicle_simulator:\n  ros__parameters: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_vehicle(bad)
    other = tmp_path / "other.yaml"
    other.write_text("/someone_else:\n  ros__parameters: {}\n")
    with pytest.raises(ConfigError, match="vehicle_simulator"):
        load_vehicle(other)
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("/vehicle_simulator:\n  ros__parameters:\n    no_such_group: 1\n")
    with pytest.raises(ConfigError):
        load_vehicle(unknown)
    with pytest.raises(ConfigError, match=re.escape("absent.yaml': no such file")):
        load_vehicle(tmp_path / "absent.yaml")
