"""The parameter loader rejects each kind of bad input with a message naming
file, key, value and expectation; good files round-trip."""

from __future__ import annotations

import re
from dataclasses import FrozenInstanceError, dataclass
from pathlib import Path

import pytest

from baja_control.errors import ConfigError, ConfigTypeError
from baja_control.params import Params, dump_params, group, load_params, param
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]


@dataclass(frozen=True)
class Inner(Params):
    gain_nspm: float = param(1200.0, unit="N s/m", lo=0.0, hi=20000.0, source="test")
    mode: str = param("skyhook", unit="", choices=("skyhook", "groundhook"), source="test")


@dataclass(frozen=True)
class Outer(Params):
    rate_hz: int = param(100, unit="Hz", lo=1, hi=10000, source="test")
    enabled: bool = param(True, unit="", source="test")
    offsets_m: tuple[float, ...] = param((0.0, 0.0, 0.0, 0.0), unit="m", length=4, lo=-1.0, hi=1.0, source="test")
    inner: Inner = group(Inner)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "params.yaml"
    path.write_text(text)
    return path


def test_good_file_builds_frozen_typed_object(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """
/ctrl:
  ros__parameters:
    rate_hz: 200
    offsets_m: [0.1, -0.1, 0.0, 0.2]
    inner:
      gain_nspm: 4000.0
""",
    )
    p = load_params(path, Outer, "ctrl")
    assert p.rate_hz == 200 and p.inner.gain_nspm == 4000.0 and p.inner.mode == "skyhook"
    assert p.offsets_m == (0.1, -0.1, 0.0, 0.2)
    with pytest.raises(FrozenInstanceError):
        p.rate_hz = 5  # type: ignore[misc]


def test_dotted_keys_and_wildcard_section_are_merged(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        """
/**:
  ros__parameters:
    use_sim_time: true
    enabled: false
/ctrl:
  ros__parameters:
    inner.gain_nspm: 8000.0
""",
    )
    p = load_params(path, Outer, "ctrl")
    assert p.enabled is False and p.inner.gain_nspm == 8000.0


def test_round_trip_through_dump(tmp_path: Path) -> None:
    original = Outer(rate_hz=50, inner=Inner(gain_nspm=10.0, mode="groundhook"))
    path = write(tmp_path, dump_params(original, "ctrl"))
    assert load_params(path, Outer, "ctrl") == original


@pytest.mark.parametrize(
    ("body", "error", "fragments"),
    [
        ("    rate_hz: 0\n", ConfigError, ["key 'rate_hz'", "value 0", "out of range", "1 <= value <= 10000"]),
        ("    rate_hz: fast\n", ConfigTypeError, ["key 'rate_hz'", "'fast'", "expected int"]),
        ("    inner:\n      gain_nspm: 1200\n", ConfigTypeError, ["key 'inner.gain_nspm'", "1200", "write 1.0"]),
        (
            "    inner:\n      gain_nspm: -5.0\n",
            ConfigError,
            ["inner.gain_nspm", "-5.0", "0.0 <= value <= 20000.0", "[N s/m]"],
        ),
        ("    inner:\n      gain_nspm: .nan\n", ConfigError, ["inner.gain_nspm", "not finite"]),
        ("    inner:\n      mode: sky\n", ConfigError, ["inner.mode", "'sky'", "one of ['skyhook', 'groundhook']"]),
        ("    enabled: 1\n", ConfigTypeError, ["key 'enabled'", "expected bool"]),
        ("    offsets_m: [0.0, 0.0]\n", ConfigError, ["offsets_m", "length 2", "of length 4"]),
        ("    offsets_m: [0.0, 0.0, 2.0, 0.0]\n", ConfigError, ["offsets_m[2]", "2.0", "out of range"]),
        ("    gain: 3.0\n", ConfigError, ["unknown key 'gain'", "expected one of"]),
        ("    inner:\n      bogus: 3.0\n", ConfigError, ["unknown key 'inner.bogus'"]),
        ("    inner: 3.0\n", ConfigTypeError, ["key 'inner'", "not a mapping"]),
    ],
)
def test_each_bad_value_is_rejected_naming_file_key_value(
    tmp_path: Path, body: str, error: type[Exception], fragments: list[str]
) -> None:
    path = write(tmp_path, "/ctrl:\n  ros__parameters:\n" + body)
    with pytest.raises(error) as info:
        load_params(path, Outer, "ctrl")
    message = str(info.value)
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message, (fragment, message)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("/ctrl: [1, 2\n", "is not valid YAML"),
        ("- a\n- b\n", "top level is list"),
        ("/other:\n  ros__parameters: {}\n", "no section for node 'ctrl'"),
        ("/ctrl:\n  parameters: {}\n", "has no 'ros__parameters'"),
        ("/ctrl:\n  ros__parameters: 5\n", "expected a mapping"),
    ],
)
def test_malformed_files_are_rejected(tmp_path: Path, text: str, fragment: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError, match=re.escape("params.yaml")) as info:
        load_params(path, Outer, "ctrl")
    assert fragment in str(info.value)


def test_missing_file_names_the_path(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ConfigError, match=re.escape(f"parameter file: '{missing}': no such file")):
        load_params(missing, Outer, "ctrl")


def test_direct_construction_is_validated_too() -> None:
    with pytest.raises(ConfigError, match="gain_nspm"):
        Inner(gain_nspm=-1.0)


def test_shipped_vehicle_config_matches_defaults_and_cites_sources() -> None:
    p = load_params(REPO / "config" / "vehicle.yaml", VehicleParams, "vehicle_simulator")
    # The seed's numbers (Table 4-1, eq. 54-58) are what the file says.
    assert p.mass.sprung_mass_kg == 251.71
    assert (p.mass.roll_inertia_kgm2, p.mass.pitch_inertia_kgm2, p.mass.yaw_inertia_kgm2) == (53.75, 90.58, 69.16)
    for leaf in VehicleParams.leaves():
        assert leaf.spec.source.strip(), f"{leaf.name} has no source"
        assert leaf.spec.unit is not None


def test_gas_spring_preload_from_config_reproduces_seed_eq_57_58() -> None:
    import math

    s = VehicleParams().spring
    area = math.pi * (s.piston_diameter_m / 2.0) ** 2
    assert s.precharge_front_pa * area == pytest.approx(950.0, abs=0.1)
    assert s.precharge_rear_pa * area == pytest.approx(791.7, abs=0.1)


def test_cross_field_rule_is_enforced_with_origin(tmp_path: Path) -> None:
    path = write(tmp_path, "/vehicle_simulator:\n  ros__parameters:\n    spring:\n      bump_stop_onset_m: 0.2\n")
    with pytest.raises(ConfigError) as info:
        load_params(path, VehicleParams, "vehicle_simulator")
    assert "bump_stop_onset_m" in str(info.value) and "params.yaml" in str(info.value)


def test_narrow_gives_the_base_class_its_own_values() -> None:
    @dataclass(frozen=True)
    class Node(Inner):
        outer: Outer = group(Outer)

    node = Node(gain_nspm=500.0, outer=Outer(rate_hz=7))
    core = node.narrow(Inner)
    assert type(core) is Inner and core == Inner(gain_nspm=500.0)
