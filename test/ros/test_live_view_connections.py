"""The live view's connection cap against a loopback flood: with max_clients connections open,
300 more are closed at once (the server never sees them), the process's memory does not grow
with them, a served client still gets its data, and a closed connection frees its slot."""

from __future__ import annotations

import contextlib
import importlib.util
import re
import socket
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
NS = "/lv_conn"
MAX_CLIENTS, ATTEMPTS = 2, 300
#: The front's handshake timeout here [s]: a held (not refused) connection would stay open this
#: long, far beyond CLIENT_TIMEOUT_S, so an EOF within CLIENT_TIMEOUT_S is a refusal at accept.
HANDSHAKE_TIMEOUT_S = 60.0
CLIENT_TIMEOUT_S = 20.0
#: Without a cap, 300 connections cost the process +45 MB (about 150 kB each: a socket, a task
#: and a backlog in the server); with it the refused ones keep nothing, so the growth must stay
#: a small fraction of that: what 30 uncapped connections would cost.
RSS_GROWTH_BOUND_B = 45e6 / 10
PUB_RATE_HZ, PUB_S = 100.0, 2.0


def _client_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("foxglove_ws_client", HERE / "foxglove_ws_client.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)
    spec.loader.exec_module(mod)
    return mod


def _wait(cond: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


def _rss_b(pid: int) -> int:
    m = re.search(r"VmRSS:\s+(\d+) kB", Path(f"/proc/{pid}/status").read_text())
    assert m
    return int(m.group(1)) * 1024


def _attempt(port: int) -> tuple[socket.socket, bool]:
    """A connection that sends a WebSocket handshake; (its socket, refused: EOF or reset at once)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=CLIENT_TIMEOUT_S)
    try:
        s.sendall(
            b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
            b"Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n"
        )
        return s, s.recv(4096) == b""
    except (ConnectionResetError, BrokenPipeError):
        return s, True


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_connections_beyond_max_clients_are_refused_at_once_and_cost_nothing(processes: ProcessGroup) -> None:
    import rclpy
    from rclpy.serialization import deserialize_message

    from baja_control.graph.topics import DAQ, resolve
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import DaqSample

    fx = _client_module()
    proc = processes.python(
        "live_view",
        [
            "-m",
            "baja_control.nodes.live_view",
            "--ros-args",
            "-r",
            f"__ns:={NS}",
            "-p",
            "port:=0",
            "-p",
            f"max_clients:={MAX_CLIENTS}",
            "-p",
            f"handshake_timeout_s:={HANDSHAKE_TIMEOUT_S}",
        ],
    )
    found: list[int] = []

    def listening() -> bool:
        m = re.search(r"live view on ws://127\.0\.0\.1:(\d+)", processes.log("live_view"))
        assert proc.poll() is None, processes.log("live_view")
        if m:
            found.append(int(m.group(1)))
        return bool(m)

    _wait(listening, 60.0, "the live view to listen")
    t0 = time.monotonic()
    port = found[0]
    daq_name = resolve(DAQ, NS)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    served = [fx.FoxgloveClient("127.0.0.1", port, timeout_s=CLIENT_TIMEOUT_S) for _ in range(MAX_CLIENTS)]
    flood: list[socket.socket] = []
    try:
        channels = [c.wait_channels({daq_name}, CLIENT_TIMEOUT_S) for c in served]
        rss0 = _rss_b(proc.pid)
        refused = 0
        for _ in range(ATTEMPTS):  # held open on this side until every attempt is made
            s, was_refused = _attempt(port)
            flood.append(s)
            refused += was_refused
        rss1 = _rss_b(proc.pid)
        assert refused == ATTEMPTS, processes.log("live_view")
        assert rss1 - rss0 < RSS_GROWTH_BOUND_B, (rss0, rss1)

        # a served client still gets its data
        node = rclpy.create_node("live_view_conn_pub", context=ctx)
        pub = node.create_publisher(DaqSample, daq_name, qos_for(DAQ))
        served[0].subscribe(1, channels[0][daq_name]["id"])
        _wait(lambda: pub.get_subscription_count() == 1, 30.0, "the served client's subscription")
        got = []
        t_end = time.monotonic() + PUB_S
        k = 0
        while time.monotonic() < t_end:
            msg = DaqSample()
            msg.header.stamp.sec = k
            pub.publish(msg)
            k += 1
            got += served[0].collect(1.0 / PUB_RATE_HZ)
        got += served[0].collect(0.5)
        assert got, processes.log("live_view")
        stamps = [deserialize_message(m.payload, DaqSample).header.stamp.sec for m in got]
        assert stamps == sorted(stamps) and set(stamps) <= set(range(k))  # what was published, in order

        # a closed connection frees its slot: a new client is served
        served.pop().close()
        replacement: list[object] = []

        def reconnected() -> bool:
            with contextlib.suppress(ConnectionError):
                c = fx.FoxgloveClient("127.0.0.1", port, timeout_s=CLIENT_TIMEOUT_S)
                served.append(c)
                replacement.append(c.wait_channels({daq_name}, CLIENT_TIMEOUT_S))
            return bool(replacement)

        _wait(reconnected, 30.0, "a slot to be freed")
    finally:
        for s in flood:
            s.close()
        for c in served:
            c.close()
        rclpy.shutdown(context=ctx)
    processes.stop(proc)
    elapsed_s = time.monotonic() - t0
    log = processes.log("live_view")
    m = re.search(r"connections: (\d+) relayed, (\d+) refused beyond max_clients, (\d+) closed without", log)
    assert m, log
    relayed, refused_total, _ = (int(g) for g in m.groups())
    assert relayed == MAX_CLIENTS + 1  # the replacement; the flood never reached the server
    assert refused_total >= ATTEMPTS  # plus any reconnection attempt made before the slot was freed
    # a summary at most once per refusal_log_period_s (10 s), not a line per refusal
    assert len(re.findall(r"refused \d+ connection\(s\)", log)) <= 1 + elapsed_s / 10.0, log
