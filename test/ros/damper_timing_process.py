"""Child process for the damper controller's timer test.

    python damper_timing_process.py OUT.json --ros-args --params-file config/control.yaml ...

Builds the damper controller node (demands handed over in-process, as in the control
stack), spins it on the lean executor and feeds it 100 Hz demands for ``NOMINAL_S``, then
none for ``STALE_S``. Writes, as JSON: the executor's timer callbacks in each phase, every
published command (monotonic time [s], failsafe_state, currents [A]), when the last demand
was stamped, and how late the feeding loop woke at most (the machine's pauses in this run).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import rclpy
from rclpy.signals import SignalHandlerOptions

from baja_control.nodes.damper_controller import DamperControllerNode
from baja_control.nodes.executor import LeanExecutor
from baja_msgs.msg import DamperForceDemand

NOMINAL_S = 2.0
STALE_S = 1.0
PERIOD_S = 0.01


def spin_until(ex: LeanExecutor, t_end: float) -> None:
    while (rest := t_end - time.monotonic()) > 0:
        ex.spin_once(rest)


def main() -> int:
    out = sys.argv[1]
    rclpy.init(args=sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    node = DamperControllerNode(subscribe_demand=False)
    # a managed node: configure (parameters, inverse, publishers) and activate, as the
    # lifecycle manager does over the services
    node.trigger_configure()
    node.trigger_activate()
    sent: list[tuple[float, int, list[float]]] = []
    publish = node._pub.publish

    def recording_publish(msg) -> None:
        sent.append((time.monotonic(), int(msg.failsafe_state), np.asarray(msg.current_a).tolist()))
        publish(msg)

    node._pub.publish = recording_publish
    ex = LeanExecutor(node.context)
    ex.add_node(node)
    try:
        msg = DamperForceDemand()
        msg.mr_axial_force_n = np.array([300.0, -200.0, 400.0, -100.0])
        msg.damper_velocity_mps = np.array([0.2, -0.1, 0.3, -0.2])
        spin_until(ex, time.monotonic() + 0.2)  # the start-up's own timer work is not counted
        t0 = time.monotonic()
        timers0 = ex.counts["timer"]
        late = 0.0  # the most the spin loop returned after its end time [s]: this run's pauses
        t_stamped = t0
        for k in range(int(NOMINAL_S / PERIOD_S)):
            t_stamped = time.monotonic()  # the demand's age starts at its stamp, taken next
            msg.header.stamp = node.get_clock().now().to_msg()
            node.on_demand(msg)
            spin_until(ex, t0 + (k + 1) * PERIOD_S)
            late = max(late, time.monotonic() - (t0 + (k + 1) * PERIOD_S))
        t_last = time.monotonic()
        timers1 = ex.counts["timer"]
        spin_until(ex, t_last + STALE_S)
        result = {
            "nominal_s": NOMINAL_S,
            "stale_s": STALE_S,
            "t_last_demand": t_last,
            "t_last_stamped": t_stamped,
            "max_wake_late_s": late,
            "status_rate_hz": node.params.graph.status_rate_hz,
            "timeout_s": node.core.params.watchdog.stale_timeout_s,
            "period_s": node.core.params.period_s,
            "timers_nominal": timers1 - timers0,
            "timers_stale": ex.counts["timer"] - timers1,
            "sent": sent,
        }
        with open(out, "w", encoding="utf-8") as fh:
            json.dump(result, fh)
        return 0
    finally:
        ex.destroy()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
