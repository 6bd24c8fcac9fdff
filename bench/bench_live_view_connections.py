"""Benchmark of the live view's connections: what 300 connection attempts cost the process, and
the CPU per forwarded byte for a client subscribed to every channel, against another tree
measured in the same run (``--baseline DIR``, e.g. an export of the previous commit).

A live_view process (127.0.0.1, an ephemeral port, default parameters) per tree:

1. connections: --attempts sockets, each sends a WebSocket handshake and reads the answer
   (the 101 response, or EOF when the connection is refused), all held open on this side;
   the node's RSS (``VmRSS``) before and after, and its CPU over the attempts;
2. streaming: every connection closed, then publishers in this process (4 topics at 100 Hz,
   3 status topics at 10 Hz: the figures of docs/live_view.md) and one Foxglove client
   (``test/ros/foxglove_ws_client.py``) subscribed to every channel for --seconds; the node's
   CPU [ms/s] (``/proc/<pid>/stat``, every thread), the bytes the client received (WebSocket
   frames as read from the socket) and the CPU per forwarded byte [ns/B].
"""

from __future__ import annotations

import argparse
import os
import re
import socket
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "bench"))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="baja-bench-roslog-"))

from bench_live_view_flood import TICK, _client_module, cpu_s  # noqa: E402

from baja_sim.process_group import ProcessGroup, ros_env  # noqa: E402

FAST = ("sensors/daq", "sensors/suspension", "sensors/accelerometers", "control/damper_current")
SLOW = ("control/system_status", "control/damper_status", "diagnostics")
HANDSHAKE = (
    b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
    b"Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n"
)


def rss_mb(pid: int) -> float:
    m = re.search(r"VmRSS:\s+(\d+) kB", Path(f"/proc/{pid}/status").read_text())
    return int(m.group(1)) / 1024 if m else float("nan")


