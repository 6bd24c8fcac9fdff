"""A control option out of range is named as the user typed it, with the range the law declares."""

from __future__ import annotations

import pytest

from baja_control.control.params import LawParams
from baja_sim.cli.main import main


def _spec(key):
    return next(leaf.spec for leaf in LawParams.leaves() if leaf.name == key)


@pytest.mark.parametrize(
    ("argv", "option", "key"),
    [
        (["--law", "skyhook", "--gain-nspm", "-5"], "--gain-nspm", "gain_nspm"),
        (["--law", "skyhook", "--gain-nspm", "nan"], "--gain-nspm", "gain_nspm"),
        (["--law", "hybrid", "--bias", "2"], "--bias", "bias"),
    ],
)
def test_out_of_range_law_options_name_the_option_and_the_declared_range(capsys, argv, option, key):
    assert main(["ride", "--duration-s", "1", *argv]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    spec = _spec(key)
    assert len(lines) == 1 and lines[0].startswith(f"baja ride: error: {option} ")
    assert f"expected {spec.lo:g} .. {spec.hi:g}" in lines[0]
    assert "LawParams" not in lines[0] and f"key '{key}'" not in lines[0]


def test_the_range_edges_are_accepted_by_the_option_check():
    from baja_sim.cli.control_options import check_law_option

    spec = _spec("gain_nspm")
    check_law_option("--gain-nspm", "gain_nspm", spec.lo)
    check_law_option("--gain-nspm", "gain_nspm", spec.hi)
