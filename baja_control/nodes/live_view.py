"""live_view node: the graph's topics, live, to Foxglove over its WebSocket protocol (foxglove-sdk).

A thin adapter over :mod:`baja_control.live`: one Foxglove channel per topic of
:func:`~baja_control.live.channels.channel_specs` (schema: the ROS 2 ``.msg`` definition,
messages: the CDR bytes as received), served by ``foxglove.start_server`` on an ephemeral
127.0.0.1 port behind a TCP front (:class:`~baja_control.live.relay.TcpFront`) on
``host:port`` (127.0.0.1:8765 by default; any other address logs a warning that the view is
reachable from the network), which takes at most ``max_clients`` connections at once and
closes the others at accept. Nothing is deserialised in Python.

Cost: a topic is subscribed (``raw=True``, best effort, the history depth of its kind) only
while at least one Foxglove client subscribes to its channel, so with no client the node
takes no message at all. The server's thread reports (un)subscriptions; they are applied in
the executor's thread (a guard condition wakes it). While subscribed, the executor is woken
at most once per period of the fastest channel (``wake_interval_s``, as the recorder is) and
takes everything that arrived; each channel's :class:`~baja_control.live.throttle.Throttle`
drops what exceeds its rate (by the middleware's reception time); the rest goes to the
server, which drops a slow client's oldest messages beyond ``message_backlog``. Nothing is
queued in Python.
"""

from __future__ import annotations

import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any, cast

from foxglove.websocket import ServerListener
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.guard_condition import GuardCondition
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.waitable import NumberOfEntities, Waitable

from baja_control.errors import ConfigError
from baja_control.live.admission import Admission
from baja_control.live.channels import MESSAGE_ENCODING, SCHEMA_ENCODING, ChannelSpec, channel_specs, wake_interval_s
from baja_control.live.gate import GateCounters
from baja_control.live.host import is_loopback_host, network_warning
from baja_control.live.params import LiveViewParams
from baja_control.live.relay import TcpFront
from baja_control.live.throttle import Throttle
from baja_control.nodes.msg_types import ros_class
from baja_control.nodes.params_bridge import ParamsNode, run_node

#: foxglove-sdk's server listens here, on an ephemeral port; clients reach it through the
#: TCP front (:mod:`baja_control.live.relay`) on ``host:port``.
UPSTREAM_HOST = "127.0.0.1"


class _Wakeup(Waitable):
    """A guard condition another thread triggers; ``on_ready`` then runs in the executor's thread."""

    def __init__(self, node: Any, on_ready: Callable[[], None]) -> None:
        # rclpy's Waitable.__init__ is unannotated; untyped_calls_exclude does not match a super() call
        super().__init__(node.default_callback_group)  # type: ignore[no-untyped-call]
        self._gc = GuardCondition(None, None, context=node.context)
        self._on_ready = on_ready

    def trigger(self) -> None:
        self._gc.trigger()

    def add_to_wait_set(self, wait_set: Any) -> None:
        wait_set.add_guard_condition(self._gc.handle)

    def is_ready(self, wait_set: Any) -> bool:
        return bool(self._gc.handle.pointer in wait_set.get_ready_entities("guard_condition"))

    def take_data(self) -> bool:
        return True

    async def execute(self, taken_data: Any) -> None:
        self._on_ready()

    def get_num_entities(self) -> NumberOfEntities:
        return NumberOfEntities(num_gcs=1)

    def destroy(self) -> None:
        self._gc.destroy()


class _Listener(ServerListener):
    """foxglove-sdk's server listener: (un)subscriptions, reported from the server's thread; the
    admitted ones (:class:`~baja_control.live.admission.Admission`, the caps per client) are
    queued for the executor, the others only counted."""

    def __init__(self, requests: deque[tuple[int, int]], wake: Callable[[], None], admission: Admission) -> None:
        self._requests = requests
        self._wake = wake
        self._admission = admission
        self._lock = threading.Lock()

    def on_subscribe(self, client: Any, channel: Any) -> None:
        with self._lock:
            admitted = self._admission.subscribe(int(client.id), int(channel.id), time.monotonic())
        if admitted:
            self._requests.append((int(channel.id), +1))
            self._wake()

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        with self._lock:
            admitted = self._admission.unsubscribe(int(client.id), int(channel.id))
        if admitted:
            self._requests.append((int(channel.id), -1))
            self._wake()


