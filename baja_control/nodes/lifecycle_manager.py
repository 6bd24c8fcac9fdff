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

A service's first answer can be lost: ``wait_for_service`` sees the request topic matched,
while the reply may go out before the node's reply writer has matched this process's reader
(seen on a loaded machine: a ``get_state`` answer never came, and the bring-up sat out the
whole 60 s timeout). So every request waits at most :data:`ATTEMPT_S` for its answer and is
then sent again, up to ``--timeout`` in all; a ``change_state`` that got no answer is not
resent blindly: the node's state decides (the goal reached: done; the transition's start
state: sent again, a configure that failed fails again and answers; anything else: asked
again).

``--supervise``: after the bring-up it stays, as the car graph's supervisor
(:mod:`baja_control.graph.car_graph`): every ``--poll-period`` it asks each node for its
state; a node found ``unconfigured`` (its process respawned, or it went through its error
state) is configured and activated again, and each re-activation is reported (one line on
stdout, the count on ``/diagnostics``, ``lifecycle_supervisor``). A node that cannot be
brought up again, or is ``finalized``, ends the supervisor with exit code 1 (it is required:
the graph ends, and the unit restarts it). A node left ``inactive`` on purpose (tuning:
deactivate, set, activate) is left alone; a node whose process is down is reported and
waited for. SIGINT/SIGTERM: exit 0.
"""

from __future__ import annotations

import argparse
import signal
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
#: Transition name -> the state label it starts from (a change_state whose answer was lost
#: is sent again only while the node is still there).
START_STATE: dict[str, str] = {
    "configure": "unconfigured",
    "activate": "inactive",
    "deactivate": "active",
    "cleanup": "inactive",
    "shutdown": "active",
}
#: Log levels (rcl_interfaces/Log) that can carry a failed transition's reason.
ERROR_LEVEL = 40
#: How long one request waits for its answer before it is sent again [s] (assumption: a
#: lifecycle service answers within milliseconds on an idle machine; a node busy in a long
#: configure answers later, and the repeated requests simply queue behind it).
ATTEMPT_S = 1.0


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="lifecycle_manager", description=__doc__.splitlines()[0])
    ap.add_argument("nodes", nargs="+", help="managed nodes, in order")
    ap.add_argument(
        "--transitions", default="configure,activate", help="comma-separated, in order: " + ", ".join(TRANSITIONS)
    )
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds to wait for each service [s]")
    ap.add_argument("--supervise", action="store_true", help="stay: re-activate a node found unconfigured")
    ap.add_argument("--poll-period", type=float, default=0.25, help="--supervise: state poll period [s]")
    args = ap.parse_args(argv)
    if not 0.01 <= args.poll_period <= 10.0:
        ap.error(f"--poll-period: {args.poll_period}; expected 0.01..10 s")
    if not 0.1 <= args.timeout <= 3600.0:
        ap.error(f"--timeout: {args.timeout}; expected 0.1..3600 s")
    for t in args.transitions.split(","):
        if t not in TRANSITIONS:
            ap.error(f"--transitions: {t!r}; expected some of {list(TRANSITIONS)}")
    return args


class _Answered:
    """A change_state answer inferred from the node's state (its own answer was lost)."""

    def __init__(self, success: bool) -> None:
        self.success = success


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
        self._get_clients: dict[str, Any] = {}

    def _on_log(self, msg: Any) -> None:
        if msg.level >= ERROR_LEVEL:
            self.errors[msg.name] = msg.msg.splitlines()[0] if msg.msg else ""

    def _call_once(self, client: Any, request: Any, timeout_s: float) -> Any:
        """The answer to one request within ``timeout_s``, or None (the request withdrawn)."""
        future = client.call_async(request)
        self.rclpy.spin_until_future_complete(self.node, future, timeout_sec=max(timeout_s, 0.0))
        if future.done():
            return future.result()
        client.remove_pending_request(future)
        return None

    def _call(self, client: Any, request: Any, deadline: float) -> Any:
        """The answer to an idempotent request, sent again every ATTEMPT_S until ``deadline``
        (time.monotonic()); None if none came."""
        while True:
            left = deadline - time.monotonic()
            answer = self._call_once(client, request, min(ATTEMPT_S, left))
            if answer is not None or left <= ATTEMPT_S:
                return answer

    def _change(self, change: Any, get: Any, request: Any, transition: str, deadline: float) -> Any:
        """The answer to a change_state request; a lost answer is settled by the node's state
        (see the module doc). None if nothing settled it before ``deadline``."""
        from lifecycle_msgs.srv import GetState

        goal = TRANSITIONS[transition][1]
        while True:
            answer = self._call_once(change, request, min(ATTEMPT_S, deadline - time.monotonic()))
            if answer is not None:
                return answer
            while True:
                state = self._call(get, GetState.Request(), deadline)
                if state is None:
                    return None
                label = state.current_state.label
                if label == goal:
                    return _Answered(success=True)
                if label == START_STATE.get(transition) or time.monotonic() >= deadline:
                    break
                # a transition state (the node busy in it) or another state: ask again shortly
                self.rclpy.spin_once(self.node, timeout_sec=0.1)
            if time.monotonic() >= deadline:
                return None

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
            deadline = time.monotonic() + self.timeout_s
            state = self._call(get, GetState.Request(), deadline)
            if state is not None and state.current_state.label == goal:
                continue
            req = ChangeState.Request()
            req.transition.id = getattr(Transition, attr)
            if t == "shutdown" and state is not None and state.current_state.label != "active":
                req.transition.id = getattr(Transition, f"TRANSITION_{state.current_state.label.upper()}_SHUTDOWN")
            resp = self._change(change, get, req, t, deadline)
            if resp is None:
                return f"{fqn}: {t} got no answer within {self.timeout_s:.0f} s"
            if not resp.success:
                # the node logs why before it answers; /rosout may still be on its way
                wait_until = time.monotonic() + 2.0
                logger = fqn.strip("/").replace("/", ".")
                while logger not in self.errors and time.monotonic() < wait_until:
                    self.rclpy.spin_once(self.node, timeout_sec=0.1)
                reason = self.errors.get(logger, "see the node's log")
                # the node's own line may already say "<transition> failed: "
                reason = reason.removeprefix(f"{t} failed: ")
                return f"{fqn}: {t} failed: {reason}"
            print(f"lifecycle_manager: {fqn} {goal}", flush=True)
        return None

    def state(self, name: str, timeout_s: float) -> str | None:
        """The node's state label now; None if its service does not answer within ``timeout_s``."""
        from lifecycle_msgs.srv import GetState

        fqn = self.fqn(name)
        client = self._get_clients.get(fqn)
        if client is None:
            client = self._get_clients[fqn] = self.node.create_client(GetState, f"{fqn}/get_state")
        if not client.service_is_ready():
            return None
        future = client.call_async(GetState.Request())
        self.rclpy.spin_until_future_complete(self.node, future, timeout_sec=timeout_s)
        if not future.done() or future.result() is None:
            client.remove_pending_request(future)
            return None
        return str(future.result().current_state.label)

    def close(self) -> None:
        self.node.destroy_node()


