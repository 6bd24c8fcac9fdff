"""The soak bench's fault selection (bench/bench_soak.py ``--faults``) and the car computer's
starting clock offset for the selected clock steps (offsets are never negative)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def _soak():
    spec = importlib.util.spec_from_file_location("_bench_soak", REPO / "bench" / "bench_soak.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_named_faults_are_run_in_the_soaks_order() -> None:
    soak = _soak()
    got = soak.select_faults("computer_clock_step_back, bus_off,computer_clock_step")
    assert [f[0] for f in got] == ["bus_off", "computer_clock_step", "computer_clock_step_back"]
    assert [f[0] for f in soak.select_faults(None)] == [f[0] for f in soak.FAULTS]


@pytest.mark.parametrize("names", ["bus_of", "computer_clock_step,rm -rf", ",", ""])
def test_an_unknown_fault_is_one_line_naming_it(names: str) -> None:
    with pytest.raises(SystemExit, match=r"--faults: .*expected names from bus_off"):
        _soak().select_faults(names)


def test_the_clock_starts_where_every_selected_step_keeps_a_non_negative_offset() -> None:
    soak = _soak()
    step = soak.COMPUTER_CLOCK_STEPS["computer_clock_step"]
    assert soak.initial_clock_offset(soak.select_faults("computer_clock_step,computer_clock_step_back")) == 0.0
    assert soak.initial_clock_offset(soak.select_faults("computer_clock_step_back")) == step
    assert soak.initial_clock_offset(soak.select_faults("bus_off")) == 0.0
