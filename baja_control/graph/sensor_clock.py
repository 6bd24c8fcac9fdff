"""Per-sensor stamps from drivers on their own clocks, mapped onto the receiver's clock.

A standard sensor driver may stamp its messages from its own, free-running clock (the
IMU's counter, a second computer without time sync): its stamps differ from the receiver's
clock by an offset that drifts. Judged as they are, such stamps look late or ahead (the
future gate rejects them) and never group with the other sensors' stamps. With a window
``W`` > 0, each topic (slot) gets the sensor bridge's stamp rule
(:class:`baja_control.drivers.daq_decoder.StampMapper`): ``stamp' = stamp + offset``, the
offset following the smallest reception delay seen (a driver clock slower or faster than
the receiver's by up to ``max_clock_drift`` is followed; a clock step is measured again), so
a mapped stamp is never later than its reception and the sensors of one sample share a
stamp within their delivery jitter. A message stamped more than ``W`` from its reception
time (either side) is refused and counted: the window bounds how far a driver's clock may
be off, so a wild clock cannot pass as a sensor. Pure (no rclpy, no clock reads).
"""

from __future__ import annotations

from collections.abc import Sequence

from baja_control.drivers.daq_decoder import StampMapper

#: How fast a driver's clock may run off the receiver's [s/s] (crystals ~50 ppm; NTP slews <= 500 ppm).
MAX_CLOCK_DRIFT = 1.0e-3
#: Deliveries later than the offset by this much, RESYNC_SAMPLES in a row: the clock stepped [s].
MAX_STAMP_LAG_S = 0.05
RESYNC_SAMPLES = 10


class SensorClocks:
    """``map(slot, stamp_ns, rx_ns)``: the stamp on the receiver's clock [ns], or None (refused:
    more than ``window_ns`` from its reception; counted in :attr:`refused`)."""

    def __init__(self, slots: Sequence[str], window_ns: int) -> None:
        if window_ns <= 0:
            raise ValueError(f"window_ns: value {window_ns!r}; expected > 0 (0: stamps on the receiver's clock)")
        self.window_ns = int(window_ns)
        self._mappers = {s: StampMapper(MAX_CLOCK_DRIFT, MAX_STAMP_LAG_S, RESYNC_SAMPLES) for s in slots}
        self.refused = 0  # messages stamped beyond the window

    def map(self, slot: str, stamp_ns: int, rx_ns: int) -> int | None:
        if abs(rx_ns - stamp_ns) > self.window_ns:
            self.refused += 1
            return None
        return self._mappers[slot].map(stamp_ns, rx_ns)

    def offset_ns(self, slot: str) -> int | None:
        """The slot's current offset (driver clock -> receiver clock) [ns]; None before its first message."""
        return self._mappers[slot].offset_ns
