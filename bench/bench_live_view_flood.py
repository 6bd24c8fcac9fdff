"""Benchmark of the live view under a client's control-message flood: the node's CPU against its
own no-flood baseline, measured in the same run.

A live_view process (127.0.0.1, an ephemeral port, no publishers) and one Foxglove client
(``test/ros/foxglove_ws_client.py``). Phase 1 (baseline): the client is connected and idle for
--idle-s. Phase 2 (flood): the client sends --pairs subscribe/unsubscribe pairs on one channel
at --pairs-per-s (1500/s: 5000 pairs in 3.3 s), then the node gets --settle-s to work through them. CPU is the node
process's user+system time (``/proc/<pid>/stat``, every thread: the executor and the server),
RSS its peak (``VmHWM``), log the bytes it wrote. ``--baseline DIR`` runs the same against
another tree (e.g. a checkout of the previous commit) in the same run.

Prints, per tree: baseline CPU share, flood CPU [s] and share of its wall time, log bytes,
and the ratio of the flood's CPU share to the baseline's.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="baja-bench-roslog-"))

from baja_sim.process_group import ProcessGroup, ros_env  # noqa: E402

TICK = os.sysconf("SC_CLK_TCK")


def _client_module():
    path = REPO / "test" / "ros" / "foxglove_ws_client.py"
    spec = importlib.util.spec_from_file_location("foxglove_ws_client", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)
    spec.loader.exec_module(mod)
    return mod


def cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def peak_rss_mb(pid: int) -> float:
    m = re.search(r"VmHWM:\s+(\d+) kB", Path(f"/proc/{pid}/status").read_text())
    return int(m.group(1)) / 1024 if m else float("nan")


def run(tree: Path, pairs: int, pairs_per_s: float, idle_s: float, settle_s: float, log_dir: Path) -> dict[str, float]:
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
        client = fx.FoxgloveClient("127.0.0.1", int(m.group(1)), timeout_s=20.0)
        t_end = time.monotonic() + 5.0
        while not client.channels and time.monotonic() < t_end:
            client.poll()
        channel = min(client.channels)
        log0 = len(group.log("live_view"))
        c0, w0 = cpu_s(proc.pid), time.monotonic()
        time.sleep(idle_s)
        c1, w1 = cpu_s(proc.pid), time.monotonic()
        t0 = time.monotonic()
        for k in range(pairs):
            client.subscribe(k + 1, channel)
            client.unsubscribe(k + 1)
            if pairs_per_s > 0:  # paced: each pair reaches the node in a pass of its own
                time.sleep(max(0.0, t0 + (k + 1) / pairs_per_s - time.monotonic()))
        time.sleep(settle_s)
        c2, w2 = cpu_s(proc.pid), time.monotonic()
        rss = peak_rss_mb(proc.pid)
        log1 = len(group.log("live_view"))
        client.close()
    return {
        "baseline_cpu_share": (c1 - c0) / (w1 - w0),
        "flood_cpu_s": c2 - c1,
        "flood_wall_s": w2 - w1,
        "flood_cpu_share": (c2 - c1) / (w2 - w1),
        "log_bytes": float(log1 - log0),
        "peak_rss_mb": rss,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=5000, help="subscribe/unsubscribe pairs of the flood")
    ap.add_argument(
        "--pairs-per-s", type=float, default=1500.0, help="pace of the flood (0: as fast as the socket takes)"
    )
    ap.add_argument("--idle-s", type=float, default=3.0, help="baseline window [s]")
    ap.add_argument("--settle-s", type=float, default=2.0, help="time after the flood counted with it [s]")
    ap.add_argument("--baseline", type=Path, default=None, help="another tree to measure in the same run")
    args = ap.parse_args()
    trees = [("this tree", REPO)] + ([("baseline", args.baseline.resolve())] if args.baseline else [])
    results = {}
    for name, tree in trees:
        with tempfile.TemporaryDirectory(prefix="baja-bench-lv-") as d:
            results[name] = r = run(tree, args.pairs, args.pairs_per_s, args.idle_s, args.settle_s, Path(d))
        ratio = r["flood_cpu_share"] / max(r["baseline_cpu_share"], 1e-3)
        print(
            f"{name}: baseline {100 * r['baseline_cpu_share']:.1f} % CPU; {args.pairs} pairs: "
            f"{r['flood_cpu_s']:.2f} s CPU in {r['flood_wall_s']:.2f} s ({100 * r['flood_cpu_share']:.1f} %), "
            f"log +{r['log_bytes']:.0f} B, peak RSS {r['peak_rss_mb']:.0f} MB; flood/baseline {ratio:.1f}x"
        )
    if len(results) == 2:
        a, b = results["this tree"], results["baseline"]
        print(f"flood CPU this tree / baseline: {a['flood_cpu_s'] / max(b['flood_cpu_s'], 1e-3):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
