"""The controllers' safety policy (baja_control.graph.freshness), without ROS."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from baja_control.damper_controller import DamperControllerParams, WatchdogParams
from baja_control.graph.freshness import (
    MIN_DEADLINE_S,
    CommandState,
    Level,
    command_state,
    deadline_in_s,
    feedback_fresh,
    grown_age_s,
    is_stale,
    missed_demands_tolerated,
    rejection_level,
    rejects_stamp,
    sampled_time,
    seconds_to_ns,
)
from baja_control.graph.node_params import GraphLinks, SystemControllerNodeParams

FUTURE_S = GraphLinks().max_future_stamp_s
FUTURE_NS = seconds_to_ns(FUTURE_S)
TIMEOUT_S = WatchdogParams().stale_timeout_s
MAX_AGE_S = WatchdogParams().feedback_max_age_s
NOW_NS = 1_766_000_000 * 1_000_000_000  # an epoch time: the gate is exact at nanoseconds


def test_the_module_runs_without_rclpy() -> None:
    code = "import sys, baja_control.graph.freshness; sys.exit('rclpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], timeout=60).returncode == 0


@pytest.mark.parametrize(
    ("ahead_ns", "rejected"),
    [
        (-3_600 * 10**9, False),  # an hour late: late is the watchdog's business, not the gate's
        (0, False),
        (FUTURE_NS, False),  # at the tolerance: accepted
        (FUTURE_NS + 1, True),  # one nanosecond beyond it
        (3_600 * 10**9, True),
    ],
)
def test_the_stamp_gate_rejects_only_beyond_the_tolerance(ahead_ns: int, rejected: bool) -> None:
    assert rejects_stamp(NOW_NS + ahead_ns, NOW_NS, FUTURE_NS) is rejected


def test_the_tolerance_in_ns_is_the_configured_seconds() -> None:
    assert seconds_to_ns(0.05) == 50_000_000 and seconds_to_ns(1.0) == 10**9


def test_real_time_freshness_takes_the_earlier_of_stamp_and_arrival() -> None:
    # a sender's clock 20 ms ahead (within the gate) must not make its demand look younger
    assert sampled_time(100.020, 100.0, sim_time=False) == (100.0, 100.0)
    assert sampled_time(99.990, 100.0, sim_time=False) == (99.990, 100.0)


def test_sim_time_freshness_trusts_the_stamp_and_moves_the_clock_up_to_it() -> None:
    assert sampled_time(100.020, 100.0, sim_time=True) == (100.020, 100.020)
    assert sampled_time(99.990, 100.0, sim_time=True) == (99.990, 100.0)


def test_a_demands_age_grows_on_the_steady_clock_only() -> None:
    # arrived 4 ms old at steady 50.0 s; 31 ms later on the steady clock it is 35 ms old
    assert grown_age_s(0.004, 50.0, 50.031) == pytest.approx(0.035, abs=1e-12)


@pytest.mark.parametrize(
    ("age_s", "stale"),
    [(0.0, False), (TIMEOUT_S, False), (TIMEOUT_S + 1e-9, True), (math.nan, True), (math.inf, True)],
)
def test_stale_means_older_than_the_timeout_or_no_age_at_all(age_s: float, stale: bool) -> None:
    assert is_stale(age_s, TIMEOUT_S) is stale


def test_the_deadline_is_the_moment_the_demand_turns_stale_within_bounds() -> None:
    assert deadline_in_s(10.0, 10.010, TIMEOUT_S) == pytest.approx(TIMEOUT_S - 0.010)
    assert deadline_in_s(10.0, 10.0 + TIMEOUT_S, TIMEOUT_S) == MIN_DEADLINE_S  # due now: soon, not at once
    assert deadline_in_s(10.0, 9.0, TIMEOUT_S) == TIMEOUT_S  # sampled "after" now: never later than a timeout


def test_the_command_state_is_stale_before_invalid_before_nominal() -> None:
    ok, bad = np.zeros(4, dtype=bool), np.array([False, False, True, False])
    assert command_state(0.01, TIMEOUT_S, ok) is CommandState.NOMINAL
    assert command_state(0.01, TIMEOUT_S, bad) is CommandState.FAILSAFE_INVALID
    assert command_state(TIMEOUT_S * 2, TIMEOUT_S, bad) is CommandState.FAILSAFE_STALE
    assert command_state(math.nan, TIMEOUT_S, ok) is CommandState.FAILSAFE_STALE


@pytest.mark.parametrize(
    ("age_s", "fresh"),
    [
        (0.0, True),
        (MAX_AGE_S, True),
        (MAX_AGE_S + 1e-6, False),  # older than the bound
        (-FUTURE_S, True),  # a little ahead: clock skew between the hosts
        (-FUTURE_S - 1e-6, False),  # far ahead: another clock (a wall-clock driver beside sim time)
        (-1.7e9, False),
        (math.inf, False),  # none taken yet (stamp -inf)
        (math.nan, False),
    ],
)
def test_feedback_is_fresh_only_within_its_age_window(age_s: float, fresh: bool) -> None:
    assert feedback_fresh(age_s, MAX_AGE_S, FUTURE_S) is fresh


def test_demands_escalate_at_the_demands_the_watchdog_lets_go_missing() -> None:
    p = DamperControllerParams()
    # 35 ms at 10 ms: the 4th missing demand is past the timeout, so 3 are tolerated
    n = missed_demands_tolerated(p.watchdog.stale_timeout_s, p.period_s)
    assert n == math.floor(p.watchdog.stale_timeout_s / p.period_s + 1e-9) == 3
    assert missed_demands_tolerated(0.0105, 0.01) == 1
    assert missed_demands_tolerated(0.0021, 0.001) == 2


def test_the_status_level_of_rejections() -> None:
    after = SystemControllerNodeParams().graph.error_after_rejections
    assert rejection_level(0, 0, after) is Level.OK
    assert rejection_level(1, 0, after) is Level.WARN  # rejected once, accepted since
    assert rejection_level(after - 1, after - 1, after) is Level.WARN
    assert rejection_level(after, after, after) is Level.ERROR


def test_the_system_controllers_threshold_is_a_checked_parameter() -> None:
    from baja_control.errors import ConfigError

    assert (
        SystemControllerNodeParams.from_mapping({"graph": {"error_after_rejections": 3}}).graph.error_after_rejections
        == 3
    )
    with pytest.raises(ConfigError, match="error_after_rejections"):
        SystemControllerNodeParams.from_mapping({"graph": {"error_after_rejections": 0}})
