"""recorder node: every graph topic -> a rosbag2 bag (MCAP), written from the serialized bytes.

Each topic of ``ALL_TOPICS`` (under the node's namespace) is subscribed with
``raw=True``: the callback appends ``(topic index, receive time [ns], CDR bytes,
publication sequence number)`` to a deque and returns; nothing is deserialised. The
receive time is the middleware's reception time on the system clock in real time, the
node's clock at the callback on sim time.
A writer thread takes the deque's contents every ``WRITER_PERIOD_S`` and hands
them to :class:`~baja_control.recording.mcap_bag.BagWriter`, which writes
chunks (CRCs on) when its buffer is big or old enough.

A topic's bag channel is registered when its first message arrives, with the
QoS profiles its publishers offer (``get_publishers_info_by_topic``), as
rosbag2 does, so ``ros2 bag play`` offers them again.

Each topic is subscribed with the reliability and durability its publishers offer
(:func:`baja_control.recording.qos_match.request_for`: best effort as soon as one
publisher offers best effort, so a standard driver publishing with
``qos_profile_sensor_data`` on ``imu/data`` is recorded). The publishers are looked at every
``GRAPH_CHECK_PERIOD_S`` (steady clock: the publisher counts, which are cheap; the offered
QoS only where a count changed, since querying every topic's each second delays the other
processes' control path); a topic whose request changes is subscribed again
(what the old subscription had queued is taken first). The durability changes only before
a topic's first message (a transient-local subscription afterwards would get the
publishers' history again: recorded twice).

Losses, per topic: what the middleware reports (``message_lost`` event
callback) and the gaps in the publication sequence numbers (topics with one
publisher); logged as an ERROR at close and written to ``recorder_report.yaml``
beside metadata.yaml (format and why two witnesses in
:mod:`baja_control.recording.report`). On SIGINT/SIGTERM ``close()`` drains the
queue, closes the bag (metadata.yaml last) and writes the report.
A write that fails (a full disk: ENOSPC; an I/O error) ends the recording, never silently:
one ERROR line naming the ``.mcap`` file and the errno, the same on ``/diagnostics`` (ERROR)
and in the report counters (``write_errors``, ``complete: false``, ``incomplete_reason``);
what was written stays an incomplete bag (no metadata.yaml; the chunks before the error read
back) and the process exits with code 1, so its supervisor (launch respawn, the runner)
starts it again.

Each start writes a bag of its own (:func:`baja_control.recording.parts.bag_for_this_start`):
``bag_path`` if it does not exist, else its next part ``<bag_path>.N`` when ``bag_path`` is a
recorder bag (a respawned recorder); anything else already there is refused.
Parameters: ``bag_path``, ``include_clock``, ``wake_interval_s``: in
real time the executor is woken at most this often and takes every message that arrived
meanwhile (each topic's history holds 100 messages), so the recorder pays one wake-up per
batch, not one per message (on sim time it takes each message as it comes).
"""

from __future__ import annotations

import sys
import threading
from collections import deque
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any, cast

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import EventHandler, SubscriptionEventCallbacks
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription

from baja_control.graph.node_params import RecorderParams
from baja_control.graph.topics import ALL_TOPICS, DIAGNOSTICS, Topic, resolve
from baja_control.nodes import realtime
from baja_control.nodes.diagnostics import diagnostic_array
from baja_control.nodes.msg_types import ros_class
from baja_control.nodes.params_bridge import ParamsNode, run_node
from baja_control.nodes.qos import qos_for
from baja_control.recording.mcap_bag import BagWriteError, BagWriter, write_error_text
from baja_control.recording.parts import bag_for_this_start
from baja_control.recording.qos_match import TRANSIENT_LOCAL, request_for
from baja_control.recording.report import (
    REPORT_NAME,
    RecorderAccount,
    TopicAccount,
    reserve_report,
    write_report,
)

WRITER_PERIOD_S = 0.1  # the writer thread takes the queue this often
EVENT_POLL_EVERY = 5  # ... and polls the QoS events every this many periods
BAG_BUFFER_BYTES = 1 << 20  # a chunk is written when this much is buffered ...
BAG_BUFFER_AGE_S = 0.5  # ... or when the oldest buffered message is this old (bounds a SIGKILL's loss)
GRAPH_CHECK_PERIOD_S = 1.0  # the publishers' offered QoS are looked at this often [s]


