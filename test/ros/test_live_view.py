"""The live_view node as a process on 127.0.0.1 and an ephemeral port: a Foxglove WebSocket client
sees every channel of the mapping (ros2msg schemas, CDR), the node subscribes a topic only while a
client subscribes its channel, the CDR it forwards decodes to what was published, at most at each
channel's rate; bad parameters end it with one line."""

from __future__ import annotations

import importlib.util
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
NS = "/lv_test"
RATE_HZ = 100.0
SECONDS = 2.0
CURRENT_RATE_HZ = 10.0  # topic_rates override for control/damper_current (the default cap is 25 Hz)


def _client_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("foxglove_ws_client", HERE / "foxglove_ws_client.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)  # its dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


def _wait(cond: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


def _port(processes: ProcessGroup, proc: Any) -> int:
    found: list[int] = []

    def listening() -> bool:
        m = re.search(r"live view on ws://127\.0\.0\.1:(\d+)", processes.log("live_view"))
        if m:
            found.append(int(m.group(1)))
        assert proc.poll() is None, f"live_view exited: {processes.log('live_view')}"
        return bool(m)

    _wait(listening, 60.0, "the live view to listen")
    return found[0]


@pytest.mark.ros
@pytest.mark.timeout(150)
def test_a_client_gets_the_channels_and_the_published_cdr_at_the_capped_rate(processes: ProcessGroup) -> None:
    import rclpy
    from rclpy.serialization import deserialize_message

    from baja_control.graph.topics import DAMPER_CURRENT, DAQ, SUSPENSION, resolve
    from baja_control.live.channels import channel_specs
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import DamperCurrentCommand, DaqSample, SuspensionSensors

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
            "host:=127.0.0.1",
            "-p",
            "port:=0",
            "-p",
            f"topic_rates:=control/damper_current={CURRENT_RATE_HZ:g}",
        ],
    )
    port = _port(processes, proc)
    specs = {s.topic: s for s in channel_specs(NS, 25.0, f"control/damper_current={CURRENT_RATE_HZ:g}")}
    daq_name, cur_name, susp_name = resolve(DAQ, NS), resolve(DAMPER_CURRENT, NS), resolve(SUSPENSION, NS)

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    client = fx.FoxgloveClient("127.0.0.1", port, timeout_s=20.0)
    try:
        assert client.subprotocol in fx.SUBPROTOCOLS
        channels = client.wait_channels(set(specs), 20.0)
        # exactly the mapping's channels, each with its ros2msg schema and CDR encoding
        assert set(channels) == set(specs)
        for topic, ch in channels.items():
            assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"]) == ("cdr", "ros2msg", specs[topic].msgtype)
            assert ch["schema"] == specs[topic].schema.decode("utf-8")

        node = rclpy.create_node("live_view_test_pub", context=ctx)
        daq_pub = node.create_publisher(DaqSample, daq_name, qos_for(DAQ))
        cur_pub = node.create_publisher(DamperCurrentCommand, cur_name, qos_for(DAMPER_CURRENT))
        susp_pub = node.create_publisher(SuspensionSensors, susp_name, qos_for(SUSPENSION))
        time.sleep(1.0)  # discovery: a subscription the node had would be matched by now
        # no client on any channel: the node has no subscription at all (nothing to take, ~0 cost)
        assert daq_pub.get_subscription_count() == 0 and cur_pub.get_subscription_count() == 0

        client.subscribe(1, channels[daq_name]["id"])
        client.subscribe(2, channels[cur_name]["id"])
        _wait(
            lambda: daq_pub.get_subscription_count() == 1 and cur_pub.get_subscription_count() == 1,
            30.0,
            "the live view to subscribe the two topics its client subscribed",
        )
        assert susp_pub.get_subscription_count() == 0  # a channel nobody subscribed stays unsubscribed
        time.sleep(0.5)

        sent_daq: dict[int, DaqSample] = {}
        sent_cur: dict[int, DamperCurrentCommand] = {}
        t0 = time.monotonic()
        for k in range(int(SECONDS * RATE_HZ)):
            d = DaqSample()
            d.header.stamp.sec, d.header.stamp.nanosec = k, 1000 * k
            d.header.frame_id = "base_link"
            d.damper_stroke_m = [0.001 * k, -0.001 * k, 0.01, -0.01]
            d.body_accel_mps2 = [0.0, 0.0, 9.80665 + 0.01 * k, 0.1, 0.2, 9.7, 0.3, 0.4, 9.9]
            d.vbox_speed_mps = 0.5 * k
            c = DamperCurrentCommand()
            c.header.stamp = d.header.stamp
            c.current_a = [0.01 * (k % 200), 0.5, 1.0, 2.0]
            c.saturated_low = [k % 2 == 0, False, True, False]
            c.failsafe_state = k % 5
            daq_pub.publish(d)
            cur_pub.publish(c)
            sent_daq[k], sent_cur[k] = d, c
            time.sleep(max(0.0, t0 + (k + 1) / RATE_HZ - time.monotonic()))

        got: dict[int, list[Any]] = {1: [], 2: []}
        for m in client.collect(1.0):  # what was sent meanwhile was buffered in the socket
            got[m.subscription_id].append(m)

        # each forwarded payload decodes to exactly what was published (the stamp names the sample)
        for sub_id, cls, sent in ((1, DaqSample, sent_daq), (2, DamperCurrentCommand, sent_cur)):
            assert len(got[sub_id]) >= 3, (sub_id, len(got[sub_id]), processes.log("live_view"))
            for m in got[sub_id]:
                msg = deserialize_message(m.payload, cls)
                assert msg == sent[msg.header.stamp.sec], (sub_id, msg.header.stamp.sec)
        # no more than each channel's cap, measured on the log times the node sent (reception times)
        for sub_id, rate in ((1, 25.0), (2, CURRENT_RATE_HZ)):
            times = [m.log_time_ns for m in got[sub_id]]
            assert times == sorted(times)
            span_s = (times[-1] - times[0]) * 1e-9
            assert len(times) < span_s * rate + 2.5, (sub_id, len(times), span_s)
        # the 10 Hz channel really is capped below the 25 Hz one (both saw the same 2 s at 100 Hz)
        assert len(got[2]) < len(got[1])

        client.unsubscribe(1)
        _wait(lambda: daq_pub.get_subscription_count() == 0, 30.0, "the live view to drop the unsubscribed topic")
        assert cur_pub.get_subscription_count() == 1
        client.close()
        _wait(
            lambda: cur_pub.get_subscription_count() == 0, 30.0, "the live view to drop a disconnected client's topic"
        )
        node.destroy_node()
    finally:
        client.close()
        rclpy.shutdown(context=ctx)
    assert ProcessGroup.stop(proc) == 0, processes.log("live_view")
    assert re.search(r"live view closed: \d+ messages forwarded", processes.log("live_view"))


@pytest.mark.ros
@pytest.mark.timeout(90)
def test_bad_parameters_and_a_port_in_use_end_the_node_with_one_line(processes: ProcessGroup) -> None:
    import socket

    cases: list[tuple[list[str], str]] = [
        (["-p", "host:=my host", "-p", "port:=0"], "parameter 'host'"),
        (["-p", "port:=0", "-p", "topic_rates:=sensors/dac=5"], "names no live topic"),
    ]
    busy = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        cases.append((["-p", f"port:={busy.getsockname()[1]}"], "cannot listen on 127.0.0.1"))
        for i, (args, fragment) in enumerate(cases):
            name = f"live_view_bad{i}"
            proc = processes.python(name, ["-m", "baja_control.nodes.live_view", "--ros-args", *args])
            assert proc.wait(timeout=60) == 2, processes.log(name)
            log = processes.log(name)
            errors = [line for line in log.splitlines() if line.startswith("error:")]
            assert len(errors) == 1 and fragment in errors[0], log
            assert "Traceback" not in log, log
    finally:
        busy.close()
