"""Benchmark of the recorder node: CPU per recorded message, this tree's recorder against a baseline's.

1. Node: one publisher process sends 4 topics (suspension, accelerometers, IMU,
   damper current) at --rate-hz for --seconds; two recorders, this tree's and the
   baseline tree's (``--baseline``, e.g. ``git -C /work/main worktree add --detach
   /work/wt/rec-base main``), record the same traffic at the same time. CPU is
   psutil's user+system time of each recorder process over the publishing window
   (start-up and close excluded), divided by the messages in its bag.
2. Writer: CPU (process time) per message of ``BagWriter`` alone on the shipped
   sample bag's messages, with no chunk compression and with zstd, this tree's writer and
   the baseline tree's (its ``baja_control/recording/mcap_bag.py``) interleaved.

Prints both and the ratio new/old. Speed claims are ratios measured in the same run.
"""

from __future__ import annotations

import argparse
import os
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

IDLE_S = 3.0  # the recorders' idle CPU is measured over this long before publishing

PUBLISHER = r"""
import sys, time, rclpy
from baja_control.graph.topics import ACCELEROMETERS, DAMPER_CURRENT, IMU, SUSPENSION, resolve
from baja_control.nodes.qos import qos_for
from baja_control.nodes.msg_types import ros_class
seconds, rate, want, IDLE_S = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
rclpy.init(); n = rclpy.create_node("bench_recorder_pub")
topics = (SUSPENSION, ACCELEROMETERS, IMU, DAMPER_CURRENT)
pubs = [(n.create_publisher(ros_class(t.msgtype), resolve(t, "/bench"), qos_for(t)), ros_class(t.msgtype))
        for t in topics]
while min(p.get_subscription_count() for p, _ in pubs) < want: time.sleep(0.05)
time.sleep(1.0)  # both recorders matched
print("IDLE", flush=True)
time.sleep(IDLE_S)  # the recorders' idle cost is measured here
print("START", flush=True)
t0 = time.monotonic(); k = 0
while k < int(seconds * rate):
    for p, cls in pubs:
        m = cls(); m.header.stamp.sec = k; p.publish(m)
    k += 1
    time.sleep(max(0.0, t0 + k / rate - time.monotonic()))
time.sleep(1.0)  # the last messages reach the recorders
print("END", k, flush=True)
time.sleep(3600)
"""


# Runs a recorder module on the baseline tree's LeanExecutor (the executor the car's nodes
# use on main), so the recorders' own costs are compared without rclpy's executor overhead.
LEAN_DRIVER = r"""
import importlib.util, signal, sys, rclpy
from rclpy.signals import SignalHandlerOptions
def load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec); spec.loader.exec_module(mod); return mod
lean = load("lean_executor", sys.argv[2])
rec = load("recorder_under_test", sys.argv[1])
rclpy.init(args=sys.argv, signal_handler_options=SignalHandlerOptions.NO)
sys.setswitchinterval(2.0e-4)  # as both recorders' main() do
node = rec.Recorder()
ex = lean.LeanExecutor(); ex.add_node(node)
for sig in (signal.SIGINT, signal.SIGTERM):
    signal.signal(sig, lambda *a: ex.shutdown())
while not ex._stopped and ex.context.ok():
    ex.spin_once(0.02)  # a bounded wait lets the Python signal handler run (as run_nodes on main)
node.close(); node.destroy_node(); rclpy.try_shutdown()
"""


