"""Benchmark of the node graph: end-to-end latency, CPU per control period, lockstep speed.

1. Floor: a bare rclpy chain — a source publishing std_msgs/Header at 100 Hz,
   two relays, a sink — measured in the same run: latency from the sink's
   receipt of the source message to its receipt of the twice-relayed one.
2. Graph, real time (--seconds, default 60 s at 100 Hz; simulator, sensor emulator, the
   composed control stack and the recorder): from the monitor's receipt of a sensor
   sample (sensors/daq) to its receipt of the nominal current command with the same
   stamp: sensor -> control stack (system + damper controller) -> current, one hop
   plus the controllers' work. p50, p99, max; "late" = samples whose nominal command
   did not arrive within the 35 ms watchdog (answered by a fail-safe, or not at all).
   CPU per 10 ms period of each process over the run (psutil), the car-side ones
   (control stack + recorder) summed.
   Beside the graph, one witness thread per CPU (pinned, SCHED_FIFO 99, 1 ms sleeps)
   records every wake-up more than 5 ms late: a pause of the machine itself (the virtual
   CPU not run by the hypervisor), which no process of the graph could have ridden out;
   late samples are matched against those pauses. The witnesses cost about 1 % of a CPU.
   With ``--rt-priority P`` the graph's processes get the car graph's memory settings
   (mlockall, gc.freeze: config/car/car_graph.yaml), and the monitor (the measuring node,
   which stamps each receipt with time.time() in its callback) runs at SCHED_FIFO P + 1, so
   its own scheduling can neither make nor hide latency on a loaded machine.
   The deployed graph's figures: ``--live-view`` (the car's live_view node and one Foxglove
   client, ``test/ros/foxglove_ws_client.py`` in a process of its own, subscribed to every
   channel it advertises for the whole run: the messages it received are reported),
   ``--cpu-hog N`` (N busy loops at normal priority, started once the graph is up and
   stopped by PID when the simulator ends: a desk-side load the car side must ride out; the
   floor is measured without it, so the target compares the loaded graph with the machine's
   unloaded middleware), ``--rt-only`` (no normal-priority graph run), ``--skip-lockstep``.
3. Lockstep speed: simulated seconds per wall second of a lockstep ride (the
   simulator's own figure), as a multiple of real time, and CPU per period.

Targets: no late sample, p99 <= 2x the floor's p99, car-side CPU <= 2 ms per period,
lockstep >= 3x real time.
All traffic stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="baja-bench-roslog-"))

from baja_control.graph.car_graph import load_car_graph  # noqa: E402
from baja_sim.desk_graph.bringup import GraphProcesses, GraphRun  # noqa: E402
from baja_sim.process_group import ProcessGroup  # noqa: E402

RELAY = r"""
import sys, time, json, rclpy
from std_msgs.msg import Header
from rclpy.qos import QoSProfile, ReliabilityPolicy
role, arg = sys.argv[1], sys.argv[2]
rclpy.init(); n = rclpy.create_node("floor_" + role)
q = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
if role == "source":
    pub = n.create_publisher(Header, "floor/a", q)
    while n.count_subscribers("floor/a") < 2: rclpy.spin_once(n, timeout_sec=0.05)
    time.sleep(1.0)
    count, t_next = int(arg), time.monotonic()
    for i in range(count):
        h = Header(); h.frame_id = str(i); pub.publish(h)
        t_next += 0.01; time.sleep(max(0.0, t_next - time.monotonic()))
    time.sleep(1.0)
elif role in ("relay1", "relay2"):
    src, dst = ("floor/a", "floor/b") if role == "relay1" else ("floor/b", "floor/c")
    pub = n.create_publisher(Header, dst, q)
    n.create_subscription(Header, src, pub.publish, q)
    rclpy.spin(n)
else:
    out = open(arg, "w")
    n.create_subscription(Header, "floor/a", lambda m: out.write(json.dumps(["a", m.frame_id, time.time()]) + "\n"), q)
    n.create_subscription(Header, "floor/c", lambda m: out.write(json.dumps(["c", m.frame_id, time.time()]) + "\n"), q)
    try:
        rclpy.spin(n)
    finally:
        out.close()
