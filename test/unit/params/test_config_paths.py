"""The configuration directory: the source checkout, an installed share found through the
ament index, or a one-line error (never the parameters' code defaults); the commands name
the files they read."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from baja_control.errors import ConfigError, FileFormatError
from baja_control.params import paths
from baja_control.recording import typestore as ts

REPO = Path(__file__).resolve().parents[3]


def _fake_install(prefix: Path, packages: dict[str, dict[str, str]]) -> Path:
    """An ament prefix: the index marker and share/<package>/<files> of each package."""
    index = prefix / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True)
    for pkg, files in packages.items():
        (index / pkg).write_text("")
        for name, text in files.items():
            f = prefix / "share" / pkg / name
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(text)
    return prefix


@pytest.fixture
def installed(monkeypatch, tmp_path):
    """This code run as an installed package: no source checkout beside it, no BAJA_CONFIG_DIR,
    no package in sys.prefix."""
    monkeypatch.setattr(paths, "SOURCE_TREE", tmp_path / "site-packages")
    monkeypatch.setattr(paths, "SOURCE_CONFIG_DIR", tmp_path / "site-packages" / "config")
    monkeypatch.setattr(paths.sys, "prefix", str(tmp_path / "empty-prefix"))
    monkeypatch.delenv("BAJA_CONFIG_DIR", raising=False)
    return tmp_path


def test_a_checkout_reads_its_own_config():
    assert paths.source_checkout() == REPO
    assert paths.config_dir() == REPO / "config"
    assert paths.resolve_config("vehicle.yaml") == REPO / "config" / "vehicle.yaml"


def test_an_install_resolves_its_share_through_the_ament_index(installed, monkeypatch):
    vehicle = (REPO / "config" / "vehicle.yaml").read_text()
    prefix = _fake_install(installed / "install", {"baja": {"config/vehicle.yaml": vehicle}})
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert paths.config_dir() == prefix / "share" / "baja" / "config"
    assert paths.resolve_config("vehicle.yaml") == prefix / "share" / "baja" / "config" / "vehicle.yaml"


def test_a_share_without_the_index_marker_is_not_an_install(installed, monkeypatch):
    prefix = installed / "install"
    (prefix / "share" / "baja" / "config").mkdir(parents=True)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    with pytest.raises(ConfigError):
        paths.config_dir()


def test_no_config_directory_is_a_one_line_error(installed, monkeypatch, capsys):
    from baja_sim.cli.main import main

    monkeypatch.setenv("AMENT_PREFIX_PATH", str(installed / "nothing-here"))
    with pytest.raises(ConfigError) as exc:
        paths.resolve_config("vehicle.yaml")
    msg = str(exc.value)
    assert "\n" not in msg and "no configuration directory" in msg and "BAJA_CONFIG_DIR" in msg
    # the command stops with that line instead of running the code defaults
    assert main(["ride", "--road", "flat", "--duration-s", "1.5", "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "no configuration directory" in err


def test_a_missing_file_in_the_directory_is_named(installed, monkeypatch):
    prefix = _fake_install(installed / "install", {"baja": {"config/control.yaml": "{}\n"}})
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    with pytest.raises(ConfigError, match=re.escape("--vehicle: 'vehicle.yaml': no such file; looked in")) as exc:
        paths.resolve_config("vehicle.yaml", key="--vehicle")
    assert "--vehicle" in str(exc.value) and str(prefix / "share" / "baja" / "config") in str(exc.value)


def test_ride_names_the_files_it_read(capsys, tmp_path):
    from baja_sim.cli.main import main

    vehicle = tmp_path / "car.yaml"
    vehicle.write_text((REPO / "config" / "vehicle.yaml").read_text())
    assert (
        main(["ride", "--road", "flat", "--duration-s", "1.5", "--vehicle", str(vehicle), "--law", "skyhook", "--json"])
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    # the default car, the file laid over it, the control file
    assert out["config"] == [str(REPO / "config" / "vehicle.yaml"), str(vehicle), str(REPO / "config" / "control.yaml")]
    assert main(["ride", "--road", "flat", "--duration-s", "1.5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["config"] == [str(REPO / "config" / "vehicle.yaml")]


def test_message_definitions_from_the_installed_share(installed, monkeypatch):
    msg = (REPO / "baja_msgs" / "msg" / "DaqSample.msg").read_text()
    prefix = _fake_install(installed / "install", {"baja_msgs": {"msg/DaqSample.msg": msg}})
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert ts.baja_msg_dir() == prefix / "share" / "baja_msgs" / "msg"


def test_message_definitions_missing_is_a_one_line_error(installed, monkeypatch):
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(installed / "nothing-here"))
    with pytest.raises(FileFormatError) as exc:
        ts.baja_msg_dir()
    assert "\n" not in str(exc.value) and "baja_msgs" in str(exc.value)
