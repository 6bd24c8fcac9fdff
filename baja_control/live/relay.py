"""The live view's TCP front: a bounded byte relay in its own thread, in front of the server.

It listens on the configured address and relays each connection's bytes, unchanged, to the
foxglove-sdk server bound on an ephemeral 127.0.0.1 port. What the server cannot do, it does:

- at most ``max_connections`` connections at once (:class:`~baja_control.live.gate.ConnectionGate`):
  a connection beyond them is accepted and closed at once, before the server sees it, so a
  connection flood costs a socket for a moment and nothing stays;
- a connection whose server has not answered (the WebSocket handshake's first response
  bytes) within ``handshake_timeout_s`` is closed: a client that connects and sends nothing
  holds a slot that long only;
- at most ``buffer_bytes`` are buffered per direction of a connection: a full buffer stops
  reading from that side, so a slow client pushes back on the server's socket (which then
  drops that client's oldest messages beyond its backlog) and never grows memory here.

One selector, one thread, non-blocking sockets; what arrives is sent on at once and only the
part the peer's socket does not take is buffered. Refusals are logged at DEBUG and summarised
in at most one warning per ``report_period_s``.
"""

from __future__ import annotations

import contextlib
import errno
import selectors
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from baja_control.errors import ConfigError
from baja_control.live.gate import ConnectionGate, RefusalReport

#: Bytes taken from a socket per read [B].
READ_BYTES = 65536
#: Pending connections the kernel queues before the front accepts them.
LISTEN_BACKLOG = 64
#: Shortest time between two passes over the sockets while connections are relayed [s]: the
#: server writes each message on its own, so a pass per message would cost the car a Python
#: loop per message; at most one pass per interval lets what arrived gather in the socket so
#: one read and one write carry it (each system call costs the car tens of microseconds). The
#: node's own wake-up period at the default 25 Hz: the view lags by up to one sample more; the
#: throughput per connection is at most READ_BYTES per pass (1.6 MB/s, far above a view's).
PASS_INTERVAL_S = 0.04

Log = Callable[[str], None]


@dataclass(eq=False)
class _Pipe:
    """One relayed connection: the client's socket, the server's, and a buffer each way."""

    client: socket.socket
    server: socket.socket
    deadline_s: float  # the server must have answered by then [s, monotonic]
    answered: bool = False
    closed: bool = False
    to_server: bytearray = field(default_factory=bytearray)
    to_client: bytearray = field(default_factory=bytearray)
    masks: dict[int, int] = field(default_factory=dict)  # registered selector events per fd