"""


# Machine-pause witness: one thread per CPU, pinned, at SCHED_FIFO 99, sleeping 1 ms at a
# time; a wake-up more than 5 ms late means that CPU ran nothing of ours for that long
# (the hypervisor did not run the virtual CPU, or the kernel held it): no process of the
# graph, whatever its priority, could have run then. Each such gap: wall time at its end
# [s], length [s], CPU.
PAUSE_WITNESS = r"""
import os, sys, time
cpu, out_path, seconds = int(sys.argv[1]), sys.argv[2], float(sys.argv[3])
os.sched_setaffinity(0, {cpu})
try:
    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(99))
except PermissionError:
    pass
out = open(out_path, "w")
end = time.monotonic() + seconds
prev = time.monotonic()
while prev < end:
    time.sleep(0.001)
    now = time.monotonic()
    if now - prev > 0.005:
        out.write(f"{time.time():.6f} {now - prev:.6f} {cpu}\n")
        out.flush()
    prev = now
"""


# One Foxglove client of the live view, in a process of its own: subscribes to every channel
# the server advertises (as they appear) and counts the messages per topic until its deadline,
# rewriting its JSON record every second (the bench stops it by PID).
LIVE_CLIENT = r"""
import importlib.util, json, os, sys, time
path, port, out_path, seconds = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
spec = importlib.util.spec_from_file_location("foxglove_ws_client", path)
fx = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = fx
spec.loader.exec_module(fx)
client = fx.FoxgloveClient("127.0.0.1", port, timeout_s=20.0)
topic_of, counts, nbytes = {}, {}, 0
t_first = t_last = None
end = time.monotonic() + seconds
while time.monotonic() < end:
    for cid, ch in list(client.channels.items()):
        if cid not in {c for c, _t in topic_of.values()}:
            sub = len(topic_of) + 1
            topic_of[sub] = (cid, ch["topic"])
            client.subscribe(sub, cid)
    for m in client.collect(1.0):
        topic = topic_of.get(m.subscription_id, (0, "?"))[1]
        counts[topic] = counts.get(topic, 0) + 1
        nbytes += len(m.payload)
        t_last = time.monotonic()
        t_first = t_first or t_last
    tmp = out_path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump({"channels": len(topic_of), "messages": sum(counts.values()), "payload_bytes": nbytes,
                   "span_s": (t_last - t_first) if t_first else 0.0, "by_topic": counts}, fh)
    os.replace(tmp, out_path)
client.close()
"""
HOG = "while True: pass"


def start_live_view(group, work: Path, seconds: float):
    """The live_view node (127.0.0.1, an ephemeral port) and one client subscribed to all of it:
    (the client's JSON record (see LIVE_CLIENT), the node's process)."""
    proc = group.python("live_view", ["-m", "baja_control.nodes.live_view", "--ros-args", "-p", "port:=0"])
    deadline = time.monotonic() + 120.0
    while not (m := re.search(r"live view on ws://127\.0\.0\.1:(\d+)", group.log("live_view"))):
        if proc.poll() is not None or time.monotonic() > deadline:
            raise SystemExit(f"live_view did not start: {group.log('live_view')[-2000:]}")
        time.sleep(0.1)
    script = work / "live_client.py"
    script.write_text(LIVE_CLIENT)
    out = work / "live_client.json"
    client = REPO / "test" / "ros" / "foxglove_ws_client.py"
    group.python("live_client", [str(script), str(client), m.group(1), str(out), str(seconds)])
    return out, proc


def start_pause_witnesses(group, work: Path, seconds: float) -> list[Path]:
    script = work / "pause_witness.py"
    script.write_text(PAUSE_WITNESS)
    outs = []
    for cpu in sorted(os.sched_getaffinity(0)):
        outs.append(work / f"pauses_cpu{cpu}.txt")
        group.python(f"pause_witness_{cpu}", [str(script), str(cpu), str(outs[-1]), str(seconds)])
    return outs


def read_pauses(paths: list[Path]) -> list[tuple[float, float, int]]:
    rows = []
    for p in paths:
        if p.exists():
            for line in p.read_text().splitlines():
                t, gap, cpu = line.split()
                rows.append((float(t), float(gap), int(cpu)))
    return sorted(rows)


def stats_ms(lat: np.ndarray) -> dict[str, float]:
    return {
        "p50_ms": float(np.percentile(lat, 50) * 1e3),
        "p99_ms": float(np.percentile(lat, 99) * 1e3),
        "max_ms": float(lat.max() * 1e3),
    }


def floor(seconds: float, work: Path) -> dict[str, float]:
    script = work / "relay.py"
    script.write_text(RELAY)
    out = work / "floor.jsonl"
    n = int(seconds * 100)
    with ProcessGroup(work / "floor_logs") as g:
        g.python("sink", [str(script), "sink", str(out)])
        g.python("relay2", [str(script), "relay2", "-"])
        g.python("relay1", [str(script), "relay1", "-"])
        src = g.python("source", [str(script), "source", str(n)])
        src.wait(timeout=seconds + 120)
        time.sleep(0.5)
    a, c = {}, {}
    for line in out.read_text().splitlines():
        try:
            kind, i, t = json.loads(line)
        except json.JSONDecodeError:
            continue
        (a if kind == "a" else c)[i] = t
    lat = np.array([c[i] - a[i] for i in a if i in c])
    return {**stats_ms(lat), "samples": len(a), "lost": len(a) - len(lat)}


def _cpu_sampler(graph, handles: dict):
    """Latest user+system CPU seconds per process (sampled while the run goes on)."""
    import psutil

    cpu: dict[str, float] = {}
    for n, h in handles.items():
        try:
            t = h.cpu_times()
            cpu[n] = t.user + t.system
        except psutil.Error:
            pass
    return cpu


def _steal_jiffies() -> int:
    """The machine's CPU steal time so far (/proc/stat, all CPUs): time the hypervisor gave
    this VM's virtual CPUs to someone else."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()
        return int(fields[8])
    except (OSError, IndexError, ValueError):
        return 0


