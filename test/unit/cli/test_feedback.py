"""Feedback on stderr: --quiet on every command, the compile notice, progress, verdict lines."""

from __future__ import annotations

import argparse
import io
import json
import re
import time

import pytest

from baja_sim.cli import feedback
from baja_sim.cli.main import build_parser, main
from baja_sim.cli.verdicts import hil_verdict, print_verdict, replay_verdict
from baja_sim.progress import NoProgress, PlainProgress, progress_bar


def _leaves(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
        return
    for name, child in subs[0].choices.items():
        yield from _leaves(child, (*path, name))


def test_every_command_takes_quiet():
    leaves = list(_leaves(build_parser()))
    assert len(leaves) > 20
    missing = [" ".join(p) for p, leaf in leaves if "--quiet" not in leaf._option_string_actions]
    assert missing == [], missing


def test_quiet_silences_stage_lines_but_not_results(capsys):
    feedback.stage_printer(argparse.Namespace(quiet=True), "hil")("starting")
    assert capsys.readouterr().err == ""
    feedback.stage_printer(argparse.Namespace(quiet=False), "hil")("starting")
    assert capsys.readouterr().err == "hil: starting\n"


def test_the_compile_notice_prints_while_a_kernel_compiles():
    numba = pytest.importorskip("numba")
    out = io.StringIO()
    with feedback.compile_notice(True, stream=out, delay_s=0.0):
        numba.njit(lambda x: x + 1)(1)  # a new function: compiled now (no cache)
        deadline = time.monotonic() + 30.0  # the notice's timer thread, 0 s after the compilation began
        while not out.getvalue() and time.monotonic() < deadline:
            time.sleep(0.01)
    assert out.getvalue() == feedback.notice_text() + "\n"


def test_no_notice_when_nothing_compiles_or_quiet():
    numba = pytest.importorskip("numba")
    f = numba.njit(lambda x: x * 2)
    f(1)  # compiled before the command: a warm cache loads, it does not compile
    out = io.StringIO()
    with feedback.compile_notice(True, stream=out, delay_s=0.0):
        f(2)
        time.sleep(0.3)
    with feedback.compile_notice(False, stream=out, delay_s=0.0):
        numba.njit(lambda x: x - 1)(1)
        time.sleep(0.3)
    assert out.getvalue() == ""


def test_the_notice_is_asked_for_kernel_commands_only():
    assert feedback.wants_notice(argparse.Namespace(command="ride", quiet=False))
    assert not feedback.wants_notice(argparse.Namespace(command="ride", quiet=True))
    assert not feedback.wants_notice(argparse.Namespace(command="config", quiet=False))


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_plain_progress_prints_a_line_per_interval_and_one_at_the_end():
    out, clock = io.StringIO(), _Clock()
    bar = PlainProgress(40, "sweep", "pt", initial=4, stream=out, interval_s=30.0, clock=clock)
    bar.update(8)
    assert out.getvalue() == ""  # not yet 30 s
    clock.t = 31.0
    bar.update(8)
    clock.t = 40.0
    bar.update(20)
    bar.close()
    bar.close()
    assert out.getvalue().splitlines() == ["sweep: 20/40 pt (50 %)", "sweep: 40/40 pt (100 %)"]


def test_progress_off_the_terminal_is_plain_and_quiet_is_silent():
    out = io.StringIO()  # not a TTY
    assert isinstance(progress_bar(3, "x", stream=out), PlainProgress)
    quiet = progress_bar(3, "x", enabled=False, stream=out)
    assert isinstance(quiet, NoProgress)
    quiet.update(3)
    quiet.close()
    assert out.getvalue() == ""


def test_the_damper_table_progress_ends_at_its_total(monkeypatch):
    from baja_sim import progress
    from baja_sim.damper_lab import study

    bars = []

    def recording(total, desc, unit="", enabled=True, initial=0, stream=None):
        bars.append(NoProgress(total, initial))
        return bars[-1]

    monkeypatch.setattr(progress, "progress_bar", recording)
    study.run_table(study.StudyConfig.quick(), progress=True)
    assert len(bars) == 1 and bars[0].total > 0 and bars[0].n == bars[0].total


HIL_OK = {
    "samples": 500,
    "max_current_diff_a": 0.001,
    "current_tolerance_a": 0.01,
    "failsafe_commands": 0,
    "latency_p50_ms": 2.0,
    "latency_p99_ms": 4.0,
}


@pytest.mark.parametrize(
    ("change", "clean", "passed", "words"),
    [
        ({}, True, True, "no fail-safe command"),
        ({"samples": 0}, True, False, "no sample"),
        ({"max_current_diff_a": None}, True, False, "no board current"),
        ({"max_current_diff_a": 0.05}, True, False, "tolerance 0.01 A"),
        ({"failsafe_commands": 3}, True, False, "3 fail-safe commands"),
        ({"failsafe_commands": 3, "failsafe_after_stop_ms": 52.0}, False, True, "52 ms after the stop"),
    ],
)
def test_the_hil_verdict(change, clean, passed, words):
    ok, reason = hil_verdict({**HIL_OK, **change}, clean)
    assert ok is passed and words in reason


def _regression(reproduced: bool) -> dict:
    entry = {"common": 10, "max_abs_diff": 0.0 if reproduced else 0.5}
    return {"tolerance_a": 1e-6, "tolerance_n": 1e-6, "current": entry, "force_demand": entry, "reproduced": reproduced}


def test_the_replay_verdict_agrees_with_the_exit_rule():
    assert replay_verdict({"regression": None}, False)[0]
    assert replay_verdict({"regression": _regression(True)}, False)[0]
    ok, reason = replay_verdict({"regression": _regression(False)}, False)
    assert not ok and "current max diff 0.5 A (tolerance 1.000e-06 A)" in reason
    assert replay_verdict({"regression": _regression(False)}, True)[0]


def test_the_verdict_goes_to_stderr_with_json(capsys):
    assert print_verdict(False, "why", as_json=True) == 1
    cap = capsys.readouterr()
    assert cap.out == "" and cap.err == "FAIL: why\n"
    assert print_verdict(True, "fine", as_json=False) == 0
    assert capsys.readouterr().out == "PASS: fine\n"


@pytest.mark.parametrize("as_json", [False, True])
@pytest.mark.parametrize("diff", [0.001, 0.5])
def test_hil_ends_with_the_verdict_of_its_exit_code(monkeypatch, capsys, tmp_path, as_json, diff):
    from baja_sim.hardware import hil

    result = {**HIL_OK, "max_current_diff_a": diff, "bag": "b"}
    seen = {}

    def fake_run_hil(bag, progress=None, **kw):
        seen["progress"] = progress
        return result

    monkeypatch.setattr(hil, "run_hil", fake_run_hil)
    rc = main(["hil", str(tmp_path), *(["--json"] if as_json else [])])
    cap = capsys.readouterr()
    assert rc == (0 if diff < 0.01 else 1)
    verdict = (cap.err if as_json else cap.out).strip().splitlines()[-1]
    assert verdict.startswith("PASS: " if rc == 0 else "FAIL: ")
    if as_json:
        assert json.loads(cap.out)["max_current_diff_a"] == diff  # the JSON as it was
    else:
        assert re.search(r"^max_current_diff_a\s+\S+ A$", cap.out, re.M)
    assert callable(seen["progress"])


def test_a_long_ride_shows_its_progress_on_stderr_unless_quiet(capsys):
    from baja_sim.cli.ride_cmd import LONG_RIDE_S

    duration = f"{LONG_RIDE_S + 1:g}"
    assert main(["ride", "--road", "flat", "--duration-s", duration, "--json"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["road"] == "flat"  # the JSON untouched
    assert cap.err.splitlines()[-1] == f"ride: {duration}/{duration} s simulated (100 %)"
    assert main(["ride", "--road", "flat", "--duration-s", duration, "--json", "--quiet"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and json.loads(cap.out)["road"] == "flat"


@pytest.mark.parametrize("reproduced", [True, False])
def test_replay_ends_with_the_verdict_of_its_exit_code(monkeypatch, capsys, tmp_path, reproduced):
    from baja_sim.bag import replay

    result = {
        "bag": str(tmp_path),
        "samples": 10,
        "commanded": {"commands": 10, "modes_seen": ["mode 1/strategy 0"]},
        "regression": _regression(reproduced),
    }
    monkeypatch.setattr(replay, "replay_controller", lambda bag, progress=None, **kw: result)
    rc = main(["replay", str(tmp_path), "--mode", "controller"])
    out = capsys.readouterr().out
    assert rc == (0 if reproduced else 1)
    assert out.splitlines()[-1].startswith("PASS: " if reproduced else "FAIL: ")
    assert re.search(r"^\s+modes_seen\s+skyhook \(fixed law\)$", out, re.M)
