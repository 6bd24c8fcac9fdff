"""Every ``baja`` line of the README's command-line block runs, in order, in-process.

The lines run in a scratch directory laid out as the repository root (``config`` and
``bags/samples`` linked, everything else written there), so the README's relative paths
work and nothing lands in the checkout. Durations are shortened (:data:`SHORTER`); the lines
that need the ROS 2 graph or take minutes are skipped with the reason (:data:`SKIPPED`),
each covered by its own test. Each line must exit 0, print no deprecation notice (the
README uses the current spellings), print parseable JSON when it asks for ``--json``, and
leave every file it lists under ``files``.
"""

from __future__ import annotations

import glob
import json
import os
import re
import shlex
from pathlib import Path

import pytest

from baja_sim.cli.main import main

REPO = Path(__file__).resolve().parents[3]
README = REPO / "README.md"
PREFIX = ".venv/bin/baja "

#: Lines not run here (test/unit needs no ROS; minutes of CPU): matched on the start of the line.
SKIPPED = {
    "graph run": "starts the ROS 2 node graph (test/ros/test_graph.py runs it)",
    "replay bags/try1": "reads the bag of `graph run` (ROS; test/ros/test_replay.py)",
    "bag recover bags/try1": "reads the bag of `graph run` (ROS; test/unit/hostile/test_bag_recover_damage.py)",
    "report study": "several minutes of ride grids (test/unit/studies/test_report_cmd.py and "
    "test_report_study_cli.py run it with 1.5 s rides and 2 members)",
}

#: Options appended or replaced to keep the CPU bounded: command -> [option, value or None].
SHORTER = {
    "ride": [("--duration-s", "1.5")],
    "quarter-car": [("--duration-s", "5")],
    "sweep": [("--duration-s", "1.5")],
    "calibrate": [("--quick", None), ("--quiet", None)],
}


def readme_lines() -> list[str]:
    """The ``baja`` lines of the command-line section's sh block, comments removed."""
    section = README.read_text(encoding="utf-8").split("## Command line", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```sh\n(.*?)```", section, flags=re.DOTALL)
    assert len(blocks) == 1, "the command-line section has one sh block"
    lines = []
    for raw in blocks[0].splitlines():
        if raw.strip():
            assert raw.startswith(PREFIX), f"not a baja command: {raw!r}"
            lines.append(re.split(r"\s+#\s", raw[len(PREFIX) :], maxsplit=1)[0].strip())
    return lines


def _argv(line: str) -> list[str]:
    """The line's arguments as the shell would pass them (globs expanded), shortened."""
    argv = []
    for word in shlex.split(line):
        matches = sorted(glob.glob(word)) if any(c in word for c in "*?[") else []
        argv.extend(matches or [word])
    for option, value in SHORTER.get(argv[0], []):
        if option in argv:
            if value is not None:
                argv[argv.index(option) + 1] = value
        else:
            argv += [option] if value is None else [option, value]
    return argv


def _skip_reason(line: str) -> str | None:
    return next((why for start, why in SKIPPED.items() if line.startswith(start)), None)


LINES = readme_lines()


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    """A scratch repository root: the config and the sample bags linked, the cwd for every line."""
    d = tmp_path_factory.mktemp("readme")
    (d / "config").symlink_to(REPO / "config")
    (d / "bags").mkdir()
    (d / "bags" / "samples").symlink_to(REPO / "bags" / "samples")
    before = os.getcwd()
    os.chdir(d)
    yield d
    os.chdir(before)


def test_the_readme_lists_the_commands_and_every_skip_is_used():
    assert len(LINES) >= 20
    for start in SKIPPED:
        assert any(line.startswith(start) for line in LINES), f"SKIPPED entry {start!r} matches no README line"
    firsts = {shlex.split(line)[0] for line in LINES}
    assert set(SHORTER) <= firsts


@pytest.mark.parametrize("line", LINES)
def test_a_readme_line_runs(line, root, capsys):
    why = _skip_reason(line)
    if why is not None:
        pytest.skip(why)
    code = main(_argv(line))
    out, err = capsys.readouterr()
    assert code == 0, f"{line}: exit {code}\n{err[-2000:]}"
    assert "is deprecated" not in err, err
    assert out.strip(), f"{line}: printed nothing"
    if "--json" in line:
        data = json.loads(out)
        for f in data.get("files", []) if isinstance(data, dict) else []:
            assert (root / f).exists(), f"{line}: lists {f}, which is not there"


def documented_lines() -> list[tuple[str, str]]:
    """(file, command) of every ``baja`` line in a code block of the README and docs/*.md
    (synopsis lines with ``[``, ``|`` or ``…`` placeholders left out)."""
    out = []
    for path in [README, *sorted((REPO / "docs").glob("*.md"))]:
        for block in re.findall(r"```[a-z]*\n(.*?)```", path.read_text(encoding="utf-8"), flags=re.DOTALL):
            for raw in block.splitlines():
                line = re.split(r"\s+#\s", raw.strip(), maxsplit=1)[0]
                for prefix in (PREFIX, "baja "):
                    if line.startswith(prefix) and not any(c in line for c in "[|…"):
                        out.append((path.name, line[len(prefix) :]))
                        break
    return out


DOCUMENTED = documented_lines()


@pytest.mark.parametrize(("where", "line"), DOCUMENTED)
def test_every_documented_command_line_parses_in_the_current_spelling(where, line, capsys):
    # the lines not run above (the graph, the reports, the docs' own data) at least parse
    # with today's options, and none uses a former spelling
    from baja_sim.cli.main import build_parser

    parser = build_parser()
    args, extras = parser.parse_known_args(shlex.split(line))
    assert extras == [], f"{where}: {line}: unknown {extras}"
    assert getattr(args, "func", None) is not None, f"{where}: {line}: no command"
    assert "is deprecated" not in capsys.readouterr().err, f"{where}: {line}"


def test_the_docs_have_command_lines():
    assert sum(where != README.name for where, _ in DOCUMENTED) >= 8
