"""The live view's connection gate and its refusal summary: pure counting against the caller's clock."""

from __future__ import annotations

import itertools

import pytest

from baja_control.errors import ConfigError
from baja_control.live.gate import ConnectionGate, RefusalReport
from baja_control.live.params import LiveViewParams


def test_at_most_max_connections_are_open_and_a_closed_one_frees_its_slot():
    gate = ConnectionGate(3)
    taken = [gate.open() for _ in range(300)]  # the hostile pass: 300 connection attempts
    assert taken[:3] == [True] * 3 and not any(taken[3:])
    assert gate.active == 3 and gate.counters.accepted == 3 and gate.counters.refused == 297
    gate.close()
    gate.close(timed_out=True)
    assert gate.active == 1 and gate.counters.timed_out == 1
    assert gate.open() and gate.open() and not gate.open()
    assert gate.counters.accepted == 5 and gate.counters.refused == 298


def test_a_close_without_an_open_connection_is_an_error():
    gate = ConnectionGate(1)
    with pytest.raises(ConfigError, match="without an open connection"):
        gate.close()
    with pytest.raises(ConfigError, match="max_connections 0"):
        ConnectionGate(0)


def test_refusals_are_summarised_at_most_once_per_period():
    period = 10.0
    rep = RefusalReport(period)
    lines: list[tuple[float, int]] = []
    # a flood: 1000 refusals a second for 35 s, on a clock the test steps
    for k in range(35_000):
        now = k / 1000.0
        if n := rep.refused(now):
            lines.append((now, n))
    times = [t for t, _ in lines]
    assert times[0] == 0.0  # the first refusal is reported at once
    assert all(b - a >= period for a, b in itertools.pairwise(times))
    assert len(lines) == int(35.0 // period) + 1  # 0, 10, 20, 30 s
    assert sum(n for _, n in lines) + rep.due(35.0 + period) == 35_000  # every refusal reported once
    assert rep.due(100.0) == 0  # nothing pending: quiet


def test_a_lone_refusal_after_a_quiet_period_is_reported_at_once_and_a_late_one_by_due():
    rep = RefusalReport(5.0)
    assert rep.refused(0.0) == 1
    assert rep.refused(1.0) == 0  # within the period: held
    assert rep.due(4.9) == 0
    assert rep.due(5.0) == 1  # the front's periodic wake-up writes it
    assert rep.refused(20.0) == 1
    with pytest.raises(ConfigError, match="period 0"):
        RefusalReport(0.0)


def test_the_front_parameters_are_declared_with_unit_range_and_source():
    leaves = {leaf.name: leaf for leaf in LiveViewParams.leaves()}
    for name in ("handshake_timeout_s", "connection_buffer_bytes", "refusal_log_period_s"):
        spec = leaves[name].spec
        assert spec.unit and spec.source and spec.lo is not None and spec.hi is not None, name
        assert spec.lo <= leaves[name].default <= spec.hi, name
    with pytest.raises(ConfigError, match="handshake_timeout_s"):
        LiveViewParams(handshake_timeout_s=0.0)
