"""A per-channel rate cap on the receive clock: admit or drop each message as it comes.

Nothing is queued: a message that arrives before its channel's next slot is dropped, so the
live view only ever forwards the newest samples and its cost is bounded by the cap.
"""

from __future__ import annotations

from baja_control.errors import ConfigError

NS_PER_S = 1_000_000_000
#: A message is admitted on a slot up to this fraction of a period early.
EARLY_FRACTION = 0.5


class Throttle:
    """At most ``max_rate_hz`` messages per second, on slots one period P apart.

    The slots keep their grid (the next slot is one period after the previous one, not after
    the admitted message) and a message up to P/2 early for its slot takes it, so arrival
    jitter does not lower the delivered rate: a 100 Hz stream taken every 40 ms with its
    newest sample (whose reception time is up to 10 ms before the take) delivers 25 Hz under
    a 25 Hz cap, not every other slot. The grid starts at the first message, and again at the
    first after a gap longer than a period (so its second message may come P/2 after it). In
    any window of T seconds fewer than ``T * max_rate_hz + 2.5`` messages are admitted (each
    admitted message lies after the previous one's next slot minus P/2, and slots are at least
    P apart). Times are integers [ns] of the caller's
    clock (the middleware's reception time on the car): no clock is read here.
    """

    __slots__ = ("_early_ns", "_next_ns", "period_ns")

    def __init__(self, max_rate_hz: float) -> None:
        if not 0.0 < max_rate_hz < float("inf"):
            raise ConfigError(f"throttle rate {max_rate_hz!r} Hz; expected a finite rate > 0 Hz")
        #: Slot spacing [ns].
        self.period_ns = max(1, round(NS_PER_S / max_rate_hz))
        self._early_ns = int(self.period_ns * EARLY_FRACTION)
        self._next_ns: int | None = None

    def admit(self, t_ns: int) -> bool:
        """True when the message received at ``t_ns`` [ns] is forwarded, False when it is dropped."""
        slot = self._next_ns
        if slot is not None:
            if t_ns < slot - self._early_ns:
                return False
            following = slot + self.period_ns
            if following > t_ns:
                self._next_ns = following
                return True
        # the first message, or the first after a gap: the grid starts here
        self._next_ns = t_ns + self.period_ns
        return True