def _bag_receipts(bag: Path) -> dict[str, dict[int, int]]:
    """Per topic: header stamp [ns] -> the recorder's receipt [ns] (the middleware's reception
    time) of the first message with that stamp; damper_current: nominal commands only.
    Read from the raw CDR (every graph message starts with a std_msgs/Header)."""
    import struct

    from mcap.reader import make_reader

    want = {"/sim/truth_block": "truth_block", "/sensors/daq": "daq", "/control/damper_current": "current"}
    out: dict[str, dict[int, int]] = {v: {} for v in want.values()}
    cur_schema = None
    for path in sorted(bag.glob("*.mcap")):
        with open(path, "rb") as fh:
            for _schema, channel, message in make_reader(fh).iter_messages():
                key = want.get(channel.topic)
                if key is None:
                    continue
                if key == "current":
                    if cur_schema is None:
                        from baja_control.recording.typestore import typestore

                        cur_schema = typestore()
                    msg = cur_schema.deserialize_cdr(message.data, "baja_msgs/msg/DamperCurrentCommand")
                    if int(msg.failsafe_state) != 0:
                        continue
                sec, nsec = struct.unpack_from("<iI", message.data, 4)
                out[key].setdefault(sec * 10**9 + nsec, message.log_time)
    return out


def late_breakdown(bag: Path, late_stamps_s: list[float], watchdog_s: float) -> dict[str, object]:
    """Where each late sample lost its time, from the bag: 'sensor sample already stale' if
    sensors/daq reached the recorder more than the watchdog after its stamp (the simulator
    or the sensor emulator paused: desk side), else 'control path' (the sample was in time,
    its nominal answer was not)."""
    rec = _bag_receipts(bag)
    wd_ns = int(watchdog_s * 1e9)
    upstream, control, rows = 0, 0, []
    keys = np.array(sorted(rec["daq"]), dtype=np.int64)
    for s in late_stamps_s:
        st = int(round(s * 1e9))
        # the monitor's float stamp is within 1 us of the header's
        j = int(np.searchsorted(keys, st))
        near = [int(keys[i]) for i in (j - 1, j) if 0 <= i < len(keys)]
        key = min(near, key=lambda k: abs(k - st)) if near else None
        if key is None or abs(key - st) > 1000:
            rows.append({"stamp_s": s, "where": "not in the bag"})
            continue
        ages = {k: (rec[k][key] - key) * 1e-6 if key in rec[k] else None for k in rec}
        where = "sensor sample already stale" if ages["daq"] > wd_ns * 1e-6 else "control path"
        upstream += where != "control path"
        control += where == "control path"
        rows.append({"stamp_s": s, "where": where, "age_at_receipt_ms": ages})
    return {"sensor_sample_already_stale": upstream, "control_path": control, "samples": rows[:20]}


