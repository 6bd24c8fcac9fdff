"""lifecycle_manager: drive managed nodes through their transitions, then exit.

    python -m baja_control.nodes.lifecycle_manager damper_controller damper_driver \
        [--transitions configure,activate] [--timeout 30] [--ros-args -r __ns:=/car1]

For each node in the order given (names relative to this process's namespace, or absolute),
waits for its ``~/change_state`` service and requests each transition in turn (a node
already in the transition's goal state is left alone, so a restarted stack can be brought
up again). Exit 0 when every node reached its state. A transition that fails ends the
manager at once with exit code 1 and one line on stderr naming the node and the reason the
node logged (its last error on ``/rosout``, e.g. the parameter that failed validation); a
node that never offers the service within ``--timeout``: exit code 1 too. The launch files
and ``baja graph run`` run it after starting the nodes (the launch ends when it fails).
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

#: Transition name -> (lifecycle_msgs Transition id attribute, goal state label).
TRANSITIONS: dict[str, tuple[str, str]] = {
    "configure": ("TRANSITION_CONFIGURE", "inactive"),
    "activate": ("TRANSITION_ACTIVATE", "active"),
    "deactivate": ("TRANSITION_DEACTIVATE", "inactive"),
    "cleanup": ("TRANSITION_CLEANUP", "unconfigured"),
    "shutdown": ("TRANSITION_ACTIVE_SHUTDOWN", "finalized"),
}
#: Log levels (rcl_interfaces/Log) that can carry a failed transition's reason.
ERROR_LEVEL = 40


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="lifecycle_manager", description=__doc__.splitlines()[0])
    ap.add_argument("nodes", nargs="+", help="managed nodes, in order")
    ap.add_argument(
        "--transitions", default="configure,activate", help="comma-separated, in order: " + ", ".join(TRANSITIONS)
    )
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds to wait for each service [s]")
    args = ap.parse_args(argv)
    for t in args.transitions.split(","):
        if t not in TRANSITIONS:
            ap.error(f"--transitions: {t!r}; expected some of {list(TRANSITIONS)}")
    return args


class Manager:
    """One rclpy node calling the lifecycle services of the managed nodes."""

    def __init__(self, timeout_s: float) -> None:
        import rclpy
        from rcl_interfaces.msg import Log
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

        self.rclpy = rclpy
        self.timeout_s = timeout_s
        self.node = rclpy.create_node("lifecycle_manager")
        self.errors: dict[str, str] = {}  # logger name -> its newest error line
        qos = QoSProfile(
            depth=1000, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
        )
        self.node.create_subscription(Log, "/rosout", self._on_log, qos)

    def _on_log(self, msg: Any) -> None:
        if msg.level >= ERROR_LEVEL:
            self.errors[msg.name] = msg.msg.splitlines()[0] if msg.msg else ""

    def _call(self, client: Any, request: Any) -> Any:
        future = client.call_async(request)
        self.rclpy.spin_until_future_complete(self.node, future, timeout_sec=self.timeout_s)
        return future.result() if future.done() else None

    def fqn(self, name: str) -> str:
        if name.startswith("/"):
            return name
        ns = self.node.get_namespace().rstrip("/")
        return f"{ns}/{name}"

    def bring(self, name: str, transitions: list[str]) -> str | None:
        """Request ``transitions`` of node ``name``; None on success, else the reason."""
        from lifecycle_msgs.msg import Transition
        from lifecycle_msgs.srv import ChangeState, GetState

        fqn = self.fqn(name)
        change = self.node.create_client(ChangeState, f"{fqn}/change_state")
        get = self.node.create_client(GetState, f"{fqn}/get_state")
        if not change.wait_for_service(timeout_sec=self.timeout_s) or not get.wait_for_service(timeout_sec=5.0):
            return f"{fqn}: no lifecycle service {fqn}/change_state within {self.timeout_s:.0f} s (is it running?)"
        for t in transitions:
            attr, goal = TRANSITIONS[t]
            state = self._call(get, GetState.Request())
            if state is not None and state.current_state.label == goal:
                continue
            req = ChangeState.Request()
            req.transition.id = getattr(Transition, attr)
            if t == "shutdown" and state is not None and state.current_state.label != "active":
                req.transition.id = getattr(Transition, f"TRANSITION_{state.current_state.label.upper()}_SHUTDOWN")
            resp = self._call(change, req)
            if resp is None:
                return f"{fqn}: {t} got no answer within {self.timeout_s:.0f} s"
            if not resp.success:
                # the node logs why before it answers; /rosout may still be on its way
                deadline = time.monotonic() + 2.0
                logger = fqn.strip("/").replace("/", ".")
                while logger not in self.errors and time.monotonic() < deadline:
                    self.rclpy.spin_once(self.node, timeout_sec=0.1)
                reason = self.errors.get(logger, "see the node's log")
                return f"{fqn}: {t} failed: {reason}"
            print(f"lifecycle_manager: {fqn} {goal}", flush=True)
        return None

    def close(self) -> None:
        self.node.destroy_node()


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.utilities import remove_ros_args

    raw = list(sys.argv if argv is None else argv)
    args = parse(remove_ros_args(raw)[1:])
    rclpy.init(args=raw)
    manager = Manager(args.timeout)
    try:
        for name in args.nodes:
            problem = manager.bring(name, args.transitions.split(","))
            if problem is not None:
                print(f"error: {problem}", file=sys.stderr, flush=True)
                return 1
        return 0
    except KeyboardInterrupt:
        return 130
    finally:
        manager.close()
        rclpy.try_shutdown()


if __name__ == "__main__":
    raise SystemExit(main())
