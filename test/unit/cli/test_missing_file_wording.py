"""One wording for a missing file on every command: ``<option or field>: '<path>': no such file``."""

from __future__ import annotations

import re

import pytest

from baja_control.errors import missing_file
from baja_sim.cli.main import main

#: The one form, as a command prints it: ``baja <command>: error: <who>: '<path>': no such file``.
FORM = re.compile(
    r"^baja [a-z -]+: error: (?P<who>[^:]+): '(?P<path>[^']*nope[^']*)': no such (file|file or directory|directory)"
)


@pytest.mark.parametrize(
    ("argv", "who"),
    [
        (["ride", "--vehicle", "{d}/nope.yaml"], "--vehicle"),
        (["config", "check", "{d}/nope.yaml"], "parameter file"),
        (["config", "show", "vehicle_simulator", "--params-file", "{d}/nope.yaml"], "parameter file"),
        (["damper", "fit", "--model", "bingham", "--data", "{d}/nope.csv"], "CSV file"),
        (["bag", "info", "{d}/nope"], "bag"),
        (["bag", "import", "{d}/nope.csv", "--channels", "channels/seed_edaq.yaml", "--out", "{d}/b"], "CSV file"),
        (["bag", "import", "{d}/x.csv", "--channels", "{d}/nope.yaml", "--out", "{d}/b"], "--channels"),
        (["replay", "{d}/nope", "--mode", "validate"], "bag"),
        (["report", "study", "--out", "{d}/r", "--vehicle", "{d}/nope.yaml", "--studies", "quick"], "--vehicle"),
        (["calibrate", "--out", "{d}/nope/fit.yaml", "--quick"], "--out"),
    ],
)
def test_a_missing_input_is_worded_one_way(capsys, tmp_path, argv, who):
    (tmp_path / "x.csv").write_text("Time\n0\n")
    assert main([a.format(d=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    m = FORM.match(err)
    assert m is not None, err
    assert m["who"] == who and m["path"].startswith(str(tmp_path))


def test_the_helper_is_the_form():
    assert missing_file("--vehicle", "/a/b.yaml") == "--vehicle: '/a/b.yaml': no such file"
    assert missing_file("x", "d", "expected one", kind="directory") == "x: 'd': no such directory; expected one"


def test_a_node_parameter_is_named_as_a_parameter(tmp_path):
    from baja_control.errors import ConfigError
    from baja_control.params.paths import resolve_config

    with pytest.raises(ConfigError) as exc:
        resolve_config(tmp_path / "nosuch.dbc", "dbc_file")
    assert str(exc.value).startswith(f"parameter 'dbc_file': '{tmp_path / 'nosuch.dbc'}': no such file")


def test_a_directory_that_is_not_a_bag_names_the_missing_metadata(capsys, tmp_path):
    (tmp_path / "notes.txt").write_text("not a bag\n")
    assert main(["replay", str(tmp_path), "--mode", "validate"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"baja replay: error: bag: '{tmp_path / 'metadata.yaml'}': no such file;")
    assert "Expected metadata" not in err and err.count("\n") == 1
