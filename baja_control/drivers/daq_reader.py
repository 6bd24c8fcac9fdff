"""The sensor bridge's reading loop, one step at a time: bus -> decoder, through a BusLink.

Pure (no rclpy; the clocks are injected): ``rx_clock_ns()`` is the clock the samples are
stamped on (the bridge node's ROS time), ``steady_ns()`` a steady clock (the stale watchdog
and the bus recovery run on it). One :meth:`DaqReader.step` opens the bus if it is closed
and due (:class:`~baja_control.drivers.bus_link.BusLink`), else waits for one frame at most
``wait_s`` and hands it to the decoder (:class:`~baja_control.drivers.daq_decoder.DaqDecoder`),
or ticks the decoder when none came. A data frame clears the link's fault (frames flow
again); bus-off and restart error frames go to the link as well as to the decoder (which
counts them).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from typing import Any

from baja_control.drivers.bus_link import CAN_ERR_BUSOFF, CAN_ERR_RESTARTED, BusLink, first_line
from baja_control.drivers.daq_decoder import DaqDecoder, DaqSampleData

#: Longest the reader blocks on the bus when nothing is due [s] (how soon it sees a stop).
IDLE_WAIT_S = 0.1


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

    @property
    def error(self) -> str:
        """What is wrong with the bus now ("" when nothing)."""
        return self.link.error or self.io_error

    def wait_s(self) -> float:
        """How long a step may block: until the decoder's next deadline, at most IDLE_WAIT_S."""
        dec, wait = self.decoder, IDLE_WAIT_S
        cycle, stale = dec.cycle_deadline_ns(), dec.stale_deadline_ns()
        if cycle is not None:
            wait = min(wait, (cycle - self.rx_clock_ns()) * 1e-9)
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
                with self.lock:
                    dec.tick(self.rx_clock_ns(), self.steady_ns())
                return None, min(IDLE_WAIT_S, link.retry_period_s)
        try:
            msg = link.recv(self.wait_s(), self.steady_ns() * 1e-9)
        except (can.CanError, OSError) as exc:
            self.io_error = f"receive failed: {first_line(exc)}"
            return None, IDLE_WAIT_S
        now, steady = self.rx_clock_ns(), self.steady_ns()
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
                dec.tick(now, steady)
                return None, 0.0
            sample = dec.receive(
                msg.arbitration_id,
                msg.data,
                self.reception_ns(msg, now),
                is_extended=msg.is_extended_id,
                is_remote=msg.is_remote_frame,
                is_error=msg.is_error_frame,
                steady_ns=steady,
            )
        return sample, 0.0
