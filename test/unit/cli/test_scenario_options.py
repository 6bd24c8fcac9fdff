"""An option the scenario does not read is refused in one line naming it and why."""

from __future__ import annotations

import pytest

from baja_sim.cli.main import main

SWEEP = ["sweep", "--law", "skyhook", "--gains-nspm", "0", "--c-fac", "0.5"]


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        ([*SWEEP, "--scenario", "slalom", "--road", "bump"], "--road bump"),
        ([*SWEEP, "--scenario", "single_lane_change", "--duration-s", "5"], "--duration-s 5.0"),
        ([*SWEEP, "--scenario", "double_lane_change", "--seed", "3"], "--seed 3"),
        (["graph", "run", "--scenario", "slalom", "--road", "bump"], "--road bump"),
        (["graph", "run", "--scenario", "bump", "--seed", "2"], "--seed 2"),
    ],
)
def test_an_option_the_scenario_ignores_is_refused(argv, option, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*argv, "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert option in lines[0] and "only the ride reads it" in lines[0]
    assert lines[0].startswith(f"baja {argv[0]}{' run' if argv[0] == 'graph' else ''}: error: ")
    assert not out.exists()  # refused before anything was written
