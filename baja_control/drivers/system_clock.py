"""The system clock against the steady clock: their offset, and the system clock's steps.

The system clock (CLOCK_REALTIME: ROS time, the middleware's source times, SocketCAN's frame
timestamps) and the steady clock (CLOCK_MONOTONIC) run at the same rate (NTP's and chrony's
slewing adjusts both), so their difference is constant until the system clock is stepped
(chrony/NTP's step, a GPS fix, a leap second, a hand-set clock). A receiver that measures its
times on the steady clock and expresses them on the system clock only when it publishes
follows a step at once; one that measured on the system clock saw every time across the step
as late (forward) or early (back) until it measured again.

Pure (no clock reads of its own): :meth:`SystemClockOffset.update` takes one paired reading,
the system clock read before the steady clock, so a pair split by preemption can only come
out lower than the true offset. The first reading, and one off the offset by more than
``tolerance_ns``, is read again (``confirm`` more pairs, the best kept) before it counts, so a
preempted pair is not taken for a step; the offset so found is then held until the next step
(the two clocks share their rate corrections, so only a step moves it; a reading within the
tolerance is jitter, and following it would move every stamp by it: the samples' stamps keep
the logger's own spacing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

#: Offset changes up to this are not a step [ns] (the jitter of a paired reading).
STEP_TOLERANCE_NS = 1_000_000
#: Readings taken again before a change counts as a step [1].
CONFIRM_READINGS = 2


@dataclass(frozen=True)
class ClockStep:
    """One step of the system clock."""

    step_ns: int  # how far it jumped [ns] (positive: forward)
    steady_ns: int  # when it was seen [ns, steady clock]


class SystemClockOffset:
    """The system clock minus the steady clock [ns] (see the module doc)."""

    def __init__(self, tolerance_ns: int = STEP_TOLERANCE_NS, confirm: int = CONFIRM_READINGS) -> None:
        if tolerance_ns <= 0 or confirm < 0:
            raise ValueError(f"tolerance_ns {tolerance_ns!r}, confirm {confirm!r}; expected > 0 and >= 0")
        self.tolerance_ns = int(tolerance_ns)
        self.confirm = int(confirm)
        #: The offset [ns]; None before the first reading.
        self.offset_ns: int | None = None
        #: Steps seen [1], and the last one.
        self.steps = 0
        self.last_step: ClockStep | None = None

    def update(self, system_ns: int, steady_ns: int, read: Callable[[], tuple[int, int]]) -> ClockStep | None:
        """Take the pair (``system_ns``, ``steady_ns``) [ns], read in that order; ``read()``
        gives another such pair when this one is off the offset. Returns the step, if one was seen."""
        off = system_ns - steady_ns
        if self.offset_ns is None or abs(off - self.offset_ns) > self.tolerance_ns:
            # the first reading, or one off the offset (a step, or this or an earlier pair
            # preempted): the best of a few more
            for _ in range(self.confirm):
                s, m = read()
                off = max(off, s - m)
                steady_ns = m
        if self.offset_ns is None:
            self.offset_ns = off
            return None
        if abs(off - self.offset_ns) <= self.tolerance_ns:
            return None  # held: a stamp moved by a reading's jitter would break the logger's spacing
        step = ClockStep(off - self.offset_ns, steady_ns)
        self.offset_ns = off
        self.steps += 1
        self.last_step = step
        return step
