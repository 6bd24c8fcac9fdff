"""Graph monitor: log sensor samples and what the controllers publish, with
receive wall times, for fault tests and latency benchmarks.

    python -m baja_sim.sim_nodes.monitor OUT.jsonl DEADLINE_S

One JSON object per line: {"topic", "recv", "stamp", ...fields}, flushed per
line so a test can read it while the graph runs. ``recv`` is time.time() at
the callback; latency through the controllers is ``recv(current) - recv(sample)`` for the
same stamp (``sample``: a sensors/daq message; ``suspension``: the per-sensor topic), two
hops plus the controllers' work.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray

from baja_control.graph.topics import DAMPER_CURRENT, DAQ, DIAGNOSTICS, FORCE_DEMAND, SUSPENSION, SYSTEM_STATUS
from baja_control.nodes.executor import LeanExecutor
from baja_control.nodes.qos import qos_for
from baja_msgs.msg import ControllerStatus, DamperCurrentCommand, DamperForceDemand, DaqSample, SuspensionSensors


def read_log(path: str) -> list[dict]:
    """The rows written so far (a line still being written is skipped)."""
    return LogTail(path).rows()


class LogTail:
    """Incremental reader of a growing monitor log.

    A test polls the log while the graph runs; parsing only the new complete
    lines keeps the poller from loading the machine it measures (re-reading
    the whole file every 50 ms grows to a full core after a minute).
    """

    def __init__(self, path: str) -> None:
        self.path = path
        self._offset = 0
        self._rows: list[dict] = []

    def rows(self) -> list[dict]:
        """Every complete row so far, oldest first (the list is shared: do not modify)."""
        try:
            with open(self.path, "rb") as f:
                f.seek(self._offset)
                chunk = f.read()
        except FileNotFoundError:
            return self._rows
        end = chunk.rfind(b"\n") + 1  # a line still being written waits for the next call
        for line in chunk[:end].splitlines():
            try:
                self._rows.append(json.loads(line))
            except json.JSONDecodeError:
                pass
        self._offset += end
        return self._rows


def main() -> int:
    out_path, deadline_s = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("graph_monitor")
    out = open(out_path, "w", encoding="utf-8")

    def write(topic: str, stamp: Any, **fields: Any) -> None:
        row = {"topic": topic, "recv": time.time(), "stamp": stamp.sec + stamp.nanosec * 1e-9, **fields}
        out.write(json.dumps(row) + "\n")
        out.flush()

    # Message classes are untyped (generated code): the callbacks take Any.
    def on_current(m: Any) -> None:
        write("current", m.header.stamp, current=np.asarray(m.current_a).tolist(), state=int(m.failsafe_state))

    def on_demand(m: Any) -> None:
        write("demand", m.header.stamp, force=[float(x) if np.isfinite(x) else None for x in m.mr_axial_force_n])

    def on_status(m: Any) -> None:
        write("system_status", m.header.stamp, rejected=int(m.rejected_samples), cycles=int(m.cycles))

    def on_diagnostics(m: Any) -> None:
        for s in m.status:
            level = int.from_bytes(s.level, "little") if isinstance(s.level, bytes) else int(s.level)
            write(
                "diagnostics",
                m.header.stamp,
                level=level,
                message=s.message,
                values={kv.key: kv.value for kv in s.values},
            )

    def on_stamped(topic: str) -> Callable[[Any], None]:
        return lambda m: write(topic, m.header.stamp)

    node.create_subscription(DamperCurrentCommand, DAMPER_CURRENT.name, on_current, qos_for(DAMPER_CURRENT))
    node.create_subscription(SuspensionSensors, SUSPENSION.name, on_stamped("suspension"), qos_for(SUSPENSION))
    node.create_subscription(DaqSample, DAQ.name, on_stamped("sample"), qos_for(DAQ))
    node.create_subscription(DamperForceDemand, FORCE_DEMAND.name, on_demand, qos_for(FORCE_DEMAND))
    node.create_subscription(ControllerStatus, SYSTEM_STATUS.name, on_status, qos_for(SYSTEM_STATUS))
    node.create_subscription(DiagnosticArray, DIAGNOSTICS.name, on_diagnostics, qos_for(DIAGNOSTICS))
    end = time.monotonic() + deadline_s
    executor = LeanExecutor(node.context)  # the monitor must load the machine it measures as little as it can
    executor.add_node(node)
    try:
        while time.monotonic() < end and node.context.ok():
            executor.spin_once(0.05)
    except KeyboardInterrupt:
        pass
    finally:
        out.close()
        executor.destroy()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
