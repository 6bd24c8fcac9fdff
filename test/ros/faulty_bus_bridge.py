"""Child process: the daq_bridge node, a logger sending cycles on its virtual channel and a
listener, in one process; the bridge's CAN interface goes down for a while (ENETDOWN once
on receive, nothing heard while down), then comes up again.

    python faulty_bus_bridge.py OUT.json --ros-args -p bus.channel:=... -p graph.bus_retry_period_s:=0.2

Writes, as JSON: the fault's start and end (monotonic [s]), every daq_bridge status of
/diagnostics (monotonic time, level, message, values) and the monotonic times of the samples
received on sensors/daq.
"""

from __future__ import annotations

import errno
import json
import sys
import time
from pathlib import Path

import can

SECONDS = 3.0
FAULT_AT_S, FAULT_S = 1.0, 0.6  # after the first cycle sent


class Interface:
    def __init__(self) -> None:
        self.down_from: float | None = None
        self.told = False  # the kernel reports ENETDOWN once, to the sockets open as it goes down

    def down(self) -> bool:
        return self.down_from is not None and self.down_from <= time.monotonic() < self.down_from + FAULT_S


class DownableBus:
    def __init__(self, inner: can.BusABC, iface: Interface) -> None:
        self.inner, self.iface = inner, iface

    def recv(self, timeout=None):
        if self.iface.down():
            if not self.iface.told:
                self.iface.told = True
                raise can.CanOperationError("Failed to receive: Network is down", errno.ENETDOWN)
            time.sleep(timeout or 0.0)
            self.inner.recv(timeout=0.0)  # what is sent while down never arrives
            return None
        return self.inner.recv(timeout=timeout)

    def send(self, msg, timeout=None):
        self.inner.send(msg, timeout=timeout)

    def shutdown(self) -> None:
        self.inner.shutdown()


def main(out: str, ros_args: list[str]) -> int:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from baja_control.nodes import params_bridge
    from baja_control.nodes.daq_bridge import DaqBridgeNode
    from baja_msgs.msg import DaqSample

    iface = Interface()

    class FaultyBridge(DaqBridgeNode):
        def _opener(self):
            plain = super()._opener()
            return lambda: DownableBus(plain(), iface)

    params_bridge._INIT_ARGS = ros_args
    rclpy.init(args=ros_args)
    bridge = FaultyBridge()
    listen = Node("probe_listener")
    got: dict[str, list] = {"samples": [], "diagnostics": []}
    listen.create_subscription(DaqSample, "sensors/daq", lambda m: got["samples"].append(time.monotonic()), 100)

    def on_diag(m: DiagnosticArray) -> None:
        for s in m.status:
            if "daq_bridge" in s.name:
                level = s.level[0] if isinstance(s.level, bytes) else int(s.level)
                got["diagnostics"].append((time.monotonic(), level, s.message, {v.key: v.value for v in s.values}))

    listen.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 100)
    ex = SingleThreadedExecutor()
    ex.add_node(bridge)
    ex.add_node(listen)
    sender = can.Bus(interface="virtual", channel=bridge.params.bus.channel, receive_own_messages=False)
    dbc = bridge.decoder.dbc
    g = 9.80665
    values = {
        "damper_pot_m": [0.01, 0.0, 0.0, 0.0],
        "rack_pot_m": 0.0,
        "body_accel_mps2": [0.0, 0.0, g] * 3,
        "wheel_accel_mps2": [g] * 4,
        "gyro_radps": [0.0, 0.0, 0.0],
        "imu_euler_rad": [0.0, 0.0, 0.0],
        "imu_rate_radps": [0.0] * 3,
        "imu_accel_mps2": [0.0, 0.0, g],
        "vbox_speed_mps": 5.0,
        "cvt_secondary_speed_radps": float("nan"),
    }

    def spin(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.01)

    spin(1.0)  # discovery
    t0 = time.monotonic()
    iface.down_from = t0 + FAULT_AT_S
    k = 0
    while time.monotonic() < t0 + SECONDS:
        spin(t0 + 0.01 * k - time.monotonic())
        for fid, data in dbc.encode_cycle(values, 5_000_000 + 10_000 * k, k % 16):
            sender.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
        k += 1
    spin(0.5)
    got["fault"] = [iface.down_from, iface.down_from + FAULT_S]
    Path(out).write_text(json.dumps(got))
    sender.shutdown()
    bridge.close()
    ex.shutdown()
    bridge.destroy_node()
    listen.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1], sys.argv[2:]))
