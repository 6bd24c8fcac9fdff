"""Input watchdog of the damper controller: stale, non-finite or out-of-range input.

A fault puts the affected corners on the configured fail-safe current. Each
fault ONSET (per kind and corner) is reported once as a :class:`WatchdogEvent`;
counters count the faulty periods per kind, so a node can publish both a
diagnostic message and running totals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from baja_control.damper_controller.kernel import inputs_ok
from baja_control.damper_controller.params import WatchdogParams

STALE, NON_FINITE, OUT_OF_RANGE = "stale", "non_finite", "out_of_range"
KINDS: tuple[str, ...] = (STALE, NON_FINITE, OUT_OF_RANGE)


@dataclass(frozen=True)
class WatchdogEvent:
    """A fault starting at ``time_s`` on ``corners`` (indices in [FL, FR, RL, RR])."""

    time_s: float
    kind: str
    corners: tuple[int, ...]
    detail: str


@dataclass
class WatchdogCounters:
    """Faulty periods per kind and the number of fault onsets reported."""

    periods: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    events: int = 0


class InputWatchdog:
    """Checks one damper-controller input per period."""

    def __init__(self, params: WatchdogParams, n: int = 4) -> None:
        self.params = params
        self.n = n
        self.reset()

    def reset(self) -> None:
        self.counters = WatchdogCounters()
        self._active = {k: np.zeros(self.n, dtype=bool) for k in KINDS}
        self._any_active = False
        self._no_fault = np.zeros(self.n, dtype=bool)

    def check(
        self, time_s: float, stamp_s: float, force_n: np.ndarray, velocity_mps: np.ndarray, selector: np.ndarray
    ) -> tuple[np.ndarray, list[WatchdogEvent]]:
        """Return (fault mask (n,), new events)."""
        p = self.params
        age = time_s - stamp_s
        stale_all = not (math.isfinite(age) and -1e-9 <= age <= p.stale_timeout_s + 1e-9)
        # fast path: all finite and in range, and no fault active in the previous period
        if (
            not stale_all
            and not self._any_active
            and inputs_ok(force_n, velocity_mps, selector, p.max_abs_force_n, p.max_abs_velocity_mps)
        ):
            return self._no_fault, []
        finite = np.isfinite(force_n) & np.isfinite(velocity_mps) & np.isfinite(selector)
        with np.errstate(invalid="ignore"):
            out = finite & ((np.abs(force_n) > p.max_abs_force_n) | (np.abs(velocity_mps) > p.max_abs_velocity_mps))
        now = {STALE: np.full(self.n, stale_all), NON_FINITE: ~finite, OUT_OF_RANGE: out}
        events: list[WatchdogEvent] = []
        for kind in KINDS:
            mask = now[kind]
            onset = mask & ~self._active[kind]
            if onset.any():
                events.append(
                    WatchdogEvent(
                        float(time_s), kind, tuple(int(i) for i in np.flatnonzero(onset)), self._detail(kind, age)
                    )
                )
            if mask.any():
                self.counters.periods[kind] += 1
            self._active[kind] = mask
        self._any_active = any(m.any() for m in self._active.values())
        self.counters.events += len(events)
        return now[STALE] | now[NON_FINITE] | now[OUT_OF_RANGE], events

    def _detail(self, kind: str, age: float) -> str:
        p = self.params
        if kind == STALE:
            return f"demand age {age!r} s; expected 0 <= age <= {p.stale_timeout_s} s"
        if kind == NON_FINITE:
            return "non-finite force demand, velocity or selector"
        return f"|force| > {p.max_abs_force_n} N or |velocity| > {p.max_abs_velocity_mps} m/s"