def graph_latency(
    seconds: float,
    work: Path,
    watchdog_s: float = 0.035,
    rt_priority: int = 0,
    source_rt_priority: int = 0,
    live_view: bool = False,
    cpu_hogs: int = 0,
) -> dict[str, float]:
    import psutil

    mon = work / "monitor.jsonl"
    # The simulator starts only when the monitor hears the samples and the commands too (else
    # its own discovery would count as late answers).
    req = work / "with_monitor.yaml"
    req.write_text(
        "/**/vehicle_simulator:\n  ros__parameters:\n    sim:\n      required_subscribers: "
        "['sim/truth_block:2', 'sim/state:1', 'sensors/daq:3', 'control/force_demand:3', "
        "'control/damper_current:3']\n"
    )
    run = GraphRun(
        bag=work / f"rt_bag{rt_priority}",
        scenario="ride",
        mode="realtime",
        duration_s=seconds + 5.0,
        rt_priority=rt_priority,
        source_rt_priority=source_rt_priority,
        extra_params=(req,),
    )
    cpu: dict[str, float] = {}
    base: dict[str, float] | None = None
    steal = [0, 0]
    run_dir = work / f"rt_run{rt_priority}"
    hogs: list = []
    hog_cpu = 0.0
    live_file = live_proc = None
    # the real-time run as deployed: the car graph's memory settings (mlockall, gc.freeze) for
    # its processes (config/car/car_graph.yaml), inherited through the environment
    memory = load_car_graph().memory.env() if rt_priority else {}
    saved = {k: os.environ.get(k) for k in memory}
    os.environ.update(memory)
    with GraphProcesses(run, run_dir) as graph:
        monitor = ["-m", "baja_sim.sim_nodes.monitor", str(mon), str(seconds + 200)]
        if rt_priority:  # the instrument above the control stack (see the module doc)
            graph.group.start("monitor", ["chrt", "-f", str(min(rt_priority + 1, 98)), sys.executable, *monitor])
        else:
            graph.group.python("monitor", monitor)
        witness_files = start_pause_witnesses(graph.group, run_dir, seconds + 120)
        if live_view:
            live_file, live_proc = start_live_view(graph.group, run_dir, seconds + 120)
        graph.start()
        handles = {n: psutil.Process(p.pid) for n, p in graph.procs.items()}
        if live_proc is not None:
            handles["live_view"] = psutil.Process(live_proc.pid)
        for i in range(cpu_hogs):  # normal priority, inherited from this process
            hogs.append(graph.group.python(f"cpu_hog_{i}", ["-c", HOG]))
        hog_handles = [psutil.Process(h.pid) for h in hogs]
        t_hogs = time.monotonic()
        sim = graph.procs["vehicle_simulator"]
        t_run = None
        while sim.poll() is None:
            cpu.update(_cpu_sampler(graph, handles))
            if base is None and "running ride" in graph.log("vehicle_simulator"):
                base, t_run = dict(cpu), time.monotonic()  # start-up (imports, discovery) is not a cycle cost
                steal[0] = _steal_jiffies()
            if hog_handles:
                hog_cpu = sum(_cpu_sampler(graph, {str(k): h for k, h in enumerate(hog_handles)}).values())
            time.sleep(0.2)
        t_end = time.monotonic()
        steal[1] = _steal_jiffies()
        for h in hogs:
            ProcessGroup.stop(h)  # by PID
        hog_share = hog_cpu / max((t_end - t_hogs) * max(len(hogs), 1), 1e-9)
        time.sleep(0.5)
        graph.stop_all()
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v
    from baja_sim.sim_nodes.monitor import read_log

    sample, cur, failsafe_stamps = {}, {}, []
    for r in read_log(str(mon)):
        if r["topic"] in ("sample", "suspension"):
            sample.setdefault(r["stamp"], r["recv"])
        elif r["topic"] == "current":
            if r["state"] == 0:
                cur.setdefault(r["stamp"], r["recv"])
            else:
                failsafe_stamps.append(r["stamp"])
    # fail-safe commands while samples came in (before the first sample, from its activation,
    # and after the last, the watchdog rightly commands the fail-safe)
    first, last = (min(sample), max(sample)) if sample else (0.0, 0.0)
    failsafe = sum(1 for s_ in failsafe_stamps if first <= s_ <= last)
    lat = np.array([cur[s] - sample[s] for s in sample if s in cur])
    late_stamps = [s for s in sample if s not in cur or cur[s] - sample[s] > watchdog_s]
    late = len(late_stamps)
    breakdown = late_breakdown(run.bag, late_stamps, watchdog_s) if late_stamps else {}
    pauses = [p for p in read_pauses(witness_files) if sample and min(sample) <= p[0] <= max(sample) + 1.0]
    # a late sample is "during a machine pause" if a witnessed pause of >= 10 ms ended
    # between its stamp and its stamp + 2 watchdog periods (the pause held up its answer)
    big = [p for p in pauses if p[1] >= 0.010]
    during = sum(1 for s_ in late_stamps if any(s_ - 0.010 <= t <= s_ + 2 * watchdog_s for t, _g, _c in big))
    periods = max((t_end - (t_run or t_end)) / 0.01, 1.0)
    base = base or {}
    per_period = {n: 1e3 * (c - base.get(n, 0.0)) / periods for n, c in cpu.items()}
    return {
        **stats_ms(lat),
        "samples": len(sample),
        "late": late,
        "late_breakdown": breakdown,
        "machine_pauses": {
            "over_5ms": len(pauses),
            "over_10ms": len(big),
            "longest_ms": 1e3 * max((g for _t, g, _c in pauses), default=0.0),
            "late_samples_during_a_pause": during,
            "pauses_over_10ms": big[:20],
        },
        "steal_s": (steal[1] - steal[0]) / os.sysconf("SC_CLK_TCK"),
        "failsafe_commands": failsafe,
        "duration_s": (max(sample) - min(sample)) if sample else 0.0,
        "cpu_ms_per_period": per_period,
        "car_side_cpu_ms_per_period": per_period.get("control_stack", 0.0) + per_period.get("recorder", 0.0),
        "cpu_hogs": len(hogs),
        "cpu_hog_share": hog_share if hogs else 0.0,
        "live_view_client": json.loads(live_file.read_text()) if live_file is not None and live_file.exists() else None,
        "load_average": os.getloadavg(),
    }