def _duration(d: Any) -> dict[str, int]:
    ns = int(d.nanoseconds)
    return {"sec": ns // 10**9, "nsec": ns % 10**9}


def offered_qos_dict(qos: Any) -> dict[str, Any]:
    """An rclpy QoSProfile as the rosbag2 version 9 mapping (lowercase policy names, sec/nsec durations)."""
    return {
        "history": qos.history.name.lower(),
        "depth": int(qos.depth),
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": _duration(qos.deadline),
        "lifespan": _duration(qos.lifespan),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": _duration(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


class Recorder(ParamsNode[RecorderParams]):
    def __init__(self) -> None:
        super().__init__("recorder", RecorderParams)
        # On sim time a message's receive time is the node's (simulated) clock at the callback,
        # so the recorder takes each message as it comes; in real time the middleware's own
        # reception time is exact whenever the message is taken, so it can be taken in batches.
        self._sim_time = bool(self.get_parameter("use_sim_time").value)
        #: run_nodes wakes this node at most this often [s]: one wait per batch of messages.
        self.wake_interval_s = 0.0 if self._sim_time else self.params.wake_interval_s
        path = bag_for_this_start(Path(self.params.bag_path))
        #: The process's exit code (run_nodes): 1 after a failed bag write.
        self.exit_code = 0
        self._diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS.name, qos_for(DIAGNOSTICS))
        self._bag: BagWriter | None = BagWriter(
            path, max_buffer_bytes=BAG_BUFFER_BYTES, max_buffer_age_s=BAG_BUFFER_AGE_S
        )  # refuses an existing path (bag_for_this_start chose a free one)
        try:
            reserve_report(path)  # a full disk later still gets the report that says so
        except OSError as exc:  # a disk already full: the empty bag just made goes again
            self._bag.discard()
            raise BagWriteError(write_error_text(path / REPORT_NAME, exc), exc.errno) from None
        self._path = path
        ns = self.get_namespace()
        self._topics: list[tuple[Topic, str]] = [
            (t, resolve(t, ns)) for t in ALL_TOPICS if t.qos != "clock" or self.params.include_clock
        ]
        self._channels: list[int | None] = [None] * len(self._topics)  # bag channel id per topic index
        self._offered: dict[int, list[dict[str, Any]]] = {}  # topic index -> publishers' QoS at first message
        self._lost = [0] * len(self._topics)
        self._lost_before = [0] * len(self._topics)  # lost on the topic's earlier subscriptions
        self._last_seq: list[int | None] = [None] * len(self._topics)
        self._seq_counting = [False] * len(self._topics)  # set at the first message: one publisher
        self._account = RecorderAccount(topics={name: TopicAccount(kind=t.qos) for t, name in self._topics})
        self._queue: deque[tuple[int, int, bytes, int | None]] = deque()
        self._stop = threading.Event()
        self._subs: list[Subscription] = []
        self._requested: list[tuple[str, str]] = []  # (reliability, durability) asked for, per topic
        self._publisher_counts: list[int] = []  # publishers per topic when last matched
        self._events: list[tuple[int, Any]] = []  # (topic index, rclpy EventHandler), polled by the writer
        self._events_lock = threading.Lock()  # the writer polls them, the executor replaces them
        for i, (_topic, name) in enumerate(self._topics):
            offers = self.get_publishers_info_by_topic(name)
            want = request_for(offered_qos_dict(p.qos_profile) for p in offers)
            self._publisher_counts.append(len(offers))
            self._requested.append(want)
            self._subs.append(self._subscribe(i, want))
        self.create_timer(GRAPH_CHECK_PERIOD_S, self._match_publishers, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._thread = threading.Thread(target=self._writer_loop, name="bag_writer", daemon=True)
        self._thread.start()
        self.get_logger().info(f"recording {len(self._topics)} topics to {path}")

    # -- the subscriptions, matched to the publishers ---------------------------------------------
    def _subscribe(self, i: int, want: tuple[str, str]) -> Subscription:
        topic, name = self._topics[i]
        qos = qos_for(topic)
        reliability, durability = want
        qos = QoSProfile(
            history=qos.history,
            depth=qos.depth,
            reliability=ReliabilityPolicy.RELIABLE if reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if durability == TRANSIENT_LOCAL else DurabilityPolicy.VOLATILE,
        )
        events = SubscriptionEventCallbacks(message_lost=partial(self._on_lost, i))
        # rclpy annotates the callback as message-only; it also calls a (message, MessageInfo)
        # callback (Subscription.CallbackType.WithMessageInfo), which this one is.
        callback = self._fast_callback(i) if i in self._offered else self._first_callback(i)
        sub = self.create_subscription(
            ros_class(topic.msgtype),
            name,
            callback,  # type: ignore[arg-type]
            qos,
            raw=True,
            event_callbacks=events,
        )
        # The QoS event handlers (message lost, and rclpy's default incompatible-QoS/-type
        # warnings) are polled by the writer thread instead of waited on by the executor:
        # in the executor each costs Python calls on every wake-up, i.e. per message.
        # rclpy annotates Subscription.event_handlers as one EventHandler; it is the list
        # SubscriptionEventCallbacks.create_event_handlers returns.
        with self._events_lock:
            for handler in cast("list[EventHandler]", sub.event_handlers):
                self.remove_waitable(handler)
                self._events.append((i, handler))
        return sub

    def _match_publishers(self) -> None:
        """Subscribe again where the publishers' offered QoS ask for another request (looked
        at only where the number of publishers changed: a count is cheap, the QoS are not)."""
        for i, (_topic, name) in enumerate(self._topics):
            count = self.count_publishers(name)
            if count == self._publisher_counts[i]:
                continue
            self._publisher_counts[i] = count
            want = request_for(offered_qos_dict(p.qos_profile) for p in self.get_publishers_info_by_topic(name))
            if i in self._offered:  # messages came: a transient-local request now would record them twice
                want = (want[0], self._requested[i][1])
            if want != self._requested[i]:
                self.get_logger().info(f"{name}: publishers offer {want[0]}/{want[1]}; subscribing so")
                self._resubscribe(i, want)

    def _resubscribe(self, i: int, want: tuple[str, str]) -> None:
        old = self._subs[i]
        while (got := old.handle.take_message(old.msg_type, old.raw)) is not None:
            old.callback(*got)  # what the old subscription holds is recorded, not dropped
        with self._events_lock:
            mine = [h for j, h in self._events if j == i]
            self._events = [(j, h) for j, h in self._events if j != i]
        for handler in mine:
            handler.destroy()
        old.event_handlers = []  # type: ignore[assignment]  # a list in rclpy (see _subscribe)
        self._lost_before[i] += self._lost[i]
        self._lost[i] = 0
        self.destroy_subscription(old)
        self._requested[i] = want
        self._subs[i] = self._subscribe(i, want)

    # -- executor side: as little as possible ------------------------------------------------
    def _fast_callback(self, i: int) -> Callable[[bytes, dict[str, Any]], None]:
        append = self._queue.append
        get_now = self.get_clock().handle.get_now
        if self._sim_time:
            return lambda data, info: append((i, get_now().nanoseconds, data, info["publication_sequence_number"]))
        # System clock: the middleware's reception time (0 if the rmw does not give one).
        return lambda data, info: append(
            (i, info["received_timestamp"] or get_now().nanoseconds, data, info["publication_sequence_number"])
        )

    def _first_callback(self, i: int) -> Callable[[bytes, dict[str, Any]], None]:
        """Takes the publishers' offered QoS once, then swaps in the fast callback."""
        fast = self._fast_callback(i)

        def first(data: bytes, info: dict[str, Any]) -> None:
            if i not in self._offered:
                name = self._topics[i][1]
                self._offered[i] = [offered_qos_dict(p.qos_profile) for p in self.get_publishers_info_by_topic(name)]
                self._seq_counting[i] = len(self._offered[i]) == 1
                self._subs[i].callback = fast
            fast(data, info)

        return first

    def _poll_events(self) -> None:
        """Take each QoS event's status; run its callback when its count changed (writer thread)."""
        with self._events_lock:
            handlers = list(self._events)
        for _i, handler in handlers:
            handler._ready_to_take_data = True  # take_data() takes only from a handler marked ready
            try:
                status = handler.take_data()
            except Exception:
                continue
            if status is not None and getattr(status, "total_count_change", 0) > 0:
                handler.callback(status)

    def _release_events(self) -> None:
        """Destroy the polled event handlers and detach them from their subscriptions, so that
        rclpy's destroy_subscription does not look for them among the node's waitables."""
        with self._events_lock:
            handlers, self._events = self._events, []
        for _i, handler in handlers:
            handler.destroy()
        for sub in self._subs:
            sub.event_handlers = []  # type: ignore[assignment]  # a list in rclpy (see _subscribe)

    def destroy_node(self) -> None:
        self.close()
        # rclpy's Node.destroy_node is unannotated, and a super() call escapes untyped_calls_exclude
        super().destroy_node()  # type: ignore[no-untyped-call]

    def _on_lost(self, i: int, info: Any) -> None:
        self._lost[i] = int(info.total_count)  # cumulative for this subscription
        self.get_logger().warning(
            f"{self._topics[i][1]}: {info.total_count_change} message(s) lost ({info.total_count} in all)"
        )

    # -- writer thread ----------------------------------------------------------------------------
    def _writer_loop(self) -> None:
        k = 0
        try:
            while not self._stop.wait(WRITER_PERIOD_S):
                self._drain()
                k += 1
                if k % EVENT_POLL_EVERY == 0:
                    self._poll_events()
            self._drain()
        except BagWriteError as exc:
            self._write_failed(exc)
        self._poll_events()

    def _write_failed(self, exc: BagWriteError) -> None:
        """The bag cannot be written: report it once (log, /diagnostics, counters), stop recording,
        and stop the process with exit code 1 (its supervisor starts it again)."""
        acc = self._account
        acc.write_errors += 1
        if acc.write_error:
            return
        acc.write_error = str(exc)
        self.exit_code = 1
        self._queue.clear()
        # The subscriptions stay (the executor is stopping); what arrives now is not recorded.
        self.get_logger().error(f"recording stopped: {exc}")
        try:
            self._diag_pub.publish(
                diagnostic_array(
                    self.get_clock().now().to_msg(),
                    f"{self.get_name()}: bag",
                    str(self._path),
                    DiagnosticStatus.ERROR,
                    f"recording stopped: {exc}",
                    {"bag": str(self._path), "errno": exc.errno, "write_errors": acc.write_errors},
                )
            )
        except Exception as pub_exc:  # the context may be going down with a signal meanwhile
            self.get_logger().warning(f"could not publish the bag write error on /diagnostics: {pub_exc}")
        executor = self.executor
        if executor is not None:
            executor.shutdown()

    def _drain(self) -> None:
        bag, q, chans, acc = self._bag, self._queue, self._channels, self._account
        if bag is None:  # closed (close() joins this thread before it lets the bag go)
            return
        last_seq, counting = self._last_seq, self._seq_counting
        n = len(q)
        if n > acc.max_queue_length:
            acc.max_queue_length = n
        pop = q.popleft
        write = bag.write
        for _ in range(n):
            i, t, data, seq = pop()
            cid = chans[i]
            if cid is None:
                topic, name = self._topics[i]
                cid = chans[i] = bag.add_topic(name, topic.msgtype, self._offered.get(i, []))
            write(cid, t, data)
            ta = acc.topics[self._topics[i][1]]
            if ta.first_receive_ns is None:
                ta.first_receive_ns = t
            ta.last_receive_ns = t
            if counting[i] and seq is not None:
                prev = last_seq[i]
                if prev is not None:
                    if seq > prev + 1:
                        ta.sequence_gaps += seq - prev - 1
                    elif seq <= prev:  # a second publisher (or a restarted one): its numbers interleave
                        counting[i] = False
                last_seq[i] = seq
        bag.flush_if_due()

    def close(self) -> None:
        if self._bag is None:
            return
        self._stop.set()
        self._thread.join()
        bag, self._bag = self._bag, None
        self._release_events()
        try:
            bag.close()  # after a write error only the file is closed (the bag stays incomplete)
        except BagWriteError as exc:
            if not self._account.write_error:  # the last flush at close failed
                self._write_failed(exc)
        acc = self._account
        counts = bag.message_counts()
        for (_t, name), lost, before in zip(self._topics, self._lost, self._lost_before):
            acc.topics[name].messages = counts.get(name, 0)
            acc.topics[name].lost_events = lost + before
        acc.flushes = bag.flush_count
        acc.realtime = realtime.diagnostic_values()
        log = self.get_logger()
        try:
            write_report(self._path, acc)
        except OSError as exc:
            log.error(f"recorder report of '{self._path}' not written: errno {exc.errno} ({exc.strerror})")
        if acc.write_error:
            log.error(f"bag '{self._path}' is incomplete ({acc.messages_total} messages): {acc.write_error}")
        else:
            log.info(f"bag closed with {acc.messages_total} messages")
        lost_text = ", ".join(f"{name} {t.lost}" for name, t in acc.topics.items() if t.lost)
        if acc.lost_total:
            log.error(f"the bag misses {acc.lost_total} message(s) lost on the way: {lost_text}")
        elif acc.lost_clock:
            log.warning(f"{acc.lost_clock} best-effort clock message(s) lost: {lost_text}")


def main(args: list[str] | None = None) -> int:
    sys.setswitchinterval(2.0e-4)  # the writer thread must not hold up the subscriptions for 5 ms
    return run_node(Recorder, args)


if __name__ == "__main__":
    raise SystemExit(main())
