"""Group the messages of several topics that belong to one sample.

The sensor emulator stamps the channels of one sample alike; separate drivers on the car
never share a stamp exactly. A group collects one message per slot whose stamps lie within
``tolerance_ns`` of the group's first message; the group is complete when every slot is
filled, and it is stamped with its first message's stamp. Incomplete groups older than a
completed one are dropped and counted, never used; a message older than the last completed
group (beyond the tolerance) is late, counted and ignored.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any


class StampSynchronizer:
    """``add(slot, stamp_ns, msg)`` returns the complete group (a list in slot order) once
    every slot of one sample is in, else None."""

    def __init__(self, slots: Sequence[str], max_pending: int = 20, tolerance_ns: int = 0) -> None:
        if tolerance_ns < 0:
            raise ValueError(f"tolerance_ns: value {tolerance_ns!r}; expected >= 0")
        self.slots = tuple(slots)
        self._index = {s: i for i, s in enumerate(self.slots)}
        self.max_pending = max_pending
        self.tolerance_ns = int(tolerance_ns)
        self._pending: list[list[Any]] = []  # [anchor stamp, filled count, msg per slot...]
        self._last_complete: int | None = None
        self.dropped = 0  # incomplete groups discarded (samples lost)
        self.late = 0  # messages older than the last complete group
        self.completed = 0

    def add(self, slot: str, stamp_ns: int, msg: Any) -> list[Any] | None:
        i = self._index.get(slot)
        if i is None:
            raise KeyError(f"unknown slot '{slot}'; expected one of {self.slots}")
        tol = self.tolerance_ns
        if self._last_complete is not None and stamp_ns <= self._last_complete + tol:
            self.late += 1
            return None
        group = None
        for g in self._pending:
            if g[2 + i] is None and abs(stamp_ns - g[0]) <= tol:
                group = g
                break
        if group is None:
            group = [stamp_ns, 0] + [None] * len(self.slots)
            self._pending.append(group)
        group[2 + i] = msg
        group[1] += 1
        if group[1] < len(self.slots):
            while len(self._pending) > self.max_pending:
                self._pending.pop(0)
                self.dropped += 1
            return None
        anchor = group[0]
        before = len(self._pending)
        self._pending = [g for g in self._pending if g is not group and g[0] > anchor + tol]
        self.dropped += before - 1 - len(self._pending)
        self._last_complete = anchor
        self.completed += 1
        return group[2:]

    def reset(self) -> None:
        self._pending.clear()
        self._last_complete = None
