"""Process priorities of a graph run: the controllers (as on the car) and the simulated
sensor source (as on a hardware-in-the-loop rig) each get their own SCHED_FIFO prefix."""

from __future__ import annotations

from pathlib import Path

import pytest

from baja_control.errors import ConfigError
from baja_sim.desk_graph.bringup import CONTROL_PROCESSES, SOURCE_PROCESSES, GraphRun, node_command


def _prefix(run: GraphRun, node: str) -> list[str]:
    cmd = node_command(run, node, [])
    return cmd[: cmd.index(run.python)]


def test_each_process_gets_the_priority_of_its_group(tmp_path: Path) -> None:
    run = GraphRun(bag=tmp_path / "bag", rt_priority=50, source_rt_priority=40)
    for node in CONTROL_PROCESSES:
        assert _prefix(run, node) == ["chrt", "-f", "50"]
    for node in SOURCE_PROCESSES:
        assert _prefix(run, node) == ["chrt", "-f", "40"]
    assert _prefix(run, "recorder") == []  # the recorder never outranks anything


def test_zero_means_normal_scheduling(tmp_path: Path) -> None:
    run = GraphRun(bag=tmp_path / "bag")
    for node in (*CONTROL_PROCESSES, *SOURCE_PROCESSES, "recorder"):
        assert _prefix(run, node) == []


@pytest.mark.parametrize("field,value", [("rt_priority", 99), ("source_rt_priority", -1), ("source_rt_priority", 1.5)])
def test_a_priority_outside_0_to_98_is_refused_naming_the_field(tmp_path: Path, field: str, value: object) -> None:
    with pytest.raises(ConfigError, match=field):
        GraphRun(bag=tmp_path / "bag", **{field: value})
