"""A CAN bus that comes back: open, watch and reopen one python-can bus.

Pure (no rclpy, no clock reads: every call takes ``now_s``, a monotonic time [s]); the bus is
made by an injected ``opener`` (``baja_control.drivers.bus.open_bus`` on the car, a fake in
tests). The damper driver's core and the sensor bridge read and write through it, so both
recover the same way from the three faults of a SocketCAN link:

- **bus-off** (the CAN controller left the bus after too many errors: an error frame with
  ``CAN_ERR_BUSOFF``). The kernel restarts the controller itself when the interface has a
  ``restart-ms``, and says so with a ``CAN_ERR_RESTARTED`` error frame; a bus-off that lasts
  ``retry_period_s`` without a restart or a frame closes the bus and reopens it.
- **interface down** (``ENETDOWN`` from a receive or a send: ``ip link set canX down``, or a
  bus-off the kernel turned into a down link). The bus is closed and reopened every
  ``retry_period_s`` until it opens.
- **device lost** (``ENODEV`` / ``ENXIO``: the USB adapter unplugged, the interface gone; a
  socket bound to it would wait for ever). The same: closed, reopened every
  ``retry_period_s`` (the open fails while the interface is absent and succeeds once udev
  brings it back).

:attr:`error` names the fault while it lasts; it is cleared by the first data frame received
after it (frames flow again), or by the controller's restart report. A bus that never opened
(the link not up yet at boot) is tried every ``retry_period_s`` the same way. Each event is
counted in :class:`BusCounters`. Any other receive or send error (a full transmit queue, a
frame nobody acknowledges) is left to the caller: it is no fault of the link.
"""

from __future__ import annotations

import errno
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from baja_control.errors import ConfigError

#: Linux SocketCAN error-frame classes (linux/can/error.h), in the error frame's id.
CAN_ERR_BUSOFF = 0x040
CAN_ERR_RESTARTED = 0x100
#: errno values that mean the interface is down (the socket stays bound; it works once the
#: link is up again, but it is reopened all the same).
DOWN_ERRNOS = frozenset({errno.ENETDOWN})
#: errno values that mean the interface is gone (the socket is unbound and would wait for ever).
GONE_ERRNOS = frozenset({errno.ENODEV, errno.ENXIO})
#: Failed opens in a row between two log lines (the first is logged at once).
LOG_EVERY_FAILED_OPENS = 10


@dataclass
class BusCounters:
    """Bus events since start [1]."""

    bus_off_events: int = 0  # bus-off error frames (each start of a bus-off)
    bus_down_events: int = 0  # receives or sends that failed with ENETDOWN (interface down)
    device_lost_events: int = 0  # receives or sends that failed with ENODEV/ENXIO (interface gone)
    reopen_attempts: int = 0  # opens tried after a fault or a failed first open
    reopens: int = 0  # of those, the ones that opened the bus


def error_number(exc: BaseException) -> int | None:
    """The errno behind a python-can or OS error (``CanError.error_code``, ``OSError.errno``,
    or that of the error it was raised from); None if there is none."""
    seen: BaseException | None = exc
    for _ in range(4):
        if seen is None:
            return None
        code = getattr(seen, "error_code", None)
        if code is None and isinstance(seen, OSError):
            code = seen.errno
        if isinstance(code, int):
            return code
        seen = seen.__cause__ or seen.__context__
    return None


def first_line(exc: BaseException) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]