def lockstep_speed(seconds: float, work: Path) -> tuple[float, dict[str, float]]:
    """The simulator's real-time factor, and each node's CPU time per 10 ms control
    period (user + system, sampled until it exits: a figure the machine's load
    barely changes, unlike the wall-clock speed)."""
    import psutil

    run = GraphRun(bag=work / "ls_bag", scenario="ride", mode="lockstep", duration_s=seconds)
    cpu: dict[str, float] = {}
    base: dict[str, float] | None = None
    with GraphProcesses(run, work / "ls_run") as graph:
        graph.start()
        handles = {n: psutil.Process(p.pid) for n, p in graph.procs.items()}
        sim = graph.procs["vehicle_simulator"]
        while sim.poll() is None:
            cpu.update(_cpu_sampler(graph, handles))
            if base is None and "running ride" in graph.log("vehicle_simulator"):
                base = dict(cpu)  # start-up (imports, numba cache, discovery) is not a cycle cost
            time.sleep(0.05)
        graph.stop_all()
        log = graph.log("vehicle_simulator")
    m = re.search(r"\(([0-9.]+)x real time\)", log)
    periods = seconds / 0.01
    base = base or {}
    return (float(m.group(1)) if m else float("nan")), {
        n: 1e3 * (c - base.get(n, 0.0)) / periods for n, c in cpu.items()
    }


def print_late(g: dict) -> None:
    """Where a real-time run's late samples lost their time, and the machine's own pauses."""
    if g["late"]:
        b = g["late_breakdown"]
        print(
            f"  late samples: {b.get('sensor_sample_already_stale', 0)} reached the controller already older than "
            f"the watchdog (simulator/emulator pause), {b.get('control_path', 0)} lost their time in the "
            f"control path; CPU steal during the run {g['steal_s']:.2f} s"
        )
    mp = g["machine_pauses"]
    print(
        f"  machine pauses seen by a SCHED_FIFO 99 witness per CPU: {mp['over_5ms']} over 5 ms, {mp['over_10ms']} "
        f"over 10 ms, longest {mp['longest_ms']:.1f} ms; late samples during such a pause: "
        f"{mp['late_samples_during_a_pause']} of {g['late']}"
    )