def _wait_for(group: ProcessGroup, name: str, word: str, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while word not in group.log(name):
        if time.monotonic() > deadline:
            raise SystemExit(f"bench: '{word}' not seen from {name} in {timeout_s} s:\n{group.log(name)[-2000:]}")
        time.sleep(0.02)


def _cpu_s(proc) -> float:
    t = proc.cpu_times()
    return t.user + t.system


def _thread_cpu_s(proc) -> dict[str, float]:
    """CPU [s] by thread group: ``main`` (executor and callbacks), ``python`` (the other
    Python threads: the bag writer), ``dds`` (the middleware's threads)."""
    out = {"main": 0.0, "python": 0.0, "dds": 0.0}
    for t in proc.threads():
        try:
            comm = Path(f"/proc/{proc.pid}/task/{t.id}/comm").read_text().strip()
        except OSError:
            comm = ""
        group = "main" if t.id == proc.pid else ("python" if comm.startswith("python") else "dds")
        out[group] += t.user_time + t.system_time
    return out


def _bag_messages(bag: Path) -> int:
    from rosbags.rosbag2 import Reader

    with Reader(bag) as reader:
        return sum(c.msgcount for c in reader.connections)


def bench_nodes(baseline: Path, seconds: float, rate_hz: float, work: Path, executor: str) -> dict[str, float]:
    import psutil

    # Both recorders run on this tree's packages (executor, parameters, topics); only the
    # recorder module differs: the baseline's file is run as a script.
    trees = {"new": REPO, "old": baseline}
    with ProcessGroup(log_dir=work / "logs") as group:
        recs = {}
        for name, tree in trees.items():
            env = ros_env({"PYTHONPATH": str(REPO)})
            script = str(tree / "baja_control" / "nodes" / "recorder.py")
            head = (
                [script]
                if executor == "rclpy"
                else ["-c", LEAN_DRIVER, script, str(baseline / "baja_control" / "nodes" / "executor.py")]
            )
            recs[name] = group.start(
                name,
                [
                    sys.executable,
                    *head,
                    "--ros-args",
                    "-r",
                    "__ns:=/bench",
                    "-r",
                    f"__node:=recorder_{name}",
                    "-p",
                    f"bag_path:={work / executor / name}",
                    "-p",
                    "include_clock:=false",
                ],
                env=env,
                cwd=work,
            )
        for name in trees:
            _wait_for(group, name, "recording", 120.0)
        pub = group.start(
            "pub",
            [sys.executable, "-c", PUBLISHER, str(seconds), str(rate_hz), str(len(trees)), str(IDLE_S)],
            env=ros_env({"PYTHONPATH": str(REPO)}),
        )
        ps = {name: psutil.Process(p.pid) for name, p in recs.items()}
        _wait_for(group, "pub", "IDLE", 120.0)
        idle0 = {name: _cpu_s(p) for name, p in ps.items()}
        _wait_for(group, "pub", "START", 120.0)
        cpu0 = {name: _cpu_s(p) for name, p in ps.items()}
        th0 = {name: _thread_cpu_s(p) for name, p in ps.items()}
        _wait_for(group, "pub", "END", seconds + 120.0)
        cpu = {name: _cpu_s(p) - cpu0[name] for name, p in ps.items()}
        th = {name: {k: v - th0[name][k] for k, v in _thread_cpu_s(p).items()} for name, p in ps.items()}
        idle_per_s = {name: (cpu0[name] - idle0[name]) / IDLE_S for name in ps}
        codes = {name: ProcessGroup.stop(proc) for name, proc in recs.items()}
        for name, code in codes.items():
            # the exit code is reported, not required: a traceback in rclpy's shutdown after the
            # bag was closed does not change what was measured
            if not (work / executor / name / "metadata.yaml").exists():
                raise SystemExit(
                    f"bench: recorder {name} (exit {code}) left no metadata.yaml:\n{group.log(name)[-2000:]}"
                )
        group.stop(pub)
    out = {}
    for name in trees:
        n = _bag_messages(work / executor / name)
        out[f"{name}_messages"] = n
        out[f"{name}_cpu_s"] = cpu[name]
        out[f"{name}_us_per_msg"] = cpu[name] / max(n, 1) * 1e6
        out[f"{name}_exit"] = codes[name]
        out[f"{name}_idle_ms_per_s"] = idle_per_s[name] * 1e3
        window_s = seconds + 1.0  # publishing plus the publisher's 1 s wait for the last messages
        out[f"{name}_above_idle_us_per_msg"] = (cpu[name] - idle_per_s[name] * window_s) / max(n, 1) * 1e6
        for k, v in th[name].items():
            out[f"{name}_{k}_us_per_msg"] = v / max(n, 1) * 1e6
    return out


def bench_writer(repeats: int, work: Path, baseline: Path) -> dict[str, float]:
    """Median CPU per message over ``repeats`` interleaved runs per writer and compression, after one warm-up."""
    import importlib.util

    from rosbags.rosbag2 import Reader

    from baja_control.recording.mcap_bag import BagWriter

    spec = importlib.util.spec_from_file_location(
        "baseline_mcap_bag", baseline / "baja_control" / "recording" / "mcap_bag.py"
    )
    assert spec is not None and spec.loader is not None
    old = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(old)
    writers = {"new": BagWriter, "old": old.BagWriter}
    with Reader(REPO / "bags" / "samples" / "synthetic_bump") as reader:
        rows = [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]

    def once(name: str, compression: str, tag: str) -> float:
        t0 = time.process_time()
        ids: dict[str, int] = {}
        with writers[name](work / f"w_{name}_{compression}_{tag}", compression=compression) as bag:
            for topic, msgtype, t, raw in rows:
                if topic not in ids:
                    ids[topic] = bag.add_topic(topic, msgtype, [])
                bag.write(ids[topic], t, raw)
        return (time.process_time() - t0) / len(rows) * 1e6

    cases = [(name, comp) for name in writers for comp in ("none", "zstd")]
    for name, comp in cases:
        once(name, comp, "warm")
    times: dict[tuple[str, str], list[float]] = {c: [] for c in cases}
    for r in range(repeats):
        for name, comp in cases if r % 2 else cases[::-1]:
            times[(name, comp)].append(once(name, comp, str(r)))
    out = {}
    for (name, comp), ts in times.items():
        out[f"writer_{name}_{comp}_us_per_msg"] = sorted(ts)[len(ts) // 2]
        out[f"writer_{name}_{comp}_bytes"] = (work / f"w_{name}_{comp}_0" / f"w_{name}_{comp}_0.mcap").stat().st_size
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--baseline",
        type=Path,
        default=Path("/work/wt/rec-base"),
        help="a checkout whose recorder is the baseline (default /work/wt/rec-base)",
    )
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--rate-hz", type=float, default=100.0)
    parser.add_argument("--writer-repeats", type=int, default=15)
    parser.add_argument("--writer-only", action="store_true", help="the writer measurement only (no nodes)")
    parser.add_argument(
        "--executor",
        choices=("rclpy", "lean", "both"),
        default="both",
        help="rclpy: each recorder's own main() (this tree's run_node); lean: the baseline's "
        "LeanExecutor (baja_control/nodes/executor.py there)",
    )
    args = parser.parse_args(argv)
    if not (args.baseline / "baja_control" / "nodes" / "recorder.py").is_file():
        print(
            f"error: --baseline {args.baseline}: no baja_control/nodes/recorder.py there; expected a checkout "
            "(git -C <repo> worktree add --detach /work/wt/rec-base main)",
            file=sys.stderr,
        )
        return 2
    with tempfile.TemporaryDirectory(prefix="baja-bench-recorder-") as tmp:
        work = Path(tmp)
        writer = bench_writer(args.writer_repeats, work, args.baseline)
        for name in ("old", "new"):
            w = {k: writer[f"writer_{name}_{k}"] for k in ("none_us_per_msg", "zstd_us_per_msg", "none_bytes")}
            print(
                f"writer {name} alone, CPU per message: none {w['none_us_per_msg']:.2f} us "
                f"({w['none_bytes']} B), zstd {w['zstd_us_per_msg']:.2f} us"
            )
        print(
            "writer ratio new/old CPU per message: none "
            f"{writer['writer_new_none_us_per_msg'] / writer['writer_old_none_us_per_msg']:.2f}, zstd "
            f"{writer['writer_new_zstd_us_per_msg'] / writer['writer_old_zstd_us_per_msg']:.2f}"
        )
        if args.writer_only:
            return 0
        executors = ("rclpy", "lean") if args.executor == "both" else (args.executor,)
        if "lean" in executors and not (args.baseline / "baja_control" / "nodes" / "executor.py").is_file():
            print(f"note: {args.baseline} has no LeanExecutor; rclpy's executor only")
            executors = ("rclpy",)
        for executor in executors:
            (work / executor).mkdir()
            nodes = bench_nodes(args.baseline, args.seconds, args.rate_hz, work, executor)
            for name in ("old", "new"):
                g = {k: nodes[f"{name}_{k}_us_per_msg"] for k in ("main", "python", "dds")}
                print(
                    f"[{executor} executor] recorder {name}: {nodes[f'{name}_messages']} messages, "
                    f"{nodes[f'{name}_cpu_s']:.2f} s CPU, {nodes[f'{name}_us_per_msg']:.1f} us per message "
                    f"(main thread {g['main']:.1f}, writer thread {g['python']:.1f}, DDS threads {g['dds']:.1f}); "
                    f"idle {nodes[f'{name}_idle_ms_per_s']:.1f} ms CPU per s, above idle "
                    f"{nodes[f'{name}_above_idle_us_per_msg']:.1f} us per message (exit code {nodes[f'{name}_exit']})"
                )
            print(
                f"[{executor} executor] ratio new/old CPU per message: "
                f"{nodes['new_us_per_msg'] / nodes['old_us_per_msg']:.2f} (above idle: "
                f"{nodes['new_above_idle_us_per_msg'] / nodes['old_above_idle_us_per_msg']:.2f})"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
