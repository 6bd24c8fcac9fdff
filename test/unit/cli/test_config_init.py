"""``baja config init DIR``: a commented copy of the car's files that baja then reads first."""

from __future__ import annotations

import json

import pytest
import yaml

from baja_control.errors import ConfigError
from baja_control.params.paths import SOURCE_CONFIG_DIR, config_dir
from baja_sim import config_scaffold
from baja_sim.cli.main import main
from baja_sim.config_scaffold import CAR_FILES, init_config


def test_every_file_is_copied_with_a_header_and_the_same_content(tmp_path):
    made = init_config(tmp_path / "mycar", source=SOURCE_CONFIG_DIR)
    assert made.files == CAR_FILES
    for name in CAR_FILES:
        copy, original = made.directory / name, SOURCE_CONFIG_DIR / name
        if name.endswith(".yaml"):
            text = copy.read_text()
            assert text.startswith("# Parameters of your car") and f"BAJA_CONFIG_DIR={made.directory}" in text
            assert yaml.safe_load(text) == yaml.safe_load(original.read_text())
        elif name.endswith(".dbc"):
            assert copy.read_bytes() == original.read_bytes()


def test_the_copied_tyre_file_reads_as_the_shipped_one(tmp_path):
    from baja_sim.tyre.tir import load_tir

    made = init_config(tmp_path / "mycar", source=SOURCE_CONFIG_DIR)
    assert made.directory.joinpath("baja_razr.tir").read_text().startswith("$ Parameters of your car")
    from dataclasses import replace

    copied, shipped = load_tir(made.directory / "baja_razr.tir"), load_tir(SOURCE_CONFIG_DIR / "baja_razr.tir")
    assert copied.source_file.endswith("mycar/baja_razr.tir")
    assert replace(copied, source_file=shipped.source_file) == shipped


def test_with_baja_config_dir_set_commands_read_the_copy(tmp_path, monkeypatch):
    from baja_sim.api import load_vehicle

    made = init_config(tmp_path / "mycar", source=SOURCE_CONFIG_DIR)
    shipped = load_vehicle()
    vehicle = made.directory / "vehicle.yaml"
    data = yaml.safe_load(vehicle.read_text())
    section = next(iter(data.values()))["ros__parameters"]
    section["passive_damper"]["c_fac"] = 0.5 if shipped.passive_damper.c_fac != 0.5 else 0.25
    vehicle.write_text(yaml.safe_dump(data))
    monkeypatch.setenv("BAJA_CONFIG_DIR", str(made.directory))
    assert config_dir() == made.directory
    assert load_vehicle().passive_damper.c_fac == section["passive_damper"]["c_fac"]


def test_a_directory_with_anything_in_it_is_refused_and_left_alone(tmp_path):
    target = tmp_path / "mine"
    target.mkdir()
    (target / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="is not empty"):
        init_config(target, source=SOURCE_CONFIG_DIR)
    assert [p.name for p in target.iterdir()] == ["notes.txt"]
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(ConfigError, match="is not a directory"):
        init_config(tmp_path / "a_file", source=SOURCE_CONFIG_DIR)


def test_an_empty_directory_is_filled(tmp_path):
    (tmp_path / "empty").mkdir()
    made = init_config(tmp_path / "empty", source=SOURCE_CONFIG_DIR)
    assert all((made.directory / name).is_file() for name in CAR_FILES)


def test_an_interrupted_copy_leaves_no_directory_and_no_staging(tmp_path, monkeypatch):
    calls = []

    def fail_on_second(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return src

    monkeypatch.setattr(config_scaffold.shutil, "copyfile", fail_on_second)
    with pytest.raises(KeyboardInterrupt):
        init_config(tmp_path / "mycar", source=SOURCE_CONFIG_DIR)
    assert list(tmp_path.iterdir()) == []


def test_the_command_prints_the_export_line_and_json_lists_the_files(tmp_path, capsys):
    assert main(["config", "init", str(tmp_path / "a")]) == 0
    out = capsys.readouterr().out
    assert f"export BAJA_CONFIG_DIR={tmp_path / 'a'}" in out
    assert main(["config", "init", str(tmp_path / "b"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["files"] == list(CAR_FILES)
    assert main(["config", "init", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("baja config init: error:") and "is not empty" in err[0]
