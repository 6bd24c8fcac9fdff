"""Whole option names, 'did you mean', the full sub-command in errors, a quiet broken pipe."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from baja_sim.cli.main import EXIT_BROKEN_PIPE, build_parser, main
from baja_sim.cli.parser import BajaArgumentParser, leaf_parser


def _usage_error(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code, capsys.readouterr().err.strip().splitlines()[-1]


def test_an_abbreviated_option_is_refused_and_the_whole_name_offered(capsys):
    # argparse's default would run `ride --speed 25` as --speed-kmh 25
    code, line = _usage_error(capsys, ["ride", "--speed", "25"])
    assert code == 2
    assert line == "baja ride: error: unrecognized arguments: --speed 25; did you mean --speed-kmh?"


def test_a_misspelt_option_gets_the_nearest_spelling(capsys):
    code, line = _usage_error(capsys, ["ride", "--sped-kmh", "25"])
    assert code == 2 and line.endswith("did you mean --speed-kmh?")
    assert line.startswith("baja ride: error: unrecognized arguments: --sped-kmh 25")


def test_each_of_several_typos_is_named_with_its_correction(capsys):
    _, line = _usage_error(capsys, ["ride", "--sped-kmh", "2", "--sed=3"])
    assert "--speed-kmh (for --sped-kmh)" in line and "--seed (for --sed)" in line


def test_nothing_is_suggested_for_a_word_far_from_every_option(capsys):
    _, line = _usage_error(capsys, ["ride", "--xyzzy-quux"])
    assert line == "baja ride: error: unrecognized arguments: --xyzzy-quux"


def test_a_misspelt_command_gets_the_nearest_command(capsys):
    _, line = _usage_error(capsys, ["rid"])
    assert line.endswith("; did you mean 'ride'?") and "invalid choice: 'rid'" in line


def test_a_misspelt_nested_action_gets_the_nearest_action(capsys):
    _, line = _usage_error(capsys, ["bag", "imprt"])
    assert line.startswith("baja bag: error:") and line.endswith("did you mean 'import'?")


def test_every_sub_command_parser_refuses_abbreviations():
    parser = build_parser()
    seen = 0
    stack = [parser]
    while stack:
        p = stack.pop()
        assert isinstance(p, BajaArgumentParser) and p.allow_abbrev is False, p.prog
        seen += 1
        for action in p._actions:
            if hasattr(action, "choices") and isinstance(action.choices, dict):
                stack.extend(action.choices.values())
    assert seen > 20  # the top level, every command and every nested action


def test_the_leaf_parser_is_the_innermost_selected_command():
    parser = build_parser()
    args, _ = parser.parse_known_args(["bag", "recover", "x.mcap", "--out", "y"])
    assert leaf_parser(parser, args).prog == "baja bag recover"
    args, _ = parser.parse_known_args(["ride"])
    assert leaf_parser(parser, args).prog == "baja ride"


def test_a_reader_that_closes_the_pipe_ends_quietly():
    # `baja config show ... | head -1` once head has left: every write gets EPIPE.
    # The read end is closed before the child starts, so the first write fails.
    code = "import sys; from baja_sim.cli.main import main; sys.exit(main(['config', 'show', 'damper_controller']))"
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        proc = subprocess.run(
            [sys.executable, "-c", code], stdout=write_end, stderr=subprocess.PIPE, timeout=300, check=False
        )
    finally:
        os.close(write_end)
    assert proc.stderr == b""
    assert proc.returncode == EXIT_BROKEN_PIPE
