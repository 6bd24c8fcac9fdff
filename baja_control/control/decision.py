"""Ride/handling decision strategy (seed Ch. 5.4, Table 5-1 last row).

The seed proposes, and leaves "to be investigated", switching between a ride
mode (low passive damping, MR off or a low skyhook gain) and a handling mode
(skyhook with a high gain) when required. Here the decision uses the measured
lateral acceleration, yaw rate and steering-rack rate, each low-pass filtered
and normalised by its threshold:

- enter handling when any indicator exceeds its ``*_on`` threshold;
- leave it when all indicators stay below their ``*_off`` thresholds for
  ``exit_hold_s`` (hysteresis in level and time);
- never switch twice within ``min_dwell_s`` (bounded switching rate).

Pure step-wise object: time comes in with each call, no clock is read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from baja_control.control.params import DecisionParams
from baja_control.errors import DataError
from baja_control.estimation.filters import pole
from baja_control.names import DecisionMode

RIDE, HANDLING = DecisionMode.RIDE.value, DecisionMode.HANDLING.value


@dataclass(frozen=True)
class Decision:
    """Output of one decision step."""

    mode: str  # RIDE or HANDLING
    gain_nspm: float  # skyhook gain for this mode [N s/m]
    use_damper_velocity: bool  # eq. 60 conditions in this mode
    indicator: float  # max of the normalised filtered indicators [1]
    switched: bool  # the mode changed in this step


class DecisionStrategy:
    """Hysteretic, rate-bounded mode switch; ``step`` once per control period."""

    def __init__(self, params: DecisionParams, period_s: float) -> None:
        if not (period_s > 0.0 and math.isfinite(period_s)):
            raise DataError(f"DecisionStrategy: period_s = {period_s!r}; expected a finite value > 0 [s]")
        self.params = params
        self.period_s = period_s
        # First-order low-pass, discretised exactly for a held input.
        self._alpha = 1.0 - pole(params.indicator_cutoff_hz, period_s)
        self.reset()

    def reset(self) -> None:
        self.mode = RIDE
        self.switch_count = 0
        self._filtered = [0.0, 0.0, 0.0]
        self._last_switch_s = -math.inf
        self._quiet_since_s: float | None = None

    def step(self, time_s: float, lateral_accel_mps2: float, yaw_rate_radps: float, rack_rate_mps: float) -> Decision:
        """Update with one measurement set; non-finite inputs count as "handling"
        (the conservative mode) and are not fed into the filters."""
        p = self.params
        raw = (lateral_accel_mps2, yaw_rate_radps, rack_rate_mps)
        finite = all(math.isfinite(v) for v in raw)
        if finite:
            for i, v in enumerate(raw):
                self._filtered[i] += self._alpha * (abs(v) - self._filtered[i])
        on = (p.lateral_accel_on_mps2, p.yaw_rate_on_radps, p.rack_rate_on_mps)
        off = (p.lateral_accel_off_mps2, p.yaw_rate_off_radps, p.rack_rate_off_mps)
        level = max(_ratio(f, t) for f, t in zip(self._filtered, on))
        above_on = (not finite) or level > 1.0
        below_off = finite and all(f < t for f, t in zip(self._filtered, off))

        can_switch = time_s - self._last_switch_s >= p.min_dwell_s
        want = self.mode
        if self.mode == RIDE:
            if above_on:
                want = HANDLING
        else:
            if below_off:
                if self._quiet_since_s is None:
                    self._quiet_since_s = time_s
                if time_s - self._quiet_since_s >= p.exit_hold_s:
                    want = RIDE
            else:
                self._quiet_since_s = None
        switched = want != self.mode and can_switch
        if switched:
            self.mode = want
            self.switch_count += 1
            self._last_switch_s = time_s
            self._quiet_since_s = None
        if self.mode == HANDLING:
            return Decision(HANDLING, p.handling_gain_nspm, p.handling_uses_damper_velocity, level, switched)
        return Decision(RIDE, p.ride_gain_nspm, False, level, switched)


def _ratio(value: float, threshold: float) -> float:
    if threshold <= 0.0:
        return math.inf if value > 0.0 else 0.0
    return value / threshold