def _qos(spec: ChannelSpec) -> QoSProfile:
    """Best effort (never holds up a publisher), volatile, the newest ``history_depth`` messages."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=spec.history_depth,
        reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE,
    )


class LiveView(ParamsNode[LiveViewParams]):
    def __init__(self) -> None:
        import foxglove

        super().__init__("live_view", LiveViewParams)
        p = self.params
        self.specs = channel_specs(self.get_namespace(), p.max_rate_hz, p.topic_rates, p.include_clock)
        #: run_nodes wakes this node at most this often [s] (one pass takes every topic's newest).
        self.wake_interval_s = wake_interval_s(self.specs)
        self._ctx = foxglove.Context()
        self._channels = [
            foxglove.Channel(
                s.topic,
                schema=foxglove.Schema(name=s.msgtype, encoding=SCHEMA_ENCODING, data=s.schema),
                message_encoding=MESSAGE_ENCODING,
                context=self._ctx,
            )
            for s in self.specs
        ]
        self._index = {ch.id(): i for i, ch in enumerate(self._channels)}
        self._client_counts = [0] * len(self.specs)  # subscribed Foxglove clients per channel (executor thread)
        self._subs: list[Any] = [None] * len(self.specs)
        self.forwarded = [0] * len(self.specs)
        self.dropped = [0] * len(self.specs)
        self._requests: deque[tuple[int, int]] = deque()
        self.admission = Admission(p.max_clients, p.max_subscriptions_per_client, p.control_rate_hz, p.control_burst)
        self._wakeup = _Wakeup(self, self._apply_requests)
        self.add_waitable(self._wakeup)
        loopback = is_loopback_host(p.host, "host")
        try:
            self._server: Any = foxglove.start_server(
                name=f"baja {self.get_fully_qualified_name()}",
                host=UPSTREAM_HOST,
                port=0,
                context=self._ctx,
                server_listener=_Listener(self._requests, self._wakeup.trigger, self.admission),
                message_backlog_size=p.message_backlog,
            )
        except RuntimeError as exc:
            raise ConfigError(
                f"live view cannot start its server on {UPSTREAM_HOST}: {str(exc).removeprefix('FoxgloveError: ')}"
            ) from None
        log = self.get_logger()
        try:
            self._front: TcpFront | None = TcpFront(
                p.host,
                p.port,
                int(self._server.port),
                max_connections=p.max_clients,
                buffer_bytes=p.connection_buffer_bytes,
                handshake_timeout_s=p.handshake_timeout_s,
                report_period_s=p.refusal_log_period_s,
                debug=log.debug,
                warn=log.warning,
            )
        except ConfigError as exc:
            self._server.stop()
            raise ConfigError(f"live view {exc} (parameters 'host', 'port')") from None
        self._front.start()
        self.port = self._front.port
        if not loopback:
            log.warning(network_warning(p.host, self.port))
        log.info(
            f"live view on ws://{p.host}:{self.port}: {len(self.specs)} channels, "
            f"at most {p.max_rate_hz:g} Hz each unless set in topic_rates"
        )

    # -- executor thread ------------------------------------------------------------------------
    def _apply_requests(self) -> None:
        """Subscribe a topic when its channel gains its first client, unsubscribe at its last;
        the requests queued since the last pass are netted first, so a subscribe and its
        unsubscribe in one pass create and destroy nothing."""
        before = list(self._client_counts)
        while self._requests:
            cid, delta = self._requests.popleft()
            i = self._index.get(cid)
            if i is not None:
                self._client_counts[i] = max(0, self._client_counts[i] + delta)
        for i, (was, now) in enumerate(zip(before, self._client_counts)):
            if was == 0 and now > 0:
                self._subscribe(i)
            elif was > 0 and now == 0:
                self._unsubscribe(i)

    def _subscribe(self, i: int) -> None:
        spec = self.specs[i]
        self._subs[i] = self.create_subscription(
            ros_class(spec.msgtype),
            spec.topic,
            cast(Any, self._callback(i)),
            _qos(spec),
            raw=True,
            # no QoS event handlers: a best-effort, volatile reader matches every publisher, and
            # each handler would cost the executor a Python call per wake-up
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
        )
        self.get_logger().debug(f"client subscribed: {spec.topic}")  # client churn: DEBUG, no log flood

    def _unsubscribe(self, i: int) -> None:
        sub, self._subs[i] = self._subs[i], None
        if sub is not None:
            self.destroy_subscription(sub)
            self.get_logger().debug(f"no client left: {self.specs[i].topic} unsubscribed")

    def _callback(self, i: int) -> Callable[[bytes, dict[str, Any]], None]:
        admit = Throttle(self.specs[i].max_rate_hz).admit
        log = self._channels[i].base.log
        forwarded, dropped = self.forwarded, self.dropped
        time_ns = time.time_ns

        def forward(data: bytes, info: dict[str, Any]) -> None:
            t = info["received_timestamp"] or time_ns()  # the middleware's reception time (system clock)
            if admit(t):
                log(data, t)
                forwarded[i] += 1
            else:
                dropped[i] += 1

        return forward

    def close(self) -> None:
        server, self._server = getattr(self, "_server", None), None
        if server is None:
            return
        front, self._front = self._front, None
        if front is not None:
            front.stop()  # first: no client reaches the server while it stops
        server.stop()
        for i, sub in enumerate(self._subs):
            if sub is not None:
                self.destroy_subscription(sub)
                self._subs[i] = None
        self.remove_waitable(self._wakeup)
        self._wakeup.destroy()
        r = self.admission.refused
        g = front.gate.counters if front is not None else GateCounters()
        self.get_logger().info(
            f"live view closed: {sum(self.forwarded)} messages forwarded, "
            f"{sum(self.dropped)} dropped by the rate caps; connections: {g.accepted} relayed, "
            f"{g.refused} refused beyond max_clients, {g.timed_out} closed without a handshake; "
            f"client requests refused: {r.clients} beyond max_clients, {r.subscriptions} beyond "
            f"max_subscriptions_per_client, {r.rate} beyond control_rate_hz"
        )

    def destroy_node(self) -> None:
        self.close()
        super().destroy_node()  # type: ignore[no-untyped-call]  # rclpy's Node.destroy_node: unannotated, via super()


def main(args: list[str] | None = None) -> int:
    return run_node(LiveView, args)


if __name__ == "__main__":
    sys.exit(main())