def threads_cpu_s(pid: int) -> dict[str, float]:
    """CPU [s] of each thread of ``pid``, by 'name/tid'."""
    out = {}
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            comm = (task / "comm").read_text().strip()
            fields = (task / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        out[f"{comm}/{task.name}"] = (int(fields[11]) + int(fields[12])) / TICK
    return out


def attempt(port: int) -> tuple[socket.socket, bool]:
    s = socket.create_connection(("127.0.0.1", port), timeout=20.0)
    try:
        s.sendall(HANDSHAKE)
        return s, s.recv(4096) != b""
    except OSError:
        return s, False


class _Publishers:
    """Default messages on FAST at 100 Hz and SLOW at 10 Hz, from a thread of this process."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        from baja_control.live.channels import channel_specs
        from baja_control.nodes.msg_types import ros_class

        self._rclpy = rclpy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node("bench_live_view_pub", context=self.ctx)
        specs = {s.topic.lstrip("/"): s for s in channel_specs("/", 25.0)}
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.pubs = []
        for names, hz in ((FAST, 100.0), (SLOW, 10.0)):
            for name in names:
                cls = ros_class(specs[name].msgtype)
                pub = self.node.create_publisher(cls, "/" + name, qos)
                msg = cls()
                self.node.create_timer(1.0 / hz, lambda p=pub, m=msg: p.publish(m))
                self.pubs.append(pub)
        self._stop = False
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        from rclpy.executors import SingleThreadedExecutor

        ex = SingleThreadedExecutor(context=self.ctx)
        ex.add_node(self.node)
        while not self._stop:
            ex.spin_once(timeout_sec=0.1)

    def close(self) -> None:
        self._stop = True
        self._thread.join()
        self._rclpy.shutdown(context=self.ctx)


def run(tree: Path, attempts: int, seconds: float, log_dir: Path) -> dict[str, float]:
    fx = _client_module()
    env = ros_env({"PYTHONPATH": str(tree)})
    with ProcessGroup(log_dir) as group:
        proc = group.start(
            "live_view",
            [sys.executable, "-m", "baja_control.nodes.live_view", "--ros-args", "-p", "port:=0"],
            env=env,
            cwd=tree,
        )
        deadline = time.monotonic() + 60.0
        while not (m := re.search(r"live view on ws://127\.0\.0\.1:(\d+)", group.log("live_view"))):
            if proc.poll() is not None or time.monotonic() > deadline:
                raise SystemExit(f"live_view did not start: {group.log('live_view')}")
            time.sleep(0.05)
        port = int(m.group(1))
        time.sleep(1.0)
        r0, c0, w0 = rss_mb(proc.pid), cpu_s(proc.pid), time.monotonic()
        held = [attempt(port) for _ in range(attempts)]
        time.sleep(1.0)  # what the server does with them after the handshake counts too
        r1, c1, w1 = rss_mb(proc.pid), cpu_s(proc.pid), time.monotonic()
        answered = sum(ok for _, ok in held)
        for s, _ in held:
            s.close()
        time.sleep(2.0)

        pubs = _Publishers()
        client = fx.FoxgloveClient("127.0.0.1", port, timeout_s=20.0)
        topics = {"/" + t for t in FAST + SLOW}
        channels = client.wait_channels(topics, 20.0)
        for k, ch in enumerate(channels.values()):
            client.subscribe(k + 1, ch["id"])
        client.collect(3.0)  # subscriptions applied, discovery done
        got = 0
        recv = client.sock.recv

        def counting(n: int) -> bytes:
            nonlocal got
            data = recv(n)
            got += len(data)
            return data

        client.sock = _Counting(client.sock, counting)
        t2 = threads_cpu_s(proc.pid)
        c2, w2 = cpu_s(proc.pid), time.monotonic()
        msgs = len(client.collect(seconds))
        c3, w3 = cpu_s(proc.pid), time.monotonic()
        t3 = threads_cpu_s(proc.pid)
        busiest = sorted(((t3[k] - t2.get(k, 0.0), k) for k in t3), reverse=True)[:4]
        client.close()
        pubs.close()
    return {
        "rss_before_mb": r0,
        "rss_after_mb": r1,
        "attempt_cpu_s": c1 - c0,
        "attempt_wall_s": w1 - w0,
        "answered": float(answered),
        "stream_cpu_ms_per_s": 1e3 * (c3 - c2) / (w3 - w2),
        "stream_bytes_per_s": got / (w3 - w2),
        "stream_msgs_per_s": msgs / (w3 - w2),
        "ns_per_byte": 1e9 * (c3 - c2) / max(got, 1),
        "threads": ", ".join(f"{name} {1e3 * c / (w3 - w2):.1f}" for c, name in busiest),
    }


class _Counting:
    """A socket whose recv goes through ``recv`` (to count the bytes); everything else passes."""

    def __init__(self, sock: socket.socket, recv) -> None:
        self._sock, self.recv = sock, recv

    def __getattr__(self, name: str):
        return getattr(self._sock, name)

    def fileno(self) -> int:
        return self._sock.fileno()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--attempts", type=int, default=300, help="connection attempts held open")
    ap.add_argument("--seconds", type=float, default=20.0, help="streaming window [s]")
    ap.add_argument("--baseline", type=Path, default=None, help="another tree to measure in the same run")
    args = ap.parse_args()
    trees = [("this tree", REPO)] + ([("baseline", args.baseline.resolve())] if args.baseline else [])
    for name, tree in trees:
        with tempfile.TemporaryDirectory(prefix="baja-bench-lvc-") as d:
            r = run(tree, args.attempts, args.seconds, Path(d))
        print(
            f"{name}: {args.attempts} attempts, {r['answered']:.0f} answered: RSS {r['rss_before_mb']:.1f} -> "
            f"{r['rss_after_mb']:.1f} MB ({r['rss_after_mb'] - r['rss_before_mb']:+.1f} MB), CPU "
            f"{r['attempt_cpu_s']:.2f} s in {r['attempt_wall_s']:.1f} s; streaming: "
            f"{r['stream_cpu_ms_per_s']:.1f} ms/s CPU, {r['stream_msgs_per_s']:.0f} msg/s, "
            f"{r['stream_bytes_per_s'] / 1e3:.1f} kB/s, {r['ns_per_byte']:.0f} ns CPU per byte; "
            f"busiest threads [ms/s]: {r['threads']}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
