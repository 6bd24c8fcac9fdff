"""YAML files are bounded before they are built: alias bombs, deep nesting, non-UTF-8,
lenient numbers. Each reader of the project gives one short ConfigError, never a traceback,
a MemoryError or an expanded value in the message."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from baja_control.errors import ConfigError, ConfigTypeError

from .yamlbombs import Outer, alias_bomb, channel_map_bomb, deep_nesting

REPO = Path(__file__).resolve().parents[3]
#: An error message quotes a value capped to a few dozen characters; the whole line stays short.
MAX_MESSAGE = 400


def _file(tmp_path: Path, text: str | bytes, name: str = "params.yaml") -> Path:
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def test_alias_bomb_in_parameter_file_is_refused_before_it_expands(tmp_path: Path) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, alias_bomb())  # 9^9 = 387 M strings once expanded
    with pytest.raises(ConfigError) as info:
        load_params(path, Outer, "ctrl")
    text = str(info.value)
    assert "params.yaml" in text and "alias" in text and len(text) < MAX_MESSAGE


def test_alias_bomb_in_channel_map_is_refused(tmp_path: Path) -> None:
    from baja_sim.bag.channel_map import load_channel_map

    path = _file(tmp_path, channel_map_bomb(), "map.yaml")
    with pytest.raises(ConfigError) as info:
        load_channel_map(path)
    assert "map.yaml" in str(info.value) and len(str(info.value)) < MAX_MESSAGE


def test_alias_bomb_in_vehicle_file_of_replay_is_refused(tmp_path: Path) -> None:
    from baja_sim.api import load_vehicle

    path = _file(tmp_path, alias_bomb().replace("/ctrl", "/vehicle_simulator"), "vehicle.yaml")
    with pytest.raises(ConfigError) as info:
        load_vehicle(path)
    assert "vehicle.yaml" in str(info.value) and len(str(info.value)) < MAX_MESSAGE


def test_small_alias_use_is_still_accepted(tmp_path: Path) -> None:
    from baja_control.params import load_params

    path = _file(
        tmp_path, "/ctrl:\n  ros__parameters:\n    offsets_m: &z [0.1, 0.0, 0.0, 0.0]\n    inner: {gain_nspm: 10.0}\n"
    )
    assert load_params(path, Outer, "ctrl").offsets_m == (0.1, 0.0, 0.0, 0.0)


def test_self_referencing_alias_is_refused(tmp_path: Path) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, "/ctrl: &a\n  ros__parameters:\n    inner: *a\n")
    with pytest.raises(ConfigError, match=re.escape("params.yaml")):
        load_params(path, Outer, "ctrl")


@pytest.mark.parametrize("reader", ["params", "channel_map"])
def test_deep_nesting_gives_a_message(tmp_path: Path, reader: str) -> None:
    from baja_control.params import load_params
    from baja_sim.bag.channel_map import load_channel_map

    path = _file(tmp_path, deep_nesting(5000))
    with pytest.raises(ConfigError) as info:
        load_params(path, Outer, "ctrl") if reader == "params" else load_channel_map(path)
    assert "params.yaml" in str(info.value) and "nest" in str(info.value)


@pytest.mark.parametrize("reader", ["params", "channel_map"])
def test_non_utf8_file_gives_a_message(tmp_path: Path, reader: str) -> None:
    from baja_control.params import load_params
    from baja_sim.bag.channel_map import load_channel_map

    path = _file(tmp_path, b"/ctrl:\n  ros__parameters:\n    # caf\xe9\n    rate_hz: 10\n")
    with pytest.raises(ConfigError) as info:
        load_params(path, Outer, "ctrl") if reader == "params" else load_channel_map(path)
    text = str(info.value)
    assert "params.yaml" in text and "UTF-8" in text and "line 3" in text


def test_utf8_bom_is_accepted(tmp_path: Path) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, "\ufeff/ctrl:\n  ros__parameters:\n    rate_hz: 10\n".encode())
    assert load_params(path, Outer, "ctrl").rate_hz == 10


@pytest.mark.parametrize("text", ["1_0", "0x10", "0o12", "1:30", "+1_000"])
def test_lenient_integers_are_not_numbers_in_parameter_files(tmp_path: Path, text: str) -> None:
    """YAML 1.1 reads these as 10, 16, 10, 90, 1000; ROS 2 (rcl) as strings: a file must mean one thing."""
    from baja_control.params import load_params

    path = _file(tmp_path, f"/ctrl:\n  ros__parameters:\n    rate_hz: {text}\n")
    with pytest.raises(ConfigTypeError) as info:
        load_params(path, Outer, "ctrl")
    assert "rate_hz" in str(info.value) and "str" in str(info.value)


@pytest.mark.parametrize("text", ["1_0.0", "1_000.5e-1", "!!float 1_0", "!!int 1_0"])
def test_lenient_floats_are_not_numbers_in_parameter_files(tmp_path: Path, text: str) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, f"/ctrl:\n  ros__parameters:\n    inner:\n      gain_nspm: {text}\n")
    with pytest.raises(ConfigError):
        load_params(path, Outer, "ctrl")


@pytest.mark.parametrize(("text", "value"), [("1.0e3", 1000.0), ("1e3", 1000.0), (".5", 0.5), ("2.", 2.0)])
def test_strict_numbers_are_read(tmp_path: Path, text: str, value: float) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, f"/ctrl:\n  ros__parameters:\n    inner:\n      gain_nspm: {text}\n")
    assert load_params(path, Outer, "ctrl").inner.gain_nspm == value


def test_lenient_number_in_channel_map_is_refused(tmp_path: Path) -> None:
    from baja_sim.bag.channel_map import load_channel_map

    path = _file(
        tmp_path,
        "channel_map:\n  sample_rate_hz: 1_00.0\n  time: {column: t, unit: s}\n"
        "  columns:\n    - {column: v, channel: vbox_speed, unit: m/s}\n",
        "map.yaml",
    )
    with pytest.raises(ConfigError, match="sample_rate_hz"):
        load_channel_map(path)


def test_huge_value_in_an_error_message_is_capped(tmp_path: Path) -> None:
    from baja_control.params import load_params

    path = _file(tmp_path, "/ctrl:\n  ros__parameters:\n    rate_hz: '" + "9" * 100_000 + "'\n")
    with pytest.raises(ConfigTypeError) as info:
        load_params(path, Outer, "ctrl")
    assert "rate_hz" in str(info.value) and len(str(info.value)) < MAX_MESSAGE


def test_every_yaml_reader_goes_through_safe_yaml() -> None:
    """One bounded loader: no other module parses YAML on its own."""
    pattern = re.compile(r"yaml\.(safe_load|load|full_load|unsafe_load|compose|parse)\(|CSafeLoader")
    offenders = []
    for path in [*REPO.glob("baja_control/**/*.py"), *REPO.glob("baja_sim/**/*.py"), *REPO.glob("launch/*.py")]:
        if path.name == "safe_yaml.py":
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{path.relative_to(REPO)}:{n}")
    assert offenders == []


def test_oversized_and_endless_files_are_refused_before_reading_them_whole(tmp_path: Path) -> None:
    from baja_control.safe_yaml import YamlLimits, load_file

    big = _file(tmp_path, "a: 1\n" + "#" * 2000 + "\n")
    with pytest.raises(ConfigError, match="larger than 1000 bytes"):
        load_file(big, limits=YamlLimits(max_bytes=1000))
    with pytest.raises(ConfigError, match="is a character device; expected a regular file"):
        load_file("/dev/zero", limits=YamlLimits(max_bytes=1000))  # never ends: refused before it is read
