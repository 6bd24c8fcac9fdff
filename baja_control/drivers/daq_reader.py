"""The sensor bridge's reading loop, one step at a time: bus -> decoder, through a BusLink.

Pure (no rclpy; the clocks are injected): ``rx_clock_ns()`` is the clock the samples are
stamped on (the bridge node's ROS time), ``steady_ns()`` a steady clock (the stale watchdog
and the bus recovery run on it). One :meth:`DaqReader.step` opens the bus if it is closed
and due (:class:`~baja_control.drivers.bus_link.BusLink`), else waits for one frame at most
``wait_s`` and hands it to the decoder (:class:`~baja_control.drivers.daq_decoder.DaqDecoder`),
or ticks the decoder when none came. A data frame clears the link's fault (frames flow
again); bus-off and restart error frames go to the link as well as to the decoder (which
counts them).

The decoder works on the steady clock: each frame's reception time (the interface's timestamp,
via ``reception_ns``, else the read time) is taken off the system clock with the two clocks'
offset (:class:`~baja_control.drivers.system_clock.SystemClockOffset`), and each sample's
stamp is put back on the system clock with the offset of the moment it is published. So a
step of the system clock moves the stamps with it at once, the logger-to-computer mapping is
kept (the logger's clock did not step), and a cycle open across it is neither split nor
stale; each step is counted and handed to the caller (:attr:`DaqReader.clock_steps`). For
``TRUST_AFTER_STEP_NS`` after a step the read time stands for the interface's timestamps: a
frame received before the step but read after carries a timestamp on the old clock.
"""

from __future__ import annotations

import contextlib
from collections import deque
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from baja_control.drivers.bus_link import CAN_ERR_BUSOFF, CAN_ERR_RESTARTED, BusLink, first_line
from baja_control.drivers.daq_decoder import DaqDecoder, DaqSampleData
from baja_control.drivers.system_clock import ClockStep, SystemClockOffset

#: Longest the reader blocks on the bus when nothing is due [s] (how soon it sees a stop).
IDLE_WAIT_S = 0.1
#: How long after a step of the system clock the interfaces' frame timestamps are not used
#: [ns]: the plausibility window of the bridge's reception time (frames older are not used anyway).
TRUST_AFTER_STEP_NS = 1_000_000_000


class DaqReader:
    """Steps the bridge's reading (see the module doc)."""

    def __init__(
        self,
        decoder: DaqDecoder,
        link: BusLink,
        rx_clock_ns: Callable[[], int],
        steady_ns: Callable[[], int],
        reception_ns: Callable[[Any, int], int] = lambda msg, now_ns: now_ns,
        lock: Any = None,
    ) -> None:
        self.decoder = decoder
        self.link = link
        self.rx_clock_ns = rx_clock_ns
        self.steady_ns = steady_ns
        self.reception_ns = reception_ns
        #: Held around every decoder call (the node's status timer reads the decoder).
        self.lock = lock if lock is not None else contextlib.nullcontext()
        #: The last receive failed, not by a link fault ("" when none); cleared by a frame.
        self.io_error = ""
        #: The system clock against the steady one; its steps not yet taken by the caller.
        self.clock = SystemClockOffset()
        self.clock_steps: deque[ClockStep] = deque(maxlen=16)

    def _read_clocks(self) -> tuple[int, int]:
        """(system, steady) [ns], read in that order (see SystemClockOffset)."""
        return self.rx_clock_ns(), self.steady_ns()

    def system_offset_ns(self) -> int:
        """The system clock minus the steady clock [ns] (read now if not yet known)."""
        if self.clock.offset_ns is None:
            self.clock.update(*self._read_clocks(), self._read_clocks)
        return int(self.clock.offset_ns or 0)

    @property
    def error(self) -> str:
        """What is wrong with the bus now ("" when nothing)."""
        return self.link.error or self.io_error

    def wait_s(self) -> float:
        """How long a step may block: until the decoder's next deadline, at most IDLE_WAIT_S."""
        dec, wait = self.decoder, IDLE_WAIT_S
        cycle, stale = dec.cycle_deadline_ns(), dec.stale_deadline_ns()
        if cycle is not None:  # the decoder's reception times are on the steady clock
            wait = min(wait, (cycle - self.steady_ns()) * 1e-9)
        if stale is not None:
            wait = min(wait, (stale - self.steady_ns()) * 1e-9)
        return max(wait, 0.0)

    def step(self) -> tuple[DaqSampleData | None, float]:
        """One step: (the sample it completed or None, how long the caller should pause before
        the next step [s]: 0 while the bus is open, else until the next open is worth trying)."""
        import can

        dec, link = self.decoder, self.link
        if link.bus is None:
            link.service(self.steady_ns() * 1e-9)
            if link.bus is None:  # still closed: the watchdog goes on
                steady = self.steady_ns()
                with self.lock:
                    dec.tick(steady, steady)
                return None, min(IDLE_WAIT_S, link.retry_period_s)
        try:
            msg = link.recv(self.wait_s(), self.steady_ns() * 1e-9)
        except (can.CanError, OSError) as exc:
            self.io_error = f"receive failed: {first_line(exc)}"
            return None, IDLE_WAIT_S
        now, steady = self._read_clocks()
        step = self.clock.update(now, steady, self._read_clocks)
        if step is not None:
            self.clock_steps.append(step)
        off = int(self.clock.offset_ns or 0)
        last = self.clock.last_step
        trusted = last is None or steady - last.steady_ns >= TRUST_AFTER_STEP_NS
        if msg is not None:
            if not msg.is_error_frame:
                link.frame_ok(steady * 1e-9)  # a data frame: the bus works
                self.io_error = ""
            elif msg.arbitration_id & CAN_ERR_BUSOFF:
                link.bus_off(steady * 1e-9)
            elif msg.arbitration_id & CAN_ERR_RESTARTED:
                link.restarted(steady * 1e-9)
        with self.lock:
            if msg is None:
                dec.tick(steady, steady)
                return None, 0.0
            rx = self.reception_ns(msg, now) if trusted else now
            sample = dec.receive(
                msg.arbitration_id,
                msg.data,
                rx - off,
                is_extended=msg.is_extended_id,
                is_remote=msg.is_remote_frame,
                is_error=msg.is_error_frame,
                steady_ns=steady,
            )
        if sample is not None:  # back on the system clock, as it is now
            sample = replace(sample, stamp_ns=sample.stamp_ns + off, last_rx_ns=sample.last_rx_ns + off)
        return sample, 0.0
