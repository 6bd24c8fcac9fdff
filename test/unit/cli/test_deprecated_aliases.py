"""Former option spellings: hidden, working as the new name, with a one-line notice on stderr."""

from __future__ import annotations

import pytest

from baja_sim.cli.main import build_parser, main
from baja_sim.cli.parser import DeprecatedAlias, leaf_parser

#: (command, old spelling and value, new spelling and value): each family of renamed options.
RENAMED = [
    (["ride"], ["--config", "a.yaml"], ["--vehicle", "a.yaml"]),
    (["ride"], ["--duration", "3"], ["--duration-s", "3"]),
    (["ride"], ["--control", "skyhook"], ["--law", "skyhook"]),
    (["ride"], ["--gain", "900"], ["--gain-nspm", "900"]),
    (["handling"], ["--maneuver", "slalom"], ["--scenario", "slalom"]),
    (["quarter-car"], ["--ms", "200"], ["--sprung-mass-kg", "200"]),
    (["quarter-car"], ["--cs", "300"], ["--damping-nspm", "300"]),
    (["graph", "run"], ["--bag", "b"], ["--out", "b"]),
    (["replay", "x"], ["--speed", "cvt"], ["--speed-source", "cvt"]),
    (["hil", "x"], ["--tail", "1"], ["--tail-s", "1"]),
    (["tyre"], ["--fz", "700"], ["--fz-n", "700"]),
    (["damper", "table"], ["--save-data", "d"], ["--out", "d"]),
    (["damper", "inverse"], ["--acceleration", "-1"], ["--acceleration-mps2", "-1"]),
    (["config", "show", "vehicle_simulator"], ["--file", "f.yaml"], ["--params-file", "f.yaml"]),
    (["calibrate"], ["--config", "a.yaml"], ["--vehicle", "a.yaml"]),
    (["identify", "unit", "d.csv"], ["--config", "a.yaml"], ["--vehicle", "a.yaml"]),
    (["report", "study"], ["--validation-duration", "2"], ["--validation-duration-s", "2"]),
    (["car", "run", "x"], ["--restart-delay", "1"], ["--restart-delay-s", "1"]),
]

#: What every command of RENAMED needs besides the option under test.
REQUIRED = {
    "graph": [],
    "sweep": ["--scenario", "ride", "--law", "skyhook", "--gains-nspm", "0", "--c-fac", "0", "--out", "o"],
    "report": ["--out", "o"],
    "calibrate": ["--out", "o.yaml"],
    "car": ["--hardware-sim", "--out", "o"],
    "damper": ["--velocity-mps", "0.1", "--force-n", "100"],
    "replay": ["--mode", "validate"],
    "tyre": ["--slip-angle-deg", "1"],
}


def _parse(argv):
    args, extras = build_parser().parse_known_args(argv)
    assert extras == []
    return {k: v for k, v in vars(args).items() if k != "func"}


def _required(command, old):
    extra = list(REQUIRED.get(command[0], []))
    if command[0] == "damper" and command[1] == "table":
        extra = []
    if command[0] == "graph" and old[0] != "--bag":
        extra = ["--out", "b"]
    return extra


@pytest.mark.parametrize(("command", "old", "new"), RENAMED, ids=lambda v: " ".join(v) if isinstance(v, list) else v)
def test_a_former_spelling_sets_the_new_option_and_says_so(command, old, new, capsys):
    extra = _required(command, old)
    capsys.readouterr()
    assert _parse([*command, *old, *extra]) == _parse([*command, *new, *extra])
    err = capsys.readouterr().err.strip().splitlines()
    parser = build_parser()
    prog = leaf_parser(parser, parser.parse_known_args([*command, *new, *extra])[0]).prog
    assert err == [f"{prog}: {old[0]} is deprecated, use {new[0]}"]


def test_a_required_option_may_be_given_in_either_spelling(capsys):
    rest = ["--c-fac", "0", "--out", "o", "--law", "skyhook", "--gains-nspm", "0"]
    assert _parse(["sweep", "--test", "ride", *rest]) == _parse(["sweep", "--scenario", "ride", *rest])
    with pytest.raises(SystemExit) as exc:
        _parse(["sweep", *rest])
    assert exc.value.code == 2
    assert "the following arguments are required: --scenario" in capsys.readouterr().err


def test_a_former_unit_is_converted_to_the_new_one(capsys):
    # quarter-car --speed-ms took m/s; --speed-kmh takes km/h
    assert _parse(["quarter-car", "--speed-ms", "20"])["speed_kmh"] == pytest.approx(72.0, rel=1e-12)
    assert "--speed-ms is deprecated, use --speed-kmh" in capsys.readouterr().err


def test_a_retired_flag_is_accepted_with_what_replaced_it(capsys):
    rest = ["--scenario", "ride", "--law", "skyhook", "--gains-nspm", "0", "--c-fac", "0", "--out", "o"]
    args = _parse(["sweep", *rest, "--no-plots"])
    assert args["plot"] is None  # no figures: as without the flag
    assert capsys.readouterr().err.strip() == (
        "baja sweep: --no-plots is deprecated, the figures are written only with --plot DIR"
    )


def test_a_repeated_alias_appends_as_the_new_option(capsys):
    assert _parse(["ride", "--config", "a.yaml", "--vehicle", "b.yaml"])["vehicle"] == ["a.yaml", "b.yaml"]


def _parsers():
    stack = [build_parser()]
    while stack:
        p = stack.pop()
        yield p
        for action in p._actions:
            if isinstance(getattr(action, "choices", None), dict):
                stack.extend(action.choices.values())


def test_aliases_are_hidden_from_help_and_never_suggested(capsys):
    aliases = 0
    for p in _parsers():
        help_text = p.format_help()
        for name, action in p._option_string_actions.items():
            if isinstance(action, DeprecatedAlias):
                aliases += 1
                assert name not in p.option_names()
                assert f"{name} " not in help_text and f"{name}\n" not in help_text, (p.prog, name)
    assert aliases >= 30
    # a typo near a former spelling gets the current one
    with pytest.raises(SystemExit):
        main(["ride", "--confg", "a.yaml"])
    assert "did you mean --config" not in capsys.readouterr().err
