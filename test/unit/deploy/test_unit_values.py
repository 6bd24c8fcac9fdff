"""Hostile values never reach a unit file: each is refused with a one-line error naming its key,
and the quoting of what does reach one reads back, the way systemd reads it, as the value."""

from __future__ import annotations

import shlex
import string
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from baja_control.deploy.cli import main
from baja_control.deploy.params import load_deployment
from baja_control.deploy.unit_values import check_path, environment, exec_word
from baja_control.errors import ConfigError

REPO = Path(__file__).resolve().parents[3]

HOSTILE_PATHS = [
    "/var/lib/baja$(touch pwned)",
    "/var/lib/baja`touch pwned`",
    "/var/lib/baja; touch pwned",
    "/var/lib/baja' && touch pwned && '",
    '/var/lib/baja" && touch pwned && "',
    "/var/lib/baja\\ x",
    "/var/lib/ba ja",
    "/var/lib/baja\ttab",
    "/var/lib/baja\nExecStartPre=/bin/touch /pwned",
    "/var/lib/%h",
    "/var/lib/${HOME}",
    "/var/lib/$HOME",
    "/var/lib/baja\x00",
    "/var/lib/baja\x1b[2J",
    "/var/lib/../../etc",
    "var/lib/baja",
    "",
]


def _write(tmp_path: Path, **changes: object) -> Path:
    doc = yaml.safe_load((REPO / "config" / "systemd" / "deploy.yaml").read_text())
    doc.update(changes)
    path = tmp_path / "deploy.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


@pytest.mark.parametrize("key", ["state_dir", "log_dir"])
@pytest.mark.parametrize("value", HOSTILE_PATHS)
def test_a_hostile_directory_is_refused_naming_its_key(tmp_path: Path, key: str, value: str) -> None:
    path = _write(tmp_path, **{key: value})
    with pytest.raises(ConfigError) as err:
        load_deployment(path)
    text = str(err.value)
    assert f"'{key}'" in text and str(path) in text and "\n" not in text


@pytest.mark.parametrize("value", [*HOSTILE_PATHS[:-3], "/etc/passwd", "../../../etc/x.xml", "config/../../x.xml"])
def test_a_hostile_dds_profile_is_refused(tmp_path: Path, value: str) -> None:
    with pytest.raises(ConfigError, match="'dds_profile'") as err:
        load_deployment(_write(tmp_path, dds_profile=value))
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("name", ["can0; reboot", "can0 up", "$(reboot)", "can%i", "can0\n", "a" * 16, "", "can/0"])
def test_a_hostile_interface_name_is_refused(tmp_path: Path, name: str) -> None:
    with pytest.raises(ConfigError, match=r"can_interfaces\[1\]\.name") as err:
        load_deployment(_write(tmp_path, can_interfaces=[{"name": "can0"}, {"name": name}]))
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("value", ["/", "/var", "/var/log", "/opt", "/usr", "/etc", "/home", "/tmp", "/var/lib"])
def test_a_system_directory_is_not_the_services(tmp_path: Path, value: str) -> None:
    # the unit makes state_dir and log_dir root's with mode 0755, and rotation works below them
    with pytest.raises(ConfigError, match="'log_dir'"):
        load_deployment(_write(tmp_path, log_dir=value))


def test_the_command_refuses_with_one_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    prefix = tmp_path / "install"
    prefix.mkdir()
    (prefix / "setup.bash").write_text("")
    units = tmp_path / "units"
    base = ["systemd", "--prefix", str(prefix), "--unit-dir", str(units), "--can-config", str(REPO / "config/can.yaml")]
    config = _write(tmp_path, state_dir="/var/lib/baja$(touch pwned)")
    assert main([*base, "--config", str(config), "--user", "baja"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "'state_dir'" in err and "'$'" in err
    # hostile options of the command line: the user, the group, the prefix
    good = _write(tmp_path)
    for extra, option in (
        (["--user", "baja;reboot"], "--user"),
        (["--user", "baja", "--group", "$(id)"], "--group"),
        (["--user", "Baja Team"], "--user"),
    ):
        assert main([*base, "--config", str(good), *extra]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and option in err, err
    odd = tmp_path / "in stall%"
    odd.mkdir()
    (odd / "setup.bash").write_text("")
    assert main(["systemd", "--prefix", str(odd), "--unit-dir", str(units), "--config", str(good), "--user", "b"]) == 2
    assert "--prefix" in capsys.readouterr().err
    assert not units.exists() and not (tmp_path / "pwned").exists()


def test_check_path_accepts_plain_paths() -> None:
    assert check_path("k", "/var/lib/baja-2.0/x_y+z") == "/var/lib/baja-2.0/x_y+z"
    assert check_path("k", "config/dds/a.xml", relative=True) == "config/dds/a.xml"
    with pytest.raises(ConfigError, match="relative"):
        check_path("k", "config/dds/a.xml")
    with pytest.raises(ConfigError, match="absolute"):
        check_path("k", "/config/dds/a.xml", relative=True)


def systemd_reads(word: str) -> list[str]:
    """How systemd splits and unescapes an Exec line's words ('$$' -> '$', '%%' -> '%' outside
    the value's own text, C escapes in double quotes)."""
    out = []
    for part in shlex.split(word):
        out.append(part.replace("$$", "\0").replace("%%", "%").replace("\0", "$"))
    return out


PRINTABLE = st.text(alphabet=string.printable.strip("\t\n\r\x0b\x0c") + "äé€", max_size=40)


@given(PRINTABLE)
def test_an_exec_word_reads_back_as_the_value(value: str) -> None:
    word = exec_word(value)
    if value:
        assert systemd_reads(word) == [value]
    # no unescaped specifier or variable: every '%' and '$' comes in pairs
    assert word.count("%") % 2 == 0 and word.replace("$$", "").count("$") == 0


@given(PRINTABLE)
def test_an_environment_assignment_reads_back(value: str) -> None:
    text = environment("ROS_LOG_DIR", value)
    (read,) = shlex.split(text)
    assert read.replace("%%", "%") == f"ROS_LOG_DIR={value}" and text.count("%") % 2 == 0


@pytest.mark.parametrize("value", ["a\nb", "a\rb", "\x00", "a\x7f"])
def test_a_line_break_or_control_character_is_never_quoted(value: str) -> None:
    with pytest.raises(ConfigError, match="one line"):
        exec_word(value)
    with pytest.raises(ConfigError, match="one line"):
        environment("X", value)
