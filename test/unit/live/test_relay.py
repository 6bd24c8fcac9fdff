"""The live view's TCP front on loopback, in front of a plain echo server: bytes pass unchanged
both ways through a small buffer, connections beyond the cap are closed at accept, a
connection whose server never answers is closed after the handshake timeout, and a closed
connection frees its slot."""

from __future__ import annotations

import contextlib
import os
import socket
import threading
import time
from collections.abc import Callable, Iterator

import pytest

from baja_control.errors import ConfigError
from baja_control.live.relay import TcpFront

#: Longer than any wait below: a connection the front holds is never closed by the timeout
#: during a test that does not ask for it.
HOLD_S = 60.0
#: Socket timeout of the test's clients [s]: well below HOLD_S, so a refused connection (EOF at
#: once) is told apart from a held one (the timeout).
CLIENT_TIMEOUT_S = 20.0


class _Upstream:
    """A loopback server: ``echo`` sends back what it reads; otherwise it reads and never answers."""

    def __init__(self, echo: bool) -> None:
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.echo = echo
        self.conns: list[socket.socket] = []
        self._threads: list[threading.Thread] = []
        t = threading.Thread(target=self._accept, daemon=True)
        t.start()
        self._threads.append(t)

    def _accept(self) -> None:
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.conns.append(conn)
            t = threading.Thread(target=self._serve, args=(conn,), daemon=True)
            t.start()
            self._threads.append(t)

    def _serve(self, conn: socket.socket) -> None:
        with contextlib.suppress(OSError):
            while data := conn.recv(65536):
                if self.echo:
                    conn.sendall(data)
        conn.close()

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.sock.shutdown(socket.SHUT_RDWR)  # wakes the accept() blocked in its thread (Linux)
        self.sock.close()
        for c in self.conns:
            with contextlib.suppress(OSError):
                c.shutdown(socket.SHUT_RDWR)
            c.close()
        for t in self._threads:
            t.join(timeout=CLIENT_TIMEOUT_S)


def _wait(cond: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.01)


@contextlib.contextmanager
def _front(
    echo: bool = True, max_connections: int = 2, buffer_bytes: int = 4096, timeout_s: float = HOLD_S
) -> Iterator[tuple[TcpFront, list[str]]]:
    up = _Upstream(echo)
    lines: list[str] = []
    front = TcpFront(
        "127.0.0.1",
        0,
        up.port,
        max_connections=max_connections,
        buffer_bytes=buffer_bytes,
        handshake_timeout_s=timeout_s,
        report_period_s=HOLD_S,
        debug=lambda m: lines.append("DEBUG " + m),
        warn=lambda m: lines.append("WARN " + m),
    )
    front.start()
    try:
        yield front, lines
    finally:
        front.stop()
        up.close()


def _connect(port: int) -> socket.socket:
    return socket.create_connection(("127.0.0.1", port), timeout=CLIENT_TIMEOUT_S)


def test_bytes_pass_unchanged_both_ways_through_a_buffer_smaller_than_the_stream():
    payload = os.urandom(200_000)  # 50 times the front's buffer (4 kB per 40 ms pass: 2 s)
    with _front(buffer_bytes=4096) as (front, _):
        c = _connect(front.port)
        got = bytearray()

        def read() -> None:
            while len(got) < len(payload):
                chunk = c.recv(65536)
                if not chunk:
                    return
                got.extend(chunk)

        reader = threading.Thread(target=read)
        reader.start()
        c.sendall(payload)
        reader.join(timeout=CLIENT_TIMEOUT_S * 3)
        c.close()
    assert bytes(got) == payload


def test_connections_beyond_the_cap_are_closed_at_once_and_counted():
    n_max, attempts = 2, 50
    with _front(max_connections=n_max) as (front, lines):
        held = [_connect(front.port) for _ in range(n_max)]
        for s in held:  # served: the echo answers through the front
            s.sendall(b"ping")
            assert s.recv(4) == b"ping"
        refused = 0
        for _ in range(attempts):
            s = _connect(front.port)
            try:
                s.sendall(b"GET")
                data = s.recv(16)  # EOF (or a reset) at once, not the client's timeout
            except (ConnectionResetError, BrokenPipeError):
                data = b""
            refused += data == b""
            s.close()
        assert refused == attempts
        assert front.gate.counters.refused == attempts and front.active == n_max
        for s in held:  # the served ones are untouched
            s.sendall(b"pong")
            assert s.recv(4) == b"pong"
            s.close()
    assert sum("DEBUG connection from" in m and "refused" in m for m in lines) == attempts
    assert sum(m.startswith("WARN") for m in lines) == 1  # one summary line in the period, not 50


def test_a_closed_connection_frees_its_slot():
    with _front(max_connections=1) as (front, _):
        a = _connect(front.port)
        a.sendall(b"x")
        assert a.recv(1) == b"x"
        a.close()
        _wait(lambda: front.active == 0, CLIENT_TIMEOUT_S, "the front to see the close")
        b = _connect(front.port)
        b.sendall(b"y")
        assert b.recv(1) == b"y"
        b.close()
    assert front.gate.counters.refused == 0 and front.gate.counters.accepted == 2


def test_a_connection_whose_server_never_answers_is_closed_after_the_handshake_timeout():
    timeout_s = 0.3
    with _front(echo=False, max_connections=1, timeout_s=timeout_s) as (front, lines):
        t0 = time.monotonic()
        a = _connect(front.port)
        a.sendall(b"GET / HTTP/1.1\r\n")  # an unfinished handshake: the server waits for more
        assert a.recv(16) == b""  # closed by the front
        assert time.monotonic() - t0 >= timeout_s  # not before the timeout (a lower bound only)
        a.close()
        _wait(lambda: front.active == 0, CLIENT_TIMEOUT_S, "the slot to be freed")
        assert front.gate.counters.timed_out == 1
    assert any("no handshake within 0.3 s" in m for m in lines)


def test_a_busy_port_is_one_config_error():
    with socket.create_server(("127.0.0.1", 0)) as busy:
        port = busy.getsockname()[1]
        with pytest.raises(ConfigError, match=rf"cannot listen on 127\.0\.0\.1:{port}: Address already in use"):
            TcpFront(
                "127.0.0.1",
                port,
                1,
                max_connections=1,
                buffer_bytes=4096,
                handshake_timeout_s=1.0,
                report_period_s=1.0,
                debug=print,
                warn=print,
            )
