"""A probe on the car graph's command path, for tests and the soak bench: every
``control/damper_current`` (the damper controller's fail-safe state) and every
``damper/feedback`` (the damper driver's state), with the probe's monotonic receive time.

    python -m baja_sim.testing.command_probe --out PROBE.jsonl [--ros-args -r __ns:=/car1]

One JSON object per line: ``{"t": s, "k": "cmd", "fs": failsafe_state}`` and
``{"t": s, "k": "fb", "st": driver state}`` (times on the machine's monotonic clock, the clock
of the rig's record); from ``/diagnostics``, each status whose level or message changed,
``{"t": s, "k": "diag", "n": name, "l": level, "m": message}``, and each status's memory
values (``memory_*``, ``gc_frozen``) when they first appear or change,
``{"t": s, "k": "mem", "n": name, "v": {key: value}}``. A board frame carrying 0 A says
nothing on its own (the controllers command 0 A on every corner in much of a drive): these
states say which frames were the fail-safe. Written every 0.5 s; SIGINT/SIGTERM: the rest is written, exit 0.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from typing import Any


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions
    from rclpy.utilities import remove_ros_args

    from baja_control.drivers.topics import DAMPER_FEEDBACK
    from baja_control.graph.topics import DAMPER_CURRENT, DIAGNOSTICS
    from baja_msgs.msg import DamperCurrentCommand, DamperFeedback

    raw = list(sys.argv if argv is None else argv)
    ap = argparse.ArgumentParser(prog="command_probe", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    args = ap.parse_args(remove_ros_args(raw)[1:])
    rclpy.init(args=raw, signal_handler_options=SignalHandlerOptions.NO)
    stop = {"now": False}
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.__setitem__("now", True))
    node = rclpy.create_node("command_probe")
    rows: list[str] = []
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)  # matches any publisher

    def on_cmd(msg: Any) -> None:
        rows.append(json.dumps({"t": time.monotonic(), "k": "cmd", "fs": int(msg.failsafe_state)}))

    def on_fb(msg: Any) -> None:
        rows.append(json.dumps({"t": time.monotonic(), "k": "fb", "st": int(msg.state)}))

    seen: dict[str, tuple[int, str]] = {}
    memory: dict[str, dict[str, str]] = {}

    def on_diag(msg: Any) -> None:
        now = time.monotonic()
        for st in msg.status:
            level = int.from_bytes(st.level, "little") if isinstance(st.level, bytes) else int(st.level)
            if seen.get(st.name) != (level, st.message):
                seen[st.name] = (level, st.message)
                rows.append(json.dumps({"t": now, "k": "diag", "n": st.name, "l": level, "m": st.message[:200]}))
            mem = {kv.key: kv.value for kv in st.values if kv.key.startswith("memory_") or kv.key == "gc_frozen"}
            if mem and memory.get(st.name) != mem:
                memory[st.name] = mem
                rows.append(json.dumps({"t": now, "k": "mem", "n": st.name, "v": mem}))

    node.create_subscription(DamperCurrentCommand, DAMPER_CURRENT.name, on_cmd, qos)
    node.create_subscription(DiagnosticArray, DIAGNOSTICS.name, on_diag, qos)
    node.create_subscription(DamperFeedback, DAMPER_FEEDBACK.name, on_fb, qos)
    with open(args.out, "a", encoding="utf-8") as fh:
        last = time.monotonic()
        try:
            while not stop["now"] and rclpy.ok():
                rclpy.spin_once(node, timeout_sec=0.1)
                if time.monotonic() - last >= 0.5:
                    fh.write("".join(r + "\n" for r in rows))
                    fh.flush()
                    rows.clear()
                    last = time.monotonic()
        finally:
            fh.write("".join(r + "\n" for r in rows))
            node.destroy_node()
            rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
