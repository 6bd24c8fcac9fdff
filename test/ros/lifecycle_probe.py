"""Child process for the lifecycle test: walk a managed node through its transitions over
its lifecycle services while feeding it, and record what it commands in each state.

    python lifecycle_probe.py OUT.json controller|driver PLAN DEADLINE_S

PLAN: a comma list of "step:seconds"; a step is a transition (configure, activate,
deactivate, cleanup, shutdown), "none" (only wait) or "hot" (controller: publish a
damper/feedback with hot coils for that long). ``controller``: publishes DamperForceDemand
on control/force_demand at 100 Hz and records control/damper_current; ``driver``:
publishes DamperCurrentCommand on control/damper_current at 100 Hz and records
damper/feedback. Writes, as JSON: each step (its monotonic start, the service's answer,
the state ``~/get_state`` reports after it) and every received message with its receive
time.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Any

import numpy as np
import rclpy
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.signals import SignalHandlerOptions

from baja_control.graph.topics import DAMPER_CURRENT, DAMPER_FEEDBACK, FORCE_DEMAND
from baja_control.nodes.qos import qos_for
from baja_msgs.msg import DamperCurrentCommand, DamperFeedback, DamperForceDemand

PERIOD_S = 0.01
#: The controller's demand (forces [N], damper velocities [m/s]; FR needs about 1.9 A).
FORCE_N = [0.0, 800.0, -1000.0, 0.0]
VELOCITY_MPS = [0.3, 0.1, -0.3, 0.1]
#: The driver's command [A].
COMMAND_A = [1.2, 0.4, 2.0, 0.0]
#: The hot coils of the "hot" step: measured resistance [ohm] (RL not valid), supply [V].
HOT_OHM = [7.5, 7.5, 7.5, 5.0]
HOT_VALID = [True, True, False, True]
HOT_SUPPLY_V = 12.0
IDS = {
    "configure": Transition.TRANSITION_CONFIGURE,
    "activate": Transition.TRANSITION_ACTIVATE,
    "deactivate": Transition.TRANSITION_DEACTIVATE,
    "cleanup": Transition.TRANSITION_CLEANUP,
    "shutdown": Transition.TRANSITION_ACTIVE_SHUTDOWN,
}


def main() -> int:
    out, mode, plan_text, deadline_s = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    plan = [(step, float(seconds)) for step, seconds in (item.split(":") for item in plan_text.split(","))]
    rclpy.init(args=["probe"], signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("lifecycle_probe")
    target = "damper_controller" if mode == "controller" else "damper_driver"
    change = node.create_client(ChangeState, f"/{target}/change_state")
    get = node.create_client(GetState, f"/{target}/get_state")
    rows: list[dict[str, Any]] = []
    if mode == "controller":
        pub = node.create_publisher(DamperForceDemand, FORCE_DEMAND.name, qos_for(FORCE_DEMAND))
        out_msg: Any = DamperForceDemand()
        out_msg.mr_axial_force_n = np.array(FORCE_N)
        out_msg.damper_velocity_mps = np.array(VELOCITY_MPS)

        def on_command(m: DamperCurrentCommand) -> None:
            rows.append(
                {
                    "t": time.monotonic(),
                    "state": int(m.failsafe_state),
                    "current": np.asarray(m.current_a).tolist(),
                    "limit": np.asarray(m.current_limit_a).tolist(),
                }
            )

        node.create_subscription(DamperCurrentCommand, DAMPER_CURRENT.name, on_command, qos_for(DAMPER_CURRENT))
    else:
        pub = node.create_publisher(DamperCurrentCommand, DAMPER_CURRENT.name, qos_for(DAMPER_CURRENT))
        out_msg = DamperCurrentCommand()
        out_msg.current_a = np.array(COMMAND_A)

        def on_feedback(m: DamperFeedback) -> None:
            rows.append(
                {
                    "t": time.monotonic(),
                    "state": int(m.state),
                    "reason": m.reason,
                    "commanded": np.asarray(m.commanded_current_a).tolist(),
                    "measured": np.asarray(m.measured_current_a).tolist(),
                }
            )

        node.create_subscription(DamperFeedback, DAMPER_FEEDBACK.name, on_feedback, qos_for(DAMPER_FEEDBACK))
    hot_pub = node.create_publisher(DamperFeedback, DAMPER_FEEDBACK.name, qos_for(DAMPER_FEEDBACK))
    hot = DamperFeedback()
    hot.coil_resistance_ohm = np.array(HOT_OHM)
    hot.resistance_valid = HOT_VALID
    hot.supply_voltage_v = HOT_SUPPLY_V

    def call(client: Any, request: Any) -> Any:
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=20.0)
        return future.result()

    ready = change.wait_for_service(timeout_sec=deadline_s) and get.wait_for_service(timeout_sec=10.0)
    steps: list[dict[str, Any]] = []
    if ready:
        t_next = time.monotonic()
        for step, seconds in plan:
            t_step = time.monotonic()
            success = None
            if step in IDS:
                req = ChangeState.Request()
                req.transition.id = IDS[step]
                reply = call(change, req)
                success = None if reply is None else bool(reply.success)
            state = call(get, GetState.Request())
            steps.append(
                {
                    "step": step,
                    "t": t_step,
                    "success": success,
                    "state": None if state is None else state.current_state.label,
                }
            )
            t_end = time.monotonic() + seconds
            while (now := time.monotonic()) < t_end:
                if now >= t_next:
                    out_msg.header.stamp = node.get_clock().now().to_msg()
                    pub.publish(out_msg)
                    if step == "hot" and int(now / PERIOD_S) % 5 == 0:  # 20 Hz feedback
                        hot.header.stamp = out_msg.header.stamp
                        hot_pub.publish(hot)
                    t_next = max(t_next + PERIOD_S, now)
                rclpy.spin_once(node, timeout_sec=max(min(t_next - time.monotonic(), 0.01), 0.0))
            steps[-1]["t_end"] = time.monotonic()
    with open(out, "w", encoding="utf-8") as fh:
        json.dump({"ready": ready, "steps": steps, "rows": rows}, fh)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0 if ready else 3


if __name__ == "__main__":
    raise SystemExit(main())
