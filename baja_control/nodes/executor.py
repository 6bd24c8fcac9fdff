"""A lean single-threaded executor for the car's nodes.

rclpy's ``SingleThreadedExecutor`` rebuilds its wait set in Python for every callback it
runs (an ExitStack over every handle, generators, a Task and a coroutine per message): about
120-300 us of CPU per message on the vehicle computer, more than the control law itself.
This executor keeps one ``rcl`` wait set, refills it with the same handles (cheap C calls),
waits once, and then runs EVERY ready entity of that wait: all queued messages of each
ready subscription, the ready timers, service requests and waitables (QoS events).
Services (the parameter services, a lifecycle node's ``~/change_state``, ``~/get_state``,
...) are handles in the same wait set: a request wakes it like a message, and an idle
service costs one ``add_service`` call per wait, no wake-up. A subscription with the
attribute ``polled = True`` is left out of the wait set: its node takes from it when it
needs to (no wake-up per message). Measured
on the development machine: 30-50 us per message; ``bench/bench_recorder.py --executor both``
measures a node's CPU per message on this executor and on rclpy's in the same run.

Scope: plain (non-async) callbacks of subscriptions, timers and services, and rclpy
waitables (QoS event handlers); nodes with service *clients* or action servers are not
supported (``ExecutorError``; use rclpy's executors for those). Callback groups are
ignored: everything runs in this one thread, in order. It ends when the context shuts
down (SIGINT/SIGTERM, ``rclpy.shutdown``) or :meth:`shutdown` is called.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rclpy.exceptions import InvalidHandle
from rclpy.guard_condition import GuardCondition
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerGuardCondition
from rclpy.subscription import Subscription

from baja_control.errors import BajaError


class ExecutorError(BajaError):
    """A node the lean executor cannot serve."""


class LeanExecutor:
    """Runs the callbacks of one or more nodes in the calling thread (see the module doc)."""

    def __init__(self, context: Any = None) -> None:
        from rclpy.utilities import get_default_context

        self._context = context or get_default_context()
        self._nodes: list[Node] = []
        self._wake = GuardCondition(callback=None, callback_group=None, context=self._context)
        self._sigint = SignalHandlerGuardCondition(self._context)
        self._context.on_shutdown(self._on_context_shutdown)
        self._stopped = False
        # Set when an entity is added or removed (rclpy calls wake() then): the wait set is
        # rebuilt before the next wait, not checked on every wake-up.
        self._dirty = True
        self._wait_set: Any = None
        self._entities: dict[str, list[Any]] = {}
        self._by_pointer: dict[str, dict[int, Any]] = {}
        #: Callbacks run so far, per kind (diagnostics, tests).
        self.counts = {"subscription": 0, "timer": 0, "service": 0, "waitable": 0}

    @property
    def context(self) -> Any:
        return self._context

    @property
    def stopped(self) -> bool:
        """True once :meth:`shutdown` was called."""
        return self._stopped

    def add_node(self, node: Node) -> None:
        if list(node.clients):
            raise ExecutorError(
                f"node '{node.get_name()}' has service clients; the lean executor serves "
                "subscriptions, timers, services and QoS events only"
            )
        if node not in self._nodes:
            self._nodes.append(node)
            # rclpy only calls wake() on it
            node.executor = self  # type: ignore[assignment]
            self._dirty = True

    def _on_context_shutdown(self) -> None:
        try:
            self._wake.trigger()
        except InvalidHandle:  # this executor was destroyed before the context
            pass

    def wake(self) -> None:
        """Called by rclpy when a node gains or loses an entity (and on a signal)."""
        self._dirty = True
        try:
            self._wake.trigger()
        except InvalidHandle:
            pass

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        self._stopped = True
        try:
            self._wake.trigger()
        except InvalidHandle:
            pass
        return True

    def destroy(self) -> None:
        for gc in (self._wake, self._sigint):
            try:
                gc.destroy()
            except (InvalidHandle, ValueError):
                pass

    # --- the loop -------------------------------------------------------------------------
    def spin(self) -> None:
        while not self._stopped and self._context.ok():
            self.spin_once(-1.0)

    def spin_once(self, timeout_sec: float = -1.0) -> int:
        """Wait up to ``timeout_sec`` (negative: until something is ready); run everything
        that is ready. Returns the number of callbacks run."""
        if self._dirty:
            self._rebuild()
        ws = self._wait_set
        ent = self._entities
        ws.clear_entities()
        for sub in ent["subscription"]:
            ws.add_subscription(sub.handle)
        for srv in ent["service"]:
            ws.add_service(srv.handle)
        for tmr in ent["timer"]:
            ws.add_timer(tmr.handle)
        ws.add_guard_condition(self._wake.handle)
        ws.add_guard_condition(self._sigint.handle)
        for wt in ent["waitable"]:
            wt.add_to_wait_set(ws)
        ws.wait(-1 if timeout_sec is None or timeout_sec < 0 else int(timeout_sec * 1e9))
        if self._stopped or not self._context.ok():
            return 0
        return self._dispatch(ws)

    def _dispatch(self, ws: Any) -> int:
        ran = 0
        timers = ws.get_ready_entities("timer")
        if timers:
            by = self._by_pointer["timer"]
            for ptr in timers:
                tmr = by.get(ptr)
                if tmr is not None and tmr.handle.is_timer_ready():
                    tmr.handle.call_timer()
                    tmr.callback()
                    ran += 1
            self.counts["timer"] += ran
        subs = ws.get_ready_entities("subscription")
        if subs:
            by = self._by_pointer["subscription"]
            n = 0
            for ptr in subs:
                sub = by.get(ptr)
                if sub is None:
                    continue
                take, cb, cls, raw = sub.handle.take_message, sub.callback, sub.msg_type, sub.raw
                with_info = sub._callback_type is not Subscription.CallbackType.MessageOnly
                while True:  # every queued message: one wait serves a burst
                    got = take(cls, raw)
                    if got is None:
                        break
                    if with_info:
                        cb(*got)
                    else:
                        cb(got[0])
                    n += 1
            self.counts["subscription"] += n
            ran += n
        srvs = ws.get_ready_entities("service")
        if srvs:
            by = self._by_pointer["service"]
            for ptr in srvs:
                srv = by.get(ptr)
                if srv is None:
                    continue
                request, header = srv.handle.service_take_request(srv.srv_type.Request)
                if header is None:
                    continue
                srv.send_response(srv.callback(request, srv.srv_type.Response()), header)
                self.counts["service"] += 1
                ran += 1
        for wt in self._entities["waitable"]:
            if wt.is_ready(ws):
                _run(wt.execute(wt.take_data()))
                self.counts["waitable"] += 1
                ran += 1
        return ran

    def _rebuild(self) -> None:
        self._dirty = False  # first: an entity added while this runs marks it dirty again
        ent: dict[str, list[Any]] = {"subscription": [], "timer": [], "service": [], "waitable": []}
        for node in self._nodes:
            if list(node.clients):
                raise ExecutorError(f"node '{node.get_name()}' has service clients; not supported here")
            # A subscription marked ``polled`` is read by its node when it needs it (the damper
            # controller's damper/feedback): it never wakes the wait, and neither do its QoS
            # event handlers (left in the wait set, an unread subscription's events keep the
            # wait returning at once: a busy loop at 100 % CPU).
            polled = [s for s in node.subscriptions if getattr(s, "polled", False)]
            # (rclpy annotates Subscription.event_handlers as one handler; it is a list)
            quiet = {id(h) for s in polled for h in getattr(s, "event_handlers", ())}
            ent["subscription"] += [s for s in node.subscriptions if not getattr(s, "polled", False)]
            ent["timer"] += list(node.timers)
            ent["service"] += list(node.services)
            ent["waitable"] += [w for w in node.waitables if id(w) not in quiet]
        n_events = 0
        n_subs, n_gcs, n_tmrs, n_srvs = len(ent["subscription"]), 2, len(ent["timer"]), len(ent["service"])
        for wt in ent["waitable"]:
            counts = wt.get_num_entities()
            n_subs += counts.num_subscriptions
            n_gcs += counts.num_guard_conditions
            n_tmrs += counts.num_timers
            n_srvs += counts.num_services
            n_events += counts.num_events
        self._wait_set = _rclpy.WaitSet(n_subs, n_gcs, n_tmrs, 0, n_srvs, n_events, self._context.handle)
        self._entities = ent
        self._by_pointer = {
            kind: {e.handle.pointer: e for e in items} for kind, items in ent.items() if kind != "waitable"
        }


def _run(coro: Any) -> None:
    """Drive a coroutine that never awaits a pending future (rclpy's waitable execute)."""
    try:
        coro.send(None)
    except StopIteration:
        return
    coro.close()


def spin_nodes(nodes: list[Node], stop: Callable[[], bool] = lambda: False) -> LeanExecutor:
    """Spin ``nodes`` on one lean executor until the context shuts down or ``stop()``."""
    ex = LeanExecutor(nodes[0].context)
    for node in nodes:
        ex.add_node(node)
    try:
        while not stop() and ex.context.ok() and not ex.stopped:
            ex.spin_once(0.1)
    finally:
        ex.destroy()
    return ex
