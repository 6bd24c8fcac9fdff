"""Child process for the damper driver's ROS test: command, then stop, then command again.

    python damper_driver_probe.py OUT.json PLAN DEADLINE_S

PLAN is a comma list of "currents:seconds" phases, currents as "a/b/c/d" [A] or "none"
(publish nothing); e.g. "1.2/0.4/2.0/0:1.0,none:0.5,0.5/0.5/0.5/0.5:0.6". Before the first
phase it waits (until DEADLINE_S) for the driver's feedback and for the command topic to be
matched. Commands are published at 100 Hz. Writes, as JSON: the phases' start times, and
every damper/feedback and damper_driver /diagnostics message with its monotonic receive time.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.signals import SignalHandlerOptions

from baja_control.drivers.topics import DAMPER_FEEDBACK
from baja_control.graph.topics import DAMPER_CURRENT, DIAGNOSTICS
from baja_control.nodes.qos import qos_for
from baja_msgs.msg import DamperCurrentCommand, DamperFeedback

PERIOD_S = 0.01


def main() -> int:
    out, plan_text, deadline_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
    plan = []
    for item in plan_text.split(","):
        currents, seconds = item.split(":")
        plan.append((None if currents == "none" else [float(x) for x in currents.split("/")], float(seconds)))
    rclpy.init(args=["probe"], signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("damper_driver_probe")
    feedback: list[dict] = []
    diagnostics: list[dict] = []

    def on_feedback(m: DamperFeedback) -> None:
        feedback.append(
            {
                "t": time.monotonic(),
                "state": int(m.state),
                "reason": m.reason,
                "measured": np.asarray(m.measured_current_a).tolist(),
                "commanded": np.asarray(m.commanded_current_a).tolist(),
                "resistance": np.asarray(m.coil_resistance_ohm).tolist(),
                "temperature": np.asarray(m.coil_temperature_c).tolist(),
                "supply": m.supply_voltage_v,
                "frames_sent": int(m.frames_sent),
                "bad": int(m.bad_checksum_frames + m.repeated_counter_frames + m.malformed_frames),
            }
        )

    def on_diag(m: DiagnosticArray) -> None:
        for s in m.status:
            if s.name.startswith("damper_driver"):
                diagnostics.append(
                    {
                        "t": time.monotonic(),
                        "level": int.from_bytes(s.level, "little") if isinstance(s.level, bytes) else int(s.level),
                        "message": s.message,
                    }
                )

    pub = node.create_publisher(DamperCurrentCommand, DAMPER_CURRENT.name, qos_for(DAMPER_CURRENT))
    node.create_subscription(DamperFeedback, DAMPER_FEEDBACK.name, on_feedback, qos_for(DAMPER_FEEDBACK))
    node.create_subscription(DiagnosticArray, DIAGNOSTICS.name, on_diag, qos_for(DIAGNOSTICS))
    end = time.monotonic() + deadline_s
    while time.monotonic() < end and not (feedback and pub.get_subscription_count() > 0):
        rclpy.spin_once(node, timeout_sec=0.05)
    ready = bool(feedback) and pub.get_subscription_count() > 0
    phases = []
    msg = DamperCurrentCommand()
    if ready:
        t_next = time.monotonic()
        for currents, seconds in plan:
            t_phase = time.monotonic()
            phases.append({"t": t_phase, "currents": currents, "seconds": seconds, "published": []})
            while (now := time.monotonic()) < t_phase + seconds:
                if currents is not None and now >= t_next:
                    msg.header.stamp = node.get_clock().now().to_msg()
                    msg.current_a = np.asarray(currents, dtype=float)
                    pub.publish(msg)
                    phases[-1]["published"].append(now)
                    t_next += PERIOD_S
                    if t_next < now:
                        t_next = now + PERIOD_S
                rclpy.spin_once(node, timeout_sec=max(min(t_next - time.monotonic(), 0.01), 0.0))
            t_next = time.monotonic()
    with open(out, "w") as f:
        json.dump({"ready": ready, "phases": phases, "feedback": feedback, "diagnostics": diagnostics}, f)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0 if ready else 3


if __name__ == "__main__":
    raise SystemExit(main())
