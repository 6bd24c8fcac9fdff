"""``baja list``: every choice the commands take is listed, each with its sentence."""

from __future__ import annotations

import json

import pytest

from baja_control.names import LAWS, ROADS, SCENARIOS
from baja_sim.catalogue import CATALOGUE, DAMPER_MODEL_TEXT, LAW_TEXT, ROAD_TEXT, SCENARIO_TEXT
from baja_sim.cli.damper_cmd import MODEL_CHOICES
from baja_sim.cli.main import build_parser, main


@pytest.mark.parametrize(
    ("names", "text"),
    [(LAWS, LAW_TEXT), (SCENARIOS, SCENARIO_TEXT), (ROADS, ROAD_TEXT), (MODEL_CHOICES, DAMPER_MODEL_TEXT)],
)
def test_every_defined_choice_has_one_sentence_and_no_sentence_names_a_missing_choice(names, text):
    assert set(text) == set(names)
    assert all(t.strip() and "\n" not in t for t in text.values())


def _choices_of(argv_prefix, option):
    parser = build_parser()
    args, _ = parser.parse_known_args(argv_prefix)
    from baja_sim.cli.parser import leaf_parser

    leaf = leaf_parser(parser, args)
    return tuple(next(a for a in leaf._actions if option in a.option_strings).choices)


def test_the_listed_laws_and_models_are_what_the_commands_accept():
    listed_laws = tuple(e.name for e in CATALOGUE["laws"])
    assert _choices_of(["ride"], "--law") == listed_laws
    listed_models = tuple(e.name for e in CATALOGUE["models"])
    assert _choices_of(["damper", "fit", "--model", "bingham", "--data", "x"], "--model") == listed_models


@pytest.mark.parametrize("kind", sorted(CATALOGUE))
def test_list_prints_one_line_per_entry_and_json_holds_the_same(kind, capsys):
    assert main(["list", kind]) == 0
    lines = capsys.readouterr().out.splitlines()
    for entry in CATALOGUE[kind]:
        assert any(line.startswith(entry.name + " ") and line.endswith(entry.text) for line in lines)
    assert main(["list", kind, "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == [e.name for e in CATALOGUE[kind]]


def test_every_listed_road_name_builds_a_road():
    from baja_sim.road.spec import parse_road_spec

    for entry in CATALOGUE["roads"]:
        spec = "iso8608:C" if entry.name == "iso8608" else entry.name
        assert parse_road_spec(spec).name == entry.name


def test_config_show_prints_each_parameters_range_as_its_spec_states(capsys):
    from baja_control.params.registry import params_class

    assert main(["config", "show", "damper_controller"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:4] == ["name", "value", "unit", "range"]
    by_name = {line.split()[0]: line for line in lines[1:]}
    for leaf in params_class("damper_controller").leaves():
        spec = leaf.spec
        line = by_name[leaf.name]
        if spec.choices:
            assert " | ".join(map(str, spec.choices)) in line
        elif spec.lo is not None and spec.hi is not None:
            assert f"{spec.lo:g} .. {spec.hi:g}" in line
        elif spec.lo is not None:
            assert f">= {spec.lo:g}" in line
