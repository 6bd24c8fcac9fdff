"""bag_player node: play a bag's sensor samples on sim time into the controllers, in lockstep.

    python -m baja_sim.sim_nodes.bag_player --bag BAG --out OUT_BAG [--start-ns N]
        [--sample-timeout 2.0] [--startup-timeout 30] [--ros-args ...]

For each sample (its sensor messages — one ``sensors/daq`` message, or the four
per-sensor messages of one stamp — as recorded, published as the recorded serialized bytes):
publish ``/clock`` = the stamp, then the four messages, then wait until
``control/force_demand`` and ``control/damper_current`` with that stamp have both come back
(or the sample times out, which is counted), and go on with the next sample. The controllers'
outputs (force demand, current command, both status topics) are written, with
their receive sim time, to OUT_BAG. Samples are those of
:func:`baja_sim.bag.measured.load_measured` (checked: complete, no clock
jump). A JSON summary is printed on stdout at the end.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from functools import partial
from pathlib import Path
from typing import Any

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import StoragePlugin, Writer
from rosgraph_msgs.msg import Clock

from baja_control.graph.topics import ALL_TOPICS, CLOCK, DAMPER_CURRENT, DAMPER_STATUS, FORCE_DEMAND, SYSTEM_STATUS
from baja_control.nodes.convert import to_nanoseconds, to_time
from baja_control.nodes.msg_types import ros_class
from baja_control.nodes.qos import qos_for
from baja_control.recording.typestore import typestore
from baja_sim.bag.measured import read_raw, sensor_topics, topic_name
from baja_sim.bag.reader import open_reader

_TOPICS = {t.name: t for t in ALL_TOPICS}
_OUTPUTS = (FORCE_DEMAND, DAMPER_CURRENT, SYSTEM_STATUS, DAMPER_STATUS)


def load_samples(
    bag: Path, namespace: str, start_ns: int | None, allow_incomplete: bool = False
) -> list[tuple[int, list[tuple[str, bytes]]]]:
    """(stamp ns, [(relative topic, raw)] in sensor-topic order) per sample, checked by load_measured."""
    from baja_sim.bag.measured import load_measured

    drive = load_measured(bag, namespace, start_ns=start_ns, allow_incomplete=allow_incomplete)
    wanted = {int(s) for s in drive.stamps_ns}
    store = typestore()
    reader = open_reader(bag)
    try:
        full = sensor_topics(reader.connections, namespace)
    finally:
        reader.close()
    prefix = topic_name("", namespace)
    names = {t: t[len(prefix) :] for t in full}
    by_stamp: dict[int, dict[str, bytes]] = {}
    for topic, _ts, raw, msgtype in read_raw(bag, list(names)):
        msg: Any = store.deserialize_cdr(raw, msgtype)
        ns = to_nanoseconds(msg.header.stamp)
        if ns in wanted:
            by_stamp.setdefault(ns, {})[names[topic]] = raw
    order = list(names.values())
    return [(s, [(t, by_stamp[s][t]) for t in order]) for s in sorted(by_stamp)]


class BagPlayer(Node):
    def __init__(self, out: Path, sensor_names: list[str]) -> None:
        super().__init__("bag_player", parameter_overrides=[])
        self._cond = threading.Condition()
        self._demand: set[int] = set()
        self._current: set[int] = set()
        self._clock_pub = self.create_publisher(Clock, CLOCK.name, qos_for(CLOCK))
        self._pubs = {
            name: self.create_publisher(ros_class(_TOPICS[name].msgtype), name, qos_for(_TOPICS[name]))
            for name in sensor_names
        }
        self._writer: Writer | None = Writer(out, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        store = typestore()
        ns = self.get_namespace().rstrip("/")
        for topic in _OUTPUTS:
            conn = self._writer.add_connection(f"{ns}/{topic.name}", topic.msgtype, typestore=store)
            cls = ros_class(topic.msgtype)
            self.create_subscription(
                cls, topic.name, partial(self._on_output, conn, cls, topic.name), qos_for(topic), raw=True
            )
        self.written = 0
        self.sim_now_ns = 0

    def _on_output(self, conn, cls, name: str, raw: bytes) -> None:
        with self._cond:
            now = self.sim_now_ns  # log time = the sim time played (the player itself runs on wall time)
            if self._writer is None:
                return
            self._writer.write(conn, now, raw)
            self.written += 1
            if name in (FORCE_DEMAND.name, DAMPER_CURRENT.name):
                stamp = to_nanoseconds(deserialize_message(raw, cls).header.stamp)
                # the executor does not keep arrival order across subscriptions: track both
                (self._demand if name == FORCE_DEMAND.name else self._current).add(stamp)
                self._cond.notify_all()

    def chain_ready(self) -> bool:
        return (
            all(self.count_subscribers(n) >= 1 for n in self._pubs)
            and self.count_publishers(FORCE_DEMAND.name) >= 1
            and self.count_publishers(DAMPER_CURRENT.name) >= 1
            and self.count_subscribers(FORCE_DEMAND.name) >= 2
        )

    def play(self, stamp_ns: int, msgs: list[tuple[str, bytes]], timeout_s: float) -> bool:
        stamp = to_time(stamp_ns * 1e-9)
        with self._cond:
            self.sim_now_ns = stamp_ns
        self._clock_pub.publish(Clock(clock=stamp))
        for name, raw in msgs:
            self._pubs[name].publish(raw)
        with self._cond:
            return self._cond.wait_for(
                lambda: stamp_ns in self._demand and stamp_ns in self._current, timeout=timeout_s
            )

    def close(self) -> None:
        with self._cond:
            if self._writer is not None:
                self._writer.close()
                self._writer = None


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index("--ros-args") :] if "--ros-args" in argv else []
    own = argv[: len(argv) - len(ros_args)]
    ap = argparse.ArgumentParser(prog="bag_player", description=__doc__.splitlines()[0])
    ap.add_argument("--bag", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--namespace", default="")
    ap.add_argument("--start-ns", type=int, default=None)
    ap.add_argument("--allow-incomplete", action="store_true")
    ap.add_argument("--sample-timeout", type=float, default=5.0)
    ap.add_argument("--startup-timeout", type=float, default=30.0)
    ap.add_argument("--settle", type=float, default=1.0, help="wait after discovery so every match is complete [s]")
    args = ap.parse_args(own)
    samples = load_samples(Path(args.bag), args.namespace, args.start_ns, args.allow_incomplete)
    rclpy.init(args=["bag_player", *ros_args])
    node = BagPlayer(Path(args.out), [t for t, _raw in samples[0][1]] if samples else [])
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    summary: dict[str, Any] = {"samples": len(samples), "timeouts": 0, "timeout_stamps_s": []}
    try:
        t0 = time.monotonic()
        while not node.chain_ready():
            if time.monotonic() - t0 > args.startup_timeout:
                raise SystemExit(f"bag_player: controllers not discovered within {args.startup_timeout} s")
            time.sleep(0.05)
        time.sleep(args.settle)
        w0 = time.monotonic()
        for k, (stamp_ns, msgs) in enumerate(samples):
            # the first cycles may compile (numba) or allocate: they get the startup timeout
            timeout = args.startup_timeout if k < 3 else args.sample_timeout
            if not node.play(stamp_ns, msgs, timeout):
                summary["timeouts"] += 1
                summary["timeout_stamps_s"].append(stamp_ns * 1e-9)
        # let the last outputs and a status report arrive
        last = samples[-1][0]
        for k in range(1, 4):  # < the 50 ms watchdog: no stale fail-safe command after the drive
            node._clock_pub.publish(Clock(clock=to_time(last * 1e-9 + 0.01 * k)))
            time.sleep(0.02)
        summary["wall_s"] = time.monotonic() - w0
    finally:
        node.close()
        summary["written"] = node.written
        executor.shutdown(timeout_sec=2.0)
        spinner.join(timeout=2.0)  # the spin thread must be gone before the node and context go
        node.destroy_node()
        rclpy.try_shutdown()
    print(json.dumps(summary), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
