"""The daq_bridge node as a process: logger frames on python-can's in-process virtual bus
(sent by this file run as a probe, in the node's process, since the virtual bus links only
the buses of one process) -> the per-sensor topics with the logger's stamps, bad frames
counted on /diagnostics, ERROR when the frames stop; and a DBC that does not match ends the
node with one line and exit code 2 (no traceback). Bounded in time, processes stopped by PID.

Run as a probe: ``python test_daq_bridge.py OUT.json --ros-args -p bus.channel:=...``.
"""

from __future__ import annotations

import json
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve()
CYCLES = 30
START_US = 5_000_000
STROKE_FL = 0.01234  # m
RACK = -0.00321  # m
VBOX = 7.5  # m/s


def _values(k: int) -> dict[str, object]:
    g = 9.80665
    return {
        "damper_pot_m": [STROKE_FL + 1e-4 * k, 0.0, 0.0, 0.0],
        "rack_pot_m": RACK,
        "body_accel_mps2": [0.0, 0.0, g] * 3,
        "wheel_accel_mps2": [g] * 4,
        "gyro_radps": [0.0, 0.0, 0.1],
        "imu_euler_rad": [0.0, 0.0, 0.5],
        "imu_rate_radps": [0.0] * 3,
        "imu_accel_mps2": [0.0, 0.0, g],
        "vbox_speed_mps": VBOX,
        "cvt_secondary_speed_radps": float("nan"),
    }


