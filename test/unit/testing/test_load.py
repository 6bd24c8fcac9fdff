"""baja_sim.testing.load: the start-up slack is the load per core, clipped to [1, MAX_SLACK]."""

from __future__ import annotations

import os

import pytest

from baja_sim.testing.load import MAX_SLACK, load_slack, slack_for


@pytest.mark.parametrize(
    ("load1", "cpus", "want"),
    [(0.0, 2, 1.0), (1.9, 2, 1.0), (2.0, 2, 1.0), (5.0, 2, 2.5), (20.0, 2, 10.0), (80.0, 2, MAX_SLACK), (3.0, 0, 3.0)],
)
def test_the_slack_is_the_load_per_core_never_below_one_and_bounded(load1: float, cpus: int, want: float) -> None:
    assert slack_for(load1, cpus) == pytest.approx(want)


def test_the_slack_of_this_machine_follows_its_load_average() -> None:
    got = load_slack()
    assert 1.0 <= got <= MAX_SLACK
    # the load moves between the two readings only a little: within one runnable task per core
    assert got == pytest.approx(slack_for(os.getloadavg()[0], os.cpu_count() or 1), abs=1.0)