def print_graph(label: str, g: dict, fl: dict) -> None:
    print(
        f"{label} sensor -> current ({g['samples']} samples over {g['duration_s']:.0f} s): p50 {g['p50_ms']:.2f} ms, "
        f"p99 {g['p99_ms']:.2f} ms ({g['p99_ms'] / fl['p99_ms']:.2f}x the floor's p99, target <= 2x), max "
        f"{g['max_ms']:.2f} ms, late (after the watchdog) {g['late']} (target 0), fail-safe commands "
        f"{g['failsafe_commands']}"
    )
    print_late(g)
    print(
        "  CPU per 10 ms period: "
        + ", ".join(f"{n} {ms:.2f} ms" for n, ms in g["cpu_ms_per_period"].items())
        + f"; car side (control stack + recorder) {g['car_side_cpu_ms_per_period']:.2f} ms (target <= 2 ms)"
    )
    if g["cpu_hogs"]:
        hog = f"{g['cpu_hogs']} busy loops at normal priority, {g['cpu_hog_share']:.0%} of a CPU each"
        print(f"  desk-side CPU hog: {hog}")
    live = g.get("live_view_client")
    if live is not None:
        rate = live["messages"] / live["span_s"] if live["span_s"] else 0.0
        print(
            f"  live view client: {live['channels']} channels subscribed, {live['messages']} messages "
            f"({rate:.0f}/s), {live['payload_bytes'] / 1e6:.1f} MB"
        )
    la = g["load_average"]
    print(f"  load average at the end: {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="real-time measurement length [s]")
    ap.add_argument("--lockstep-seconds", type=float, default=20.0)
    ap.add_argument("--lockstep-only", action="store_true", help="skip the floor and the real-time run")
    ap.add_argument("--skip-lockstep", action="store_true", help="no lockstep run")
    ap.add_argument(
        "--rt-priority",
        type=int,
        default=0,
        help="also run the real-time graph with the control stack at this SCHED_FIFO priority",
    )
    ap.add_argument(
        "--source-rt-priority",
        type=int,
        default=0,
        help="... and, in that run, the simulator and sensor emulator (the sensors' stand-ins) at this "
        "one (a hardware-in-the-loop rig)",
    )
    ap.add_argument("--rt-only", action="store_true", help="only the --rt-priority graph run (no normal-priority one)")
    ap.add_argument("--live-view", action="store_true", help="live_view and one client subscribed to all of it")
    ap.add_argument("--cpu-hog", type=int, default=0, metavar="N", help="N busy loops at normal priority (0..8)")
    args = ap.parse_args()
    if not 0 <= args.cpu_hog <= 8:
        ap.error(f"--cpu-hog {args.cpu_hog}: expected 0..8 busy loops")
    if args.rt_only and not args.rt_priority:
        ap.error("--rt-only needs --rt-priority P")
    if args.skip_lockstep and args.lockstep_only:
        ap.error("--skip-lockstep and --lockstep-only exclude each other")
    extra = {"live_view": args.live_view, "cpu_hogs": args.cpu_hog}
    speed, cpu, gr, grt = float("nan"), {}, None, None
    with tempfile.TemporaryDirectory(prefix="baja-bench-graph-") as tmp:
        work = Path(tmp)
        if not args.skip_lockstep:
            speed, cpu = lockstep_speed(args.lockstep_seconds, work)
        if args.lockstep_only:
            print(
                f"lockstep speed: {speed:.2f}x real time; CPU per period: "
                + ", ".join(f"{n} {ms:.2f} ms" for n, ms in cpu.items())
            )
            return 0
        fl = floor(args.seconds, work)
        if not args.rt_only:
            gr = graph_latency(args.seconds, work, **extra)
        if args.rt_priority:
            grt = graph_latency(
                args.seconds,
                work,
                rt_priority=args.rt_priority,
                source_rt_priority=args.source_rt_priority,
                **extra,
            )
    print(
        f"floor (bare 2-hop rclpy relay, 100 Hz, {fl['samples']} msgs, no CPU hog): p50 {fl['p50_ms']:.2f} ms, "
        f"p99 {fl['p99_ms']:.2f} ms, max {fl['max_ms']:.2f} ms, lost {fl['lost']}"
    )
    if gr is not None:
        print_graph("graph, normal priority:", gr, fl)
    if grt is not None:
        sources = f", simulator and emulator at {args.source_rt_priority}" if args.source_rt_priority else ""
        print_graph(f"graph, control stack at SCHED_FIFO {args.rt_priority}{sources}:", grt, fl)
    if not args.skip_lockstep:
        print(f"lockstep speed: {speed:.2f}x real time (target >= 3x)")
        print(
            "lockstep CPU per 10 ms control period (start-up excluded): "
            + ", ".join(f"{n} {ms:.2f} ms" for n, ms in cpu.items())
            + f"; total {sum(cpu.values()):.2f} ms"
        )
    print(
        json.dumps(
            {"floor": fl, "graph": gr, "graph_rt": grt, "lockstep_x_realtime": speed, "lockstep_cpu_ms_per_period": cpu}
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