class BusLink:
    """One CAN bus, reopened after a fault (see the module doc).

    ``opener()`` returns an open bus or raises :class:`ConfigError` with a one-line reason;
    ``log(level, text)`` (``level`` "info" or "warning") reports each event; both optional
    (no opener: the bus is given with :meth:`set` and never reopened).
    """

    def __init__(
        self,
        opener: Callable[[], Any] | None = None,
        retry_period_s: float = 1.0,
        log: Callable[[str, str], None] | None = None,
    ) -> None:
        self.opener = opener
        self.retry_period_s = float(retry_period_s)
        self.log = log
        self.counters = BusCounters()
        self.bus: Any = None
        #: The link's fault while it lasts ("" when none).
        self.error = "not open yet"
        self._next_open_s = -math.inf  # the first open is due at once
        self._opened_before = False
        self._failed_opens = 0
        self._bus_off_since: float | None = None
        self._fault = ""  # the fault that closed the bus, until it is open again

    # -- the bus --------------------------------------------------------------------------
    def set(self, bus: Any, reason: str = "") -> None:
        """Use ``bus`` from now on (no fault); ``None``: no bus, ``reason`` the fault."""
        self.bus = bus
        self.error = "" if bus is not None else (reason or "no CAN bus")
        self._bus_off_since = None
        if bus is not None:
            self._opened_before = True

    def service(self, now_s: float) -> bool:
        """Open the bus when it is closed and an attempt is due; close it first when a bus-off
        outlasted ``retry_period_s``. True when a bus was opened by this call."""
        if self.bus is not None:
            if self._bus_off_since is None or now_s - self._bus_off_since < self.retry_period_s:
                return False
            self._drop(f"bus-off for {now_s - self._bus_off_since:.1f} s without a restart", now_s, at_once=True)
        if self.opener is None or now_s < self._next_open_s:
            return False
        # one attempt per period, on the period's grid while the caller keeps up (no drift)
        due = self._next_open_s + self.retry_period_s
        self._next_open_s = due if now_s < due else now_s + self.retry_period_s
        retry = self._opened_before or self._failed_opens > 0
        if retry:
            self.counters.reopen_attempts += 1
        try:
            bus = self.opener()
        except ConfigError as exc:
            self._failed_opens += 1
            self.error = f"{self._fault}; reopen failed: {exc}" if self._fault else str(exc)
            if self._failed_opens % LOG_EVERY_FAILED_OPENS == 1:
                self._log("warning", f"{exc}; retrying every {self.retry_period_s:g} s ({self._failed_opens} tried)")
            return False
        self.bus = bus
        if retry:
            self.counters.reopens += 1
            self.error = f"{self._fault}; reopened, waiting for frames" if self._fault else ""
            self._log("info", f"CAN bus open after {self._failed_opens + 1} attempt(s)")
        else:
            self.error = ""
        self._opened_before = True
        self._failed_opens = 0
        self._fault = ""
        return True

    def close(self) -> None:
        """Shut the bus down (errors of a bus already gone are ignored)."""
        bus, self.bus = self.bus, None
        if bus is not None:
            try:
                bus.shutdown()
            except Exception:  # a lost device's socket may fail to close: it is gone either way
                pass

    # -- reading and writing --------------------------------------------------------------
    def recv(self, timeout: float, now_s: float) -> Any:
        """The next frame (None: none within ``timeout``, or no bus). A link fault is handled
        here (the bus closed, the reopen scheduled); any other error is raised to the caller."""
        bus = self.bus
        if bus is None:
            return None
        try:
            return bus.recv(timeout=timeout)
        except Exception as exc:
            if not self._link_fault(exc, "receive", now_s):
                raise
            return None

    def send(self, msg: Any, timeout: float, now_s: float) -> bool:
        """Send ``msg``; False if there is no bus or the link failed (handled here); any other
        error is raised to the caller."""
        bus = self.bus
        if bus is None:
            return False
        try:
            bus.send(msg, timeout=timeout)
        except Exception as exc:
            if not self._link_fault(exc, "send", now_s):
                raise
            return False
        return True

    # -- what the frames say ---------------------------------------------------------------
    def bus_off(self, now_s: float) -> None:
        """A bus-off error frame from the CAN controller."""
        if self._bus_off_since is None:
            self.counters.bus_off_events += 1
            self._bus_off_since = now_s
            self.error = "bus-off error frame from the CAN controller"
            self._log("warning", f"{self.error}; reopening if it lasts {self.retry_period_s:g} s")

    def restarted(self, now_s: float) -> None:
        """The controller's restart report (CAN_ERR_RESTARTED): back on the bus."""
        if self._bus_off_since is not None or self.error:
            self._log("info", "CAN controller restarted after bus-off")
        self._bus_off_since = None
        self.error = ""

    def frame_ok(self, now_s: float) -> None:
        """A data frame was received: the bus works (clears the fault)."""
        if self.error:
            self._log("info", f"frames flow again on the CAN bus (was: {self.error})")
            self.error = ""
        self._bus_off_since = None

    # -- internals -------------------------------------------------------------------------
    def _link_fault(self, exc: BaseException, what: str, now_s: float) -> bool:
        code = error_number(exc)
        if code in DOWN_ERRNOS:
            self.counters.bus_down_events += 1
            kind = "interface down"
        elif code in GONE_ERRNOS:
            self.counters.device_lost_events += 1
            kind = "device lost"
        else:
            return False
        self._drop(f"{what} failed ({kind}): {first_line(exc)}", now_s, at_once=False)
        return True

    def _drop(self, why: str, now_s: float, at_once: bool) -> None:
        self.close()
        self.error = self._fault = why
        self._bus_off_since = None
        # a fault: the first reopen after one retry period (a link going down often comes up
        # within it); a bus-off that already lasted the period: at once
        self._next_open_s = now_s if at_once else now_s + self.retry_period_s
        if self.opener is None:
            self._log("warning", f"CAN bus {why}; no way to reopen it")
        else:
            self._log("warning", f"CAN bus {why}; closed, reopening every {self.retry_period_s:g} s")

    def _log(self, level: str, text: str) -> None:
        if self.log is not None:
            self.log(level, text)