class TcpFront:
    """Listens on ``host:port`` (0: any free port, :attr:`port` says which) and relays to
    ``127.0.0.1:upstream_port`` (module doc). :meth:`start` runs the thread, :meth:`stop` ends it."""

    def __init__(
        self,
        host: str,
        port: int,
        upstream_port: int,
        *,
        max_connections: int,
        buffer_bytes: int,
        handshake_timeout_s: float,
        report_period_s: float,
        debug: Log,
        warn: Log,
    ) -> None:
        if buffer_bytes < 1 or not 0.0 < handshake_timeout_s < float("inf"):
            raise ConfigError(
                f"tcp front: buffer_bytes {buffer_bytes!r}, handshake_timeout_s {handshake_timeout_s!r}; "
                "expected >= 1 B and a finite timeout > 0 s"
            )
        self.gate = ConnectionGate(max_connections)
        self._report = RefusalReport(report_period_s)
        self._upstream = ("127.0.0.1", int(upstream_port))
        self._cap = int(buffer_bytes)
        self._timeout_s = float(handshake_timeout_s)
        self._debug, self._warn = debug, warn
        self._sel = selectors.DefaultSelector()
        self._pipes: dict[int, _Pipe] = {}  # by fd of either socket
        self._waiting: set[_Pipe] = set()  # relayed, the server has not answered yet
        try:
            infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
            family, _, _, _, addr = infos[0]
            self._listener = socket.socket(family, socket.SOCK_STREAM)
        except OSError as exc:
            raise ConfigError(f"cannot resolve {host}:{port}: {exc.strerror or exc}") from None
        try:
            self._listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self._listener.bind(addr)
            self._listener.listen(LISTEN_BACKLOG)
        except OSError as exc:
            self._listener.close()
            raise ConfigError(f"cannot listen on {host}:{port}: {exc.strerror or exc}") from None
        self._listener.setblocking(False)
        #: The port listened on.
        self.port = int(self._listener.getsockname()[1])
        self._wake_r, self._wake_w = socket.socketpair()
        self._wake_r.setblocking(False)
        self._sel.register(self._listener, selectors.EVENT_READ)
        self._sel.register(self._wake_r, selectors.EVENT_READ)
        self._stopping = False
        self._last_pass_s = 0.0
        self._thread = threading.Thread(target=self._run, name="live_view_tcp_front", daemon=True)

    # -- control (any thread) -----------------------------------------------------------------
    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        """End the thread and close every socket (idempotent)."""
        self._stopping = True
        with contextlib.suppress(OSError):
            self._wake_w.send(b"x")
        if self._thread.is_alive():
            self._thread.join()
        elif not self._thread.ident:  # never started: close here
            self._close_all()

    @property
    def active(self) -> int:
        """Connections relayed now."""
        return self.gate.active

    # -- the thread -----------------------------------------------------------------------------
    def _run(self) -> None:
        try:
            while not self._stopping:
                if self._pipes and (delay := self._last_pass_s + PASS_INTERVAL_S - time.monotonic()) > 0:
                    time.sleep(delay)
                ready = self._sel.select(self._next_timeout())
                self._last_pass_s = time.monotonic()
                for key, events in ready:
                    sock = key.fileobj
                    if sock is self._listener:
                        self._accept()
                    elif sock is self._wake_r:
                        with contextlib.suppress(OSError):
                            self._wake_r.recv(64)
                    else:
                        pipe = self._pipes.get(key.fd)
                        if pipe is not None:
                            self._service(pipe, key.fd, events)
                self._expire(time.monotonic())
        finally:
            self._close_all()

    def _next_timeout(self) -> float:
        now = time.monotonic()
        waiting = [p.deadline_s for p in self._waiting]
        periodic = self._report.period_s  # a pending refusal summary is written at the latest then
        return max(0.0, min([periodic, *(d - now for d in waiting)]))

    def _accept(self) -> None:
        while True:
            try:
                conn, peer = self._listener.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError as exc:  # e.g. EMFILE: the connection stays queued; retry a pass later
                self._debug(f"accept failed: {exc.strerror or exc}")
                self._summarise(self._report.refused(time.monotonic()))
                time.sleep(PASS_INTERVAL_S)  # the listener stays readable: no busy loop meanwhile
                return
            if not self.gate.open():
                conn.close()  # refused at once: the server never sees it
                self._debug(f"connection from {peer[0]}:{peer[1]} refused: {self.gate.max_connections} open")
                self._summarise(self._report.refused(time.monotonic()))
                continue
            self._relay(conn, peer)

    def _relay(self, conn: socket.socket, peer: tuple[str, int]) -> None:
        conn.setblocking(False)
        up = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        up.setblocking(False)
        err = up.connect_ex(self._upstream)
        if err not in (0, errno.EINPROGRESS):
            conn.close()
            up.close()
            self.gate.close()
            self._warn(f"live view: cannot reach its server on {self._upstream[1]}: {errno.errorcode.get(err, err)}")
            return
        for s in (conn, up):
            s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        pipe = _Pipe(conn, up, time.monotonic() + self._timeout_s)
        self._pipes[conn.fileno()] = self._pipes[up.fileno()] = pipe
        self._waiting.add(pipe)
        self._update(pipe)
        self._debug(f"connection from {peer[0]}:{peer[1]} relayed ({self.gate.active} open)")

    def _service(self, pipe: _Pipe, fd: int, events: int) -> None:
        from_client = fd == pipe.client.fileno()
        src, dst = (pipe.client, pipe.server) if from_client else (pipe.server, pipe.client)
        out = pipe.to_server if from_client else pipe.to_client  # what src sends, waiting for dst
        back = pipe.to_client if from_client else pipe.to_server  # what waits for src
        try:
            if events & selectors.EVENT_WRITE and back:
                del back[: src.send(back)]
            room = self._cap - len(out)
            if events & selectors.EVENT_READ and room > 0:
                data = src.recv(min(READ_BYTES, room))
                if not data:
                    self._flush_and_close(pipe)
                    return
                if not from_client and not pipe.answered:
                    pipe.answered = True
                    self._waiting.discard(pipe)
                if out:
                    out += data
                else:
                    sent = _send_some(dst, data)
                    out += data[sent:]
        except (BlockingIOError, InterruptedError):
            pass
        except OSError:
            self._close(pipe)
            return
        self._update(pipe)

    def _update(self, pipe: _Pipe) -> None:
        """Register what each socket waits for: read while its outgoing buffer has room, write while
        bytes wait for it; neither: unregistered (a full buffer stops reading that side)."""
        for sock, out, back in (
            (pipe.client, pipe.to_server, pipe.to_client),
            (pipe.server, pipe.to_client, pipe.to_server),
        ):
            mask = (selectors.EVENT_READ if len(out) < self._cap else 0) | (selectors.EVENT_WRITE if back else 0)
            fd = sock.fileno()
            old = pipe.masks.get(fd, 0)
            if mask == old:
                continue
            if not old:
                self._sel.register(sock, mask)
            elif mask:
                self._sel.modify(sock, mask)
            else:
                self._sel.unregister(sock)
            pipe.masks[fd] = mask

    def _flush_and_close(self, pipe: _Pipe) -> None:
        """One side ended: hand over what is buffered (as far as the socket takes it now), close both."""
        for sock, data in ((pipe.server, pipe.to_server), (pipe.client, pipe.to_client)):
            if data:
                with contextlib.suppress(OSError):
                    sock.send(data)
        self._close(pipe)

    def _close(self, pipe: _Pipe, *, timed_out: bool = False) -> None:
        if pipe.closed:
            return
        pipe.closed = True
        self._waiting.discard(pipe)
        for sock in (pipe.client, pipe.server):
            fd = sock.fileno()
            if fd >= 0:
                self._pipes.pop(fd, None)
                if pipe.masks.get(fd):
                    self._sel.unregister(sock)
            sock.close()
        self.gate.close(timed_out=timed_out)

    def _expire(self, now_s: float) -> None:
        for pipe in [p for p in self._waiting if now_s >= p.deadline_s]:
            self._debug(f"connection closed: no handshake within {self._timeout_s:g} s")
            self._close(pipe, timed_out=True)
        self._summarise(self._report.due(now_s))

    def _summarise(self, n: int) -> None:
        if n:
            self._warn(
                f"live view refused {n} connection(s) beyond max_clients={self.gate.max_connections} "
                f"(at most one such line per {self._report.period_s:g} s; {self.gate.counters.refused} since start)"
            )

    def _close_all(self) -> None:
        for pipe in set(self._pipes.values()):
            self._close(pipe)
        for s in (self._listener, self._wake_r, self._wake_w):
            with contextlib.suppress(KeyError, ValueError):
                self._sel.unregister(s)
            s.close()
        self._sel.close()


def _send_some(sock: socket.socket, data: bytes) -> int:
    """What a non-blocking socket takes of ``data`` now [B] (0 when its buffer is full)."""
    try:
        return sock.send(data)
    except (BlockingIOError, InterruptedError):
        return 0
