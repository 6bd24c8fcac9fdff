"""What the controllers act on: the stamp gate, the freshness rule and the command state.

Pure functions (no rclpy, no clock reads): the nodes pass the message's stamp and their own
clock's reading, and act on the answer. Times are on the receiving node's clock: [ns] where
the node reads ROS time stamps exactly (the stamp gate), [s] where the damper controller's
core works in seconds.

- **Stamp gate** (both controllers): a sample stamped more than ``graph.max_future_stamp_s``
  ahead of the receiver's clock is rejected and counted. It would look fresh to every watchdog
  downstream and make every later sample look late, so a sensor host whose clock runs ahead
  could freeze control.
- **Freshness rule** (damper controller): in real time a demand counts as sampled at
  ``min(stamp, receive time)``, so a stamp ahead of the receiver (within the gate) cannot
  delay the fail-safe; on sim time the stamp alone (it is the simulator's clock; the /clock
  this node reads may lag it). The watchdog's age of a demand grows on the steady clock from
  its age at arrival, so a step of the system clock neither stalls nor hastens it.
- **Command state** (damper controller): stale (older than ``watchdog.stale_timeout_s``, or a
  NaN age) before invalid (a corner in fail-safe) before nominal.
- **Feedback check** (damper controller): the driver's measured coils limit the current only
  while its feedback is fresh on the same gate.
- **Status level** (both controllers): rejected inputs are WARN; rejections in a row up to a
  node's threshold turn it ERROR.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
import numpy.typing as npt

#: The shortest deadline the watchdog is armed with [s]: a demand arriving at (or past) its
#: deadline still gets one timer period instead of a timer that fires at once, forever.
MIN_DEADLINE_S = 1.0e-3


class CommandState(IntEnum):
    """The damper controller's state of one command (``DamperCurrentCommand.STATE_*``, same numbers)."""

    NOMINAL = 0
    FAILSAFE_STALE = 1
    FAILSAFE_INVALID = 2
    FAILSAFE_FORCED = 3
    FAILSAFE_SHUTDOWN = 4


class Level(IntEnum):
    """A node's status level (``ControllerStatus.LEVEL_*`` and ``DiagnosticStatus`` OK/WARN/ERROR, same numbers)."""

    OK = 0
    WARN = 1
    ERROR = 2


def stamp_ahead_ns(stamp_ns: int, now_ns: int) -> int:
    """How far ``stamp_ns`` lies ahead of the receiver's clock ``now_ns`` [ns] (negative: behind)."""
    return stamp_ns - now_ns


def rejects_stamp(stamp_ns: int, now_ns: int, max_future_ns: int) -> bool:
    """The stamp gate: True if the sample is stamped more than ``max_future_ns`` [ns] ahead of
    the receiver's clock ``now_ns`` [ns] (rejected and counted by the caller)."""
    return stamp_ahead_ns(stamp_ns, now_ns) > max_future_ns


def seconds_to_ns(seconds: float) -> int:
    """A tolerance [s] as the integer [ns] the stamp gate compares against (truncated, as rcl does)."""
    return int(seconds * 1e9)


def sampled_time(stamp_s: float, now_s: float, sim_time: bool) -> tuple[float, float]:
    """The freshness rule: ``(sampled_s, now_s)`` [s] a demand stamped ``stamp_s`` and received
    at ``now_s`` is judged with. Real time: sampled at ``min(stamp, now)`` (the receiver's clock
    as well as the stamp). Sim time: the stamp is the truth and the clock is moved up to it
    (/clock reaches the node best effort and may lag the stamps)."""
    if sim_time:
        return stamp_s, max(now_s, stamp_s)
    return min(stamp_s, now_s), now_s


def grown_age_s(age_at_arrival_s: float, arrival_steady_s: float, steady_now_s: float) -> float:
    """A demand's age now [s]: its age when it arrived plus the time since on the steady clock
    (real time; a step of the system clock does not change it)."""
    return age_at_arrival_s + (steady_now_s - arrival_steady_s)


def is_stale(age_s: float, timeout_s: float) -> bool:
    """Whether a demand of age ``age_s`` [s] is stale: older than ``timeout_s`` [s]. A NaN age is stale."""
    return not (age_s <= timeout_s)


def deadline_in_s(sampled_s: float, now_s: float, timeout_s: float) -> float:
    """When the watchdog must look again [s from now] for a demand sampled at ``sampled_s``:
    at its turning stale, at least :data:`MIN_DEADLINE_S`, at most ``timeout_s``."""
    return min(max(sampled_s + timeout_s - now_s, MIN_DEADLINE_S), timeout_s)


def command_state(age_s: float, timeout_s: float, fail_safe: npt.ArrayLike) -> CommandState:
    """The state of a command stepped on a demand of age ``age_s`` [s]: stale first (the
    watchdog's timeout ``timeout_s`` [s]), then invalid (any corner's ``fail_safe`` flag: a
    non-finite or out-of-range demand), else nominal."""
    if is_stale(age_s, timeout_s):
        return CommandState.FAILSAFE_STALE
    if bool(np.any(fail_safe)):
        return CommandState.FAILSAFE_INVALID
    return CommandState.NOMINAL


def feedback_fresh(age_s: float, max_age_s: float, max_future_s: float) -> bool:
    """Whether a feedback message of age ``age_s`` [s] (the receiver's time minus its stamp) may
    limit the coils: not older than ``max_age_s`` [s], not stamped more than ``max_future_s``
    [s] ahead (the stamp gate: a driver on another clock never counts as fresh). NaN or
    -inf stamps (none taken yet) give NaN or inf ages: not fresh."""
    return -max_future_s <= age_s <= max_age_s


def missed_demands_tolerated(stale_timeout_s: float, period_s: float) -> int:
    """How many demands in a row may go missing before the watchdog's timeout [1]: whole
    control periods ``period_s`` [s] within ``stale_timeout_s`` [s] (35 ms at 100 Hz: 3)."""
    return max(int(stale_timeout_s / period_s), 1)


def rejection_level(rejected_total: int, rejected_in_a_row: int, error_after: int) -> Level:
    """The status of a node's input checks: ERROR once ``error_after`` inputs in a row were
    rejected, WARN while any was rejected at all (``rejected_total``), else OK."""
    if rejected_in_a_row >= error_after:
        return Level.ERROR
    if rejected_total:
        return Level.WARN
    return Level.OK
