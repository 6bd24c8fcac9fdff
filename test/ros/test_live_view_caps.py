"""The live view's caps per client hold against a loopback flood: subscribes beyond the
configured rate are refused and a connection beyond max_clients is closed at once (both counted
in the closing line), the client churn is not logged at INFO, and a flooded topic is not left
subscribed."""

from __future__ import annotations

import importlib.util
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
NS = "/lv_caps"
RATE_HZ, BURST, PAIRS = 5.0, 8, 2000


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


@pytest.mark.ros
@pytest.mark.timeout(150)
def test_the_caps_hold_under_a_subscribe_flood(processes: ProcessGroup) -> None:
    import rclpy

    from baja_control.graph.topics import DAQ, SUSPENSION, resolve
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import DaqSample, SuspensionSensors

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
            "max_clients:=1",
            "-p",
            f"control_rate_hz:={RATE_HZ:.1f}",
            "-p",
            f"control_burst:={BURST}",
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
    daq_name, susp_name = resolve(DAQ, NS), resolve(SUSPENSION, NS)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    a = fx.FoxgloveClient("127.0.0.1", found[0], timeout_s=20.0)
    try:
        ch_a = a.wait_channels({daq_name, susp_name}, 20.0)
        with pytest.raises(ConnectionError):  # the second client: beyond max_clients = 1, closed at once
            fx.FoxgloveClient("127.0.0.1", found[0], timeout_s=20.0)
        node = rclpy.create_node("live_view_caps_pub", context=ctx)
        daq_pub = node.create_publisher(DaqSample, daq_name, qos_for(DAQ))
        susp_pub = node.create_publisher(SuspensionSensors, susp_name, qos_for(SUSPENSION))

        t0 = time.monotonic()
        for k in range(PAIRS):  # client a floods subscribe/unsubscribe pairs on the suspension channel
            a.subscribe(k + 1, ch_a[susp_name]["id"])
            a.unsubscribe(k + 1)
        flood_s = time.monotonic() - t0
        time.sleep(2.0 / RATE_HZ)  # a token refills at RATE_HZ: client a may subscribe again
        a.subscribe(PAIRS + 1, ch_a[daq_name]["id"])  # and holds this subscription
        _wait(lambda: daq_pub.get_subscription_count() == 1, 30.0, "client a's subscription to be applied")
        time.sleep(1.0)  # discovery: a subscription left from the flood would be matched by now
        assert susp_pub.get_subscription_count() == 0, processes.log("live_view")
    finally:
        a.close()
        rclpy.shutdown(context=ctx)
    elapsed_s = time.monotonic() - t0
    processes.stop(proc)
    log = processes.log("live_view")
    m = re.search(
        r"client requests refused: (\d+) beyond max_clients, (\d+) beyond \S+, (\d+) beyond control_rate", log
    )
    assert m, log
    clients, _subs, rate = (int(g) for g in m.groups())
    # the token bucket admits at most BURST + RATE_HZ x (time since the flood began) subscribes of client a
    admitted_most = BURST + RATE_HZ * elapsed_s
    assert rate >= PAIRS - admitted_most, (rate, flood_s, elapsed_s)
    assert clients == 0  # the second client never reached the server: refused at its connection
    m = re.search(r"connections: (\d+) relayed, (\d+) refused beyond max_clients", log)
    assert m and (int(m.group(1)), int(m.group(2))) == (1, 1), log
    assert "client subscribed" not in log and len(log.splitlines()) < 20, log  # churn is DEBUG only
