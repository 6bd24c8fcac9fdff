"""The system clock's offset from the steady clock, and its steps (baja_control.drivers.system_clock).

Readings are pairs (system, steady) read in that order: a pair split by preemption comes out
lower than the true offset, never higher."""

from __future__ import annotations

import pytest

from baja_control.drivers.system_clock import STEP_TOLERANCE_NS, SystemClockOffset

TRUE_NS = 1_700_000_000_000_000_000  # the system clock minus the steady clock


class Pairs:
    """Paired readings; ``late`` [ns] lowers the next readings (their pairs split by preemption)."""

    def __init__(self, offset_ns: int) -> None:
        self.offset_ns, self.steady_ns, self.late = offset_ns, 5_000_000_000, []

    def __call__(self) -> tuple[int, int]:
        self.steady_ns += 10_000
        low = self.late.pop(0) if self.late else 0
        return self.steady_ns + self.offset_ns - low, self.steady_ns


def _update(clock: SystemClockOffset, pairs: Pairs):
    return clock.update(*pairs(), pairs)


def test_preempted_readings_are_neither_the_offset_nor_a_step() -> None:
    clock, pairs = SystemClockOffset(), Pairs(TRUE_NS)
    pairs.late = [30_000_000]  # the very first pair split by 30 ms
    assert _update(clock, pairs) is None and clock.offset_ns == TRUE_NS
    for low in (5_000_000, 40_000_000, 200_000):  # later pairs split by 5 ms, 40 ms, 0.2 ms
        pairs.late = [low]
        assert _update(clock, pairs) is None
    assert clock.offset_ns == TRUE_NS and clock.steps == 0


@pytest.mark.parametrize("step_ns", [2_000_000_000, -2_000_000_000, 60_000_000, -60_000_000, 2 * STEP_TOLERANCE_NS])
def test_a_step_is_seen_once_with_its_size(step_ns: int) -> None:
    clock, pairs = SystemClockOffset(), Pairs(TRUE_NS)
    for _ in range(5):
        _update(clock, pairs)
    pairs.offset_ns += step_ns
    # the first reading after the step preempted as well (by less than the step less the tolerance)
    pairs.late = [3_000_000] if abs(step_ns) > 10 * STEP_TOLERANCE_NS else []
    step = _update(clock, pairs)
    assert step is not None and step.step_ns == step_ns
    for _ in range(5):
        assert _update(clock, pairs) is None
    assert clock.steps == 1 and clock.offset_ns == TRUE_NS + step_ns


def test_a_change_within_the_tolerance_is_no_step_and_the_offset_is_held() -> None:
    clock, pairs = SystemClockOffset(), Pairs(TRUE_NS)
    _update(clock, pairs)
    for change in (STEP_TOLERANCE_NS // 2, 59, -41):  # a reading's jitter: the stamps must not follow it
        pairs.offset_ns = TRUE_NS + change
        assert _update(clock, pairs) is None and clock.steps == 0 and clock.offset_ns == TRUE_NS


def test_bad_settings_are_refused() -> None:
    with pytest.raises(ValueError, match="tolerance_ns"):
        SystemClockOffset(tolerance_ns=0)
