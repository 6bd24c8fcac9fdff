"""The damper controller's watchdog through a step of the system clock, in this process with
the node's clock reading injected: after the last demand the clock jumps back an hour, and
the fail-safe still comes once the demand is stale_timeout_s old on the steady clock (on the
node's clock alone the demand would look fresh for an hour, and the deadline timer, on that
clock, would not fire). Bounded in time; everything made here is destroyed here."""

from __future__ import annotations

import time

import numpy as np
import pytest

#: How long after the timeout the fail-safe may come [s]: the deadline timer's wake-up, the
#: step and the delivery to the listener on a loaded 2-core machine (each process gets a small
#: share of a core there), and still far below the hour the clock stepped back, the delay the
#: watchdog would show on the node's clock alone.
WAIT_S = 10.0


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_a_clock_step_back_does_not_hold_off_the_failsafe() -> None:
    import rclpy
    from rclpy.lifecycle import TransitionCallbackReturn

    from baja_control.graph.topics import DAMPER_CURRENT
    from baja_control.nodes.damper_controller import STALE, DamperControllerNode
    from baja_control.nodes.executor import LeanExecutor
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import DamperCurrentCommand, DamperForceDemand

    rclpy.init(args=["--ros-args", "-p", "watchdog.stale_timeout_s:=0.1"])
    got: list[tuple[float, int]] = []
    try:
        node = DamperControllerNode(subscribe_demand=False)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        listener = rclpy.create_node("clock_step_listener")
        listener.create_subscription(
            DamperCurrentCommand,
            DAMPER_CURRENT.name,
            lambda m: got.append((time.monotonic(), int(m.failsafe_state))),
            qos_for(DAMPER_CURRENT),
        )
        ex = LeanExecutor(node.context)
        ex.add_node(node)
        ex.add_node(listener)
        deadline = time.monotonic() + 30
        while node._pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            ex.spin_once(0.05)
        timeout_s = node._timeout_s
        real = node._now_s
        demand = DamperForceDemand()
        demand.mr_axial_force_n = np.full(4, 100.0)
        demand.damper_velocity_mps = np.full(4, 0.1)
        # the watchdog counts the demand's age from its stamp, so the steady clock is read just
        # before the stamp is taken (on_demand itself may take longer than the timeout on a
        # loaded machine, so the time it returns is no reference)
        t_stamp = time.monotonic()
        demand.header.stamp = node.get_clock().now().to_msg()
        node.on_demand(demand)
        node._now_s = lambda: real() - 3600.0  # the system clock stepped back an hour
        end = time.monotonic() + timeout_s + WAIT_S
        while time.monotonic() < end and not any(state == STALE for _, state in got):
            ex.spin_once(0.02)
        ex.destroy()
        listener.destroy_node()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    stale = [t for t, state in got if state == STALE]
    assert got and got[0][1] != STALE  # the demand itself was answered nominally
    assert stale, got
    # the fail-safe once the demand is stale_timeout_s old on the steady clock, not before
    # (5 ms: the system and steady clocks are read one after the other), and not an hour later:
    # within WAIT_S of it, the loaded machine's scheduling
    assert timeout_s <= stale[0] - t_stamp + 0.005 and stale[0] - t_stamp < timeout_s + WAIT_S
