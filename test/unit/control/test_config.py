"""config/control.yaml: every section loads, equals the declared defaults, and states units/sources."""

from pathlib import Path

import pytest
import yaml

from baja_control.control.params import SystemControllerParams
from baja_control.damper_controller.params import DamperControllerParams
from baja_control.errors import ConfigError
from baja_control.params import load_params
from baja_sim.sensors.params import SensorParams

CONFIG = Path(__file__).resolve().parents[3] / "config" / "control.yaml"


@pytest.mark.parametrize(
    "cls,node",
    [
        (SystemControllerParams, "system_controller"),
        (DamperControllerParams, "damper_controller"),
        (SensorParams, "sensor_emulator"),
    ],
)
def test_sections_load_and_match_defaults(cls, node):
    assert load_params(CONFIG, cls, node) == cls()


def test_every_value_line_has_a_unit_and_source_comment():
    lines = CONFIG.read_text().splitlines()
    for i, line in enumerate(lines):
        s = line.strip()
        if s and not s.startswith("#") and not s.endswith(":") and ":" in s:
            assert lines[i - 1].strip().startswith("# ["), f"line {i + 1} lacks its '# [unit] source' comment"


def test_wrong_value_is_rejected_with_the_key(tmp_path):
    doc = yaml.safe_load(CONFIG.read_text())
    doc["/**/damper_controller"]["ros__parameters"]["watchdog"]["stale_timeout_s"] = -1.0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match="stale_timeout_s"):
        load_params(bad, DamperControllerParams, "damper_controller")


def test_coil_ratings_have_one_source_the_vehicle_file():
    """The damper controller's section has no coil ratings: they are the vehicle's mr_damper group."""
    doc = yaml.safe_load(CONFIG.read_text())
    assert "coil" not in doc["/**/damper_controller"]["ros__parameters"]
    doc["/**/damper_controller"]["ros__parameters"]["coil"] = {"max_current_a": 2.0}
    with pytest.raises(ConfigError, match="unknown key 'coil'"):
        DamperControllerParams.from_mapping(doc["/**/damper_controller"]["ros__parameters"], origin="control.yaml")
