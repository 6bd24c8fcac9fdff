"""Which TCP connections the live view's front takes: at most ``max_connections`` at once.

foxglove-sdk's WebSocket server takes every connection it is offered and keeps a socket, a
task and a message backlog for each; it has no hook to refuse one. The live view therefore
listens itself (:mod:`baja_control.live.relay`) and asks a :class:`ConnectionGate` at each
accept: admitted connections are relayed to the server, the others are closed at once. A
refusal is counted; :class:`RefusalReport` turns the counts into at most one log line per
period, so a connection flood cannot flood the log.

Pure: the caller passes the time [s].
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.errors import ConfigError


@dataclass
class GateCounters:
    """Connections since start."""

    accepted: int = 0  # relayed to the server
    refused: int = 0  # closed at once: max_connections were open
    timed_out: int = 0  # admitted, closed because the handshake did not complete in time


class ConnectionGate:
    """At most ``max_connections`` open at once; :meth:`open` says whether to take one."""

    def __init__(self, max_connections: int) -> None:
        if max_connections < 1:
            raise ConfigError(f"connection gate: max_connections {max_connections!r}; expected an integer >= 1")
        self.max_connections = int(max_connections)
        self.active = 0
        self.counters = GateCounters()

    def open(self) -> bool:
        """True: take the connection (it holds a slot until :meth:`close`); False: refuse (counted)."""
        if self.active >= self.max_connections:
            self.counters.refused += 1
            return False
        self.active += 1
        self.counters.accepted += 1
        return True

    def close(self, *, timed_out: bool = False) -> None:
        """A taken connection ended (``timed_out``: it never completed its handshake)."""
        if self.active <= 0:
            raise ConfigError("connection gate: close() without an open connection")
        self.active -= 1
        if timed_out:
            self.counters.timed_out += 1


class RefusalReport:
    """At most one summary line per ``period_s`` [s] about the refusals since the last line."""

    def __init__(self, period_s: float) -> None:
        if not 0.0 < period_s < float("inf"):
            raise ConfigError(f"refusal report period {period_s!r} s; expected a finite period > 0 s")
        self.period_s = float(period_s)
        self._pending = 0
        self._last_s: float | None = None

    def refused(self, now_s: float) -> int:
        """Count one refusal at ``now_s`` [s]; the number to report now (0: stay quiet)."""
        self._pending += 1
        return self.due(now_s)

    def due(self, now_s: float) -> int:
        """The refusals to report at ``now_s`` [s] (0 while the period since the last line runs)."""
        if self._pending == 0 or (self._last_s is not None and now_s - self._last_s < self.period_s):
            return 0
        n, self._pending, self._last_s = self._pending, 0, now_s
        return n