def probe(out: str, ros_args: list[str]) -> int:
    """The bridge node, a sender on its virtual channel and a listener, in one process."""
    import can
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from sensor_msgs.msg import Imu, JointState

    from baja_control.nodes import params_bridge
    from baja_control.nodes.daq_bridge import DaqBridgeNode
    from baja_msgs.msg import SuspensionSensors

    params_bridge._INIT_ARGS = ros_args
    rclpy.init(args=ros_args)
    bridge = DaqBridgeNode()
    listen = Node("probe_listener")
    got: dict[str, list] = {"suspension": [], "imu": [], "extra": [], "diagnostics": []}
    listen.create_subscription(
        SuspensionSensors,
        "sensors/suspension",
        lambda m: got["suspension"].append(
            (m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, list(m.damper_stroke_m), m.steering_rack_m)
        ),
        100,
    )
    listen.create_subscription(
        Imu, "imu/data", lambda m: got["imu"].append(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec), 100
    )
    listen.create_subscription(
        JointState, "sensors/extra", lambda m: got["extra"].append(dict(zip(m.name, m.position))), 100
    )
    listen.create_subscription(
        DiagnosticArray,
        "/diagnostics",
        lambda m: got["diagnostics"].append(
            [
                (
                    s.level[0] if isinstance(s.level, bytes) else int(s.level),
                    s.message,
                    {v.key: v.value for v in s.values},
                )
                for s in m.status
                if "daq_bridge" in s.name
            ]
        ),
        100,
    )
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    ex.add_node(listen)
    sender = can.Bus(interface="virtual", channel=bridge.params.bus.channel, receive_own_messages=False)
    dbc = bridge.decoder.dbc

    def spin(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.01)

    spin(1.0)  # discovery
    sent = []
    t0 = time.monotonic()
    for k in range(CYCLES):
        spin(t0 + 0.01 * k - time.monotonic())  # paced as a logger: cycle k at t0 + k periods
        frames = dbc.encode_cycle(_values(k), START_US + 10_000 * k, k)
        if k == 10:  # bad frames in the middle: unknown id, bad checksum, short
            sender.send(can.Message(arbitration_id=0x123, data=bytes(8), is_extended_id=False))
            fid, data = frames[2]
            sender.send(can.Message(arbitration_id=fid, data=bytes([data[0] ^ 1]) + data[1:], is_extended_id=False))
            sender.send(can.Message(arbitration_id=fid, data=data[:5], is_extended_id=False))
        t_send = time.time_ns()
        for fid, data in frames:
            sender.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
        sent.append(t_send)
    spin(1.0)  # the frames stopped: stale
    Path(out).write_text(json.dumps({"got": got, "sent_ns": sent}))
    sender.shutdown()
    bridge.close()
    ex.shutdown()
    bridge.destroy_node()
    listen.destroy_node()
    rclpy.try_shutdown()
    return 0


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_frames_become_per_sensor_topics_with_the_logger_stamps_and_bad_frames_are_counted(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    out = tmp_path / "probe.json"
    proc = processes.python(
        "probe",
        [
            str(HERE),
            str(out),
            "--ros-args",
            "-p",
            "bus.interface:=virtual",
            "-p",
            f"bus.channel:=daq-{uuid.uuid4().hex[:8]}",
            "-p",
            "graph.output:=per_sensor",
            "-p",
            "graph.status_rate_hz:=20.0",
        ],
    )
    assert proc.wait(timeout=90) == 0, processes.log("probe")
    log = processes.log("probe")
    r = json.loads(out.read_text())
    susp = r["got"]["suspension"]
    assert len(susp) == CYCLES, log
    stamps = np.array([s[0] for s in susp])
    # the logger's 10 ms steps: the offset may grow at the drift rate only (10 us per cycle) and
    # shrink when a faster delivery is seen (the scheduling jitter of this process)
    steps = np.diff(stamps)
    assert np.all(steps <= 10_010_000) and np.all(steps >= 5_000_000), steps
    assert np.median(steps) >= 9_990_000, steps
    assert np.all(stamps <= np.array(r["sent_ns"]) + 50_000_000)  # on this clock, near the sending
    assert r["got"]["imu"] == [int(s) for s in stamps]  # one stamp per sample on every topic
    for k, (_stamp, stroke, rack) in enumerate(susp):
        assert stroke[0] == pytest.approx(STROKE_FL + 1e-4 * k, abs=0.5e-5)
        assert rack == pytest.approx(RACK, abs=0.5e-5)
    assert r["got"]["extra"][0] == pytest.approx({"vbox_speed": VBOX})  # the CVT is NOT_MEASURED: left out
    diags = [d[0] for d in r["got"]["diagnostics"] if d]
    assert diags, log
    counters = diags[-1][2]
    assert (counters["unknown_frames"], counters["bad_checksum_frames"], counters["malformed_frames"]) == (
        "1",
        "1",
        "1",
    )
    assert counters["samples"] == str(CYCLES)
    assert diags[-1][0] == 2 and "stale" in diags[-1][1]  # ERROR once the frames stopped
    assert any(d[0] == 1 and "bad frames" in d[1] for d in diags)  # WARN when the bad frames came
    for text in ("not a logger message", "checksum 0x", "5 bytes; expected 8", "no complete logger sample"):
        assert sum(text in ln for ln in log.splitlines()) == 1, (text, log)  # one line per kind


@pytest.mark.ros
@pytest.mark.timeout(60)
def test_a_dbc_that_does_not_match_is_one_line_and_exit_2(processes: ProcessGroup, tmp_path: Path) -> None:
    from baja_control.params.paths import resolve_config

    text = Path(resolve_config("can/daq_logger.dbc")).read_text().replace("DG_Rate_Yaw", "DG_Rate_Z")
    bad = tmp_path / "logger.dbc"
    bad.write_text(text)
    proc = processes.python(
        "bridge",
        ["-m", "baja_control.nodes.daq_bridge", "--ros-args", "-p", "bus.interface:=virtual", "-p", f"dbc_file:={bad}"],
    )
    assert proc.wait(timeout=40) == 2, processes.log("bridge")
    log = processes.log("bridge")
    assert "Traceback" not in log
    lines = [ln for ln in log.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and str(bad) in lines[0] and "'DaqGyro' lacks signals ['DG_Rate_Yaw']" in lines[0], log


if __name__ == "__main__":
    split = sys.argv.index("--ros-args") if "--ros-args" in sys.argv else len(sys.argv)
    raise SystemExit(probe(sys.argv[1], [sys.argv[0], *sys.argv[split:]]))


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_an_interface_that_goes_down_is_reported_reopened_and_cleared_once_frames_flow(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    out = tmp_path / "fault.json"
    channel = f"ros-{uuid.uuid4().hex[:8]}"
    retry_s = 0.2
    args = [
        str(HERE.parent / "faulty_bus_bridge.py"),
        str(out),
        "--ros-args",
        "-p",
        f"bus.channel:={channel}",
        "-p",
        "bus.interface:=virtual",
    ]
    p = processes.python("bridge", [*args, "-p", f"graph.bus_retry_period_s:={retry_s}"])
    assert p.wait(timeout=90) == 0, processes.log("bridge")
    r = json.loads(out.read_text())
    start, end = r["fault"]
    diags = r["diagnostics"]
    down = [d for d in diags if start <= d[0] and "interface down" in d[2]]
    assert down and all(d[1] == 2 for d in down), diags[-5:]  # ERROR naming the cause
    # up again, and the logger still sending (it stops 2 s after the fault began: stale then)
    after = [d for d in diags if end + retry_s + 0.3 < d[0] < start + 2.0]
    assert after and after[-1][1] == 0 and after[-1][2] == "OK: logger samples arriving", after[-3:]
    values = after[-1][3]
    assert int(values["bus_down_events"]) == 1 and int(values["reopens"]) >= 1 and values["bus_error"] == ""
    # samples again after the reopen (the cycles of the last ~0.8 s, on a loaded machine at least half)
    later = [t for t in r["samples"] if t > end + retry_s]
    assert len(later) >= 0.5 * (start + 2.0 - end - retry_s) / 0.01, (len(later), end)
    assert "closed, reopening every 0.2 s" in processes.log("bridge")
