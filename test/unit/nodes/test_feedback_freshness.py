"""When the damper controller lets the board's measured coils limit the currents."""

from __future__ import annotations

import math

import pytest

from baja_control.nodes.damper_controller import FEEDBACK_MAX_AGE_S, feedback_fresh

FUTURE_S = 0.05


@pytest.mark.parametrize(
    ("age_s", "fresh"),
    [
        (0.0, True),
        (FEEDBACK_MAX_AGE_S, True),
        (FEEDBACK_MAX_AGE_S + 1e-6, False),  # older than the bound
        (-FUTURE_S, True),  # a little ahead: clock skew between the hosts
        (-FUTURE_S - 1e-6, False),  # far ahead: another clock (a wall-clock driver beside sim time)
        (-1.7e9, False),
        (math.inf, False),  # none taken yet (stamp -inf)
        (math.nan, False),
    ],
)
def test_feedback_is_fresh_only_within_its_age_window(age_s: float, fresh: bool) -> None:
    assert feedback_fresh(age_s, FEEDBACK_MAX_AGE_S, FUTURE_S) is fresh
