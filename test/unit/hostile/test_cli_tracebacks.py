"""One line instead of a traceback: a foreign points.jsonl in a sweep folder, a ROS_DOMAIN_ID
the middleware cannot use, a lifecycle_manager that fails before its own error line."""

from __future__ import annotations

import pytest

from baja_control.errors import ConfigError
from baja_control.graph.discovery import MAX_DOMAIN_ID, check_domain_id
from baja_sim.cli.main import main
from baja_sim.desk_graph.bringup import manager_reason


def test_a_foreign_points_jsonl_is_refused_naming_its_line(tmp_path, capsys):
    (tmp_path / "points.jsonl").write_text('{"foo": 1}\n')
    argv = ["sweep", "--scenario", "ride", "--law", "skyhook", "--gains-nspm", "0", "--c-fac", "0.2"]
    rc = main([*argv, "--duration-s", "0.5", "--out", str(tmp_path), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert f"{tmp_path / 'points.jsonl'}:1" in err and "not a sweep's point record" in err
    assert (tmp_path / "points.jsonl").read_text() == '{"foo": 1}\n'  # left as it was


@pytest.mark.parametrize("value", ["237", "-1", "1e2", "x", "٣"])
def test_a_domain_id_outside_0_232_is_refused_naming_the_variable(value):
    with pytest.raises(ConfigError, match=r"ROS_DOMAIN_ID = .*expected an integer 0\.\.232"):
        check_domain_id({"ROS_DOMAIN_ID": value})


@pytest.mark.parametrize("value", ["", "  ", "0", "150", str(MAX_DOMAIN_ID)])
def test_a_usable_or_unset_domain_id_passes(value):
    check_domain_id({"ROS_DOMAIN_ID": value})


def test_graph_run_refuses_domain_237_before_starting_anything(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", "237")
    rc = main(["graph", "run", "--scenario", "ride", "--duration-s", "1", "--out", str(tmp_path / "b")])
    err = capsys.readouterr().err
    expected = (
        "baja graph run: error: ROS_DOMAIN_ID = '237'; expected an integer 0..232 "
        "(above it the middleware's ports would pass 65535)"
    )
    assert rc == 2 and err.strip().splitlines() == [expected]
    assert not (tmp_path / "b").exists()


def test_the_manager_reason_is_its_error_line_else_the_middleware_line():
    fastdds = (
        "\x1b[37;1m2026-12-25 07:32:49.285 \x1b[31;1m[\x1b[37;1mRTPS\x1b[31;1m Error] \x1b[37mCalculated port "
        "number is too high.\x1b[m\nCalculated port number is too high. Probably the domainId is over 232.\n"
    )
    assert manager_reason(fastdds, "") == "Calculated port number is too high. Probably the domainId is over 232."
    assert manager_reason(fastdds, "warn\nerror: damper_controller: configure failed: x\n") == (
        "damper_controller: configure failed: x"
    )
    assert manager_reason("", "") == ""