class Supervisor:
    """``--supervise``: re-activates managed nodes found unconfigured (see the module doc)."""

    def __init__(self, manager: Manager, nodes: list[str], transitions: list[str], poll_period_s: float) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        self.manager = manager
        self.nodes = nodes
        self.transitions = transitions
        self.poll_period_s = poll_period_s
        self.reactivations = dict.fromkeys(nodes, 0)
        self.states: dict[str, str | None] = dict.fromkeys(nodes, "active")
        self.stop = False
        self._pub = manager.node.create_publisher(DiagnosticArray, "/diagnostics", 10)

    def poll(self) -> str | None:
        """One pass over the nodes; None, or the reason the graph cannot go on."""
        for name in self.nodes:
            fqn = self.manager.fqn(name)
            label = self.manager.state(name, max(self.poll_period_s, 1.0))
            before = self.states[name]
            self.states[name] = label
            if label is None:
                if before is not None:
                    print(f"lifecycle_manager: {fqn} not answering (its process is down?)", flush=True)
                continue
            if label == "finalized":
                return f"{fqn} is finalized (it cannot be activated again)"
            if label == "unconfigured":
                problem = self.manager.bring(name, self.transitions)
                if problem is not None:
                    return problem
                self.reactivations[name] += 1
                self.states[name] = "active"
                print(
                    f"lifecycle_manager: {fqn} re-activated (found unconfigured: respawned or back from its "
                    f"error state); re-activations {self.reactivations[name]}",
                    flush=True,
                )
        self._publish()
        return None

    def _publish(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        from baja_control.nodes import realtime

        arr = DiagnosticArray()
        arr.header.stamp = self.manager.node.get_clock().now().to_msg()
        for name in self.nodes:
            st = DiagnosticStatus()
            st.name = f"lifecycle_supervisor: {self.manager.fqn(name)}"
            st.hardware_id = "lifecycle_supervisor"
            label = self.states[name]
            st.level = DiagnosticStatus.OK if label == "active" else DiagnosticStatus.WARN
            if label is None:
                st.level = DiagnosticStatus.ERROR
            st.message = label or "not answering"
            values = {"reactivations": str(self.reactivations[name]), **realtime.diagnostic_values()}
            st.values = [KeyValue(key=k, value=v) for k, v in values.items()]
            arr.status.append(st)
        self._pub.publish(arr)

    def run(self) -> int:
        next_poll = time.monotonic()
        while not self.stop and self.manager.node.context.ok():
            now = time.monotonic()
            if now >= next_poll:
                problem = self.poll()
                if problem is not None:
                    print(f"error: {problem}", file=sys.stderr, flush=True)
                    return 1
                next_poll = max(next_poll + self.poll_period_s, time.monotonic())
                continue
            # callbacks (the /rosout reasons) in between; spin_once returns at the first one,
            # so wait out the rest of the period instead of polling at every message
            self.manager.rclpy.spin_once(self.manager.node, timeout_sec=next_poll - now)
        return 0


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.utilities import remove_ros_args

    raw = list(sys.argv if argv is None else argv)
    args = parse(remove_ros_args(raw)[1:])
    if not args.supervise:
        rclpy.init(args=raw)
    else:  # a stop request ends the supervisor cleanly (exit 0), between two polls
        from rclpy.signals import SignalHandlerOptions

        rclpy.init(args=raw, signal_handler_options=SignalHandlerOptions.NO)
    manager = Manager(args.timeout)
    transitions = args.transitions.split(",")
    supervisor = Supervisor(manager, args.nodes, transitions, args.poll_period) if args.supervise else None
    if supervisor is not None:
        from baja_control.nodes import realtime

        try:  # a car-graph process like the others: mlockall and gc.freeze when the graph asks
            realtime.apply(name="lifecycle_supervisor")
        except realtime.MemoryLockError as exc:
            print(f"error: {exc}", file=sys.stderr, flush=True)
            manager.close()
            rclpy.try_shutdown()
            return 2

        def on_signal(signum: int, frame: object) -> None:
            supervisor.stop = True

        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, on_signal)
    try:
        for name in args.nodes:
            if supervisor is not None and supervisor.stop:
                return 0
            problem = manager.bring(name, transitions)
            if problem is not None:
                print(f"error: {problem}", file=sys.stderr, flush=True)
                return 1
        return supervisor.run() if supervisor is not None else 0
    except KeyboardInterrupt:
        return 130
    finally:
        manager.close()
        rclpy.try_shutdown()


if __name__ == "__main__":
    raise SystemExit(main())
