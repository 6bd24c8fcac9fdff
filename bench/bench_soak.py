"""Soak of the car graph with scheduled faults: ``baja car run --hardware-sim --restart`` (every
car process its own OS process, the simulated board and logger on loopback virtual CAN) for
``--minutes``, with the faults below spread evenly after the bring-up, each once.

    python bench/bench_soak.py --minutes 30 [--out DIR] [--bag bags/samples/synthetic_bump] [--json]
        [--faults NAME,...]

Faults: ``bus_off`` (a bus-off error frame on the board's bus, its frames dropped for 1 s,
then "restarted"), ``board_unplugged`` (the board neither sends nor receives for 2 s),
``logger_silent`` (no logger frames for 2 s), ``control_stack_killed`` (SIGKILL; required:
the runner restarts the graph, as the unit's Restart=always does), ``recorder_killed``
(SIGKILL; respawned: control goes on, the new start writes the next bag part),
``clock_step`` / ``clock_step_back`` (the logger's free-running clock, the source of the
samples' time, jumps +2 s / -2 s), ``computer_clock_step`` / ``computer_clock_step_back``
(the car computer's own system clock jumps +2 s / -2 s, as chrony/NTP or a GPS fix steps it:
the car processes and the rig's CAN hub run with their system clock an offset ahead of this
machine's, read from a file the soak rewrites (libfaketime,
:mod:`baja_sim.desk_graph.computer_clock`); their monotonic clocks, and the simulated logger
and board, are untouched; only when one of these faults is selected, since libfaketime reads
the file at every read of the system clock: measured here +30..40 ms of CPU per second in each
car process, about +50 %; this machine's clock is never touched; the row notes the bridge's
report of the step), ``disk_full``
(the bags are written to a tmpfs of their own, mounted for the soak when this process may
mount (root) and unmounted after; a filler file takes its free space for 3 s; without the
mount the row says "not run").

With ``--realtime auto`` the simulated hardware and the probe run at SCHED_FIFO 60, above
the car's processes and on the CPUs they are not pinned to (``--rig-rt-priority``): the
board, the logger and the bus of a real car are not late because its computer is busy, nor
do they take its CPU, and neither may the instrument. A fault made through the hub counts
from the moment the rig applied it (its record).

Per fault, from the rig's record (every command frame the board accepted) and a probe on the
command path (``baja_sim.testing.command_probe``: the damper controller's fail-safe state on
``control/damper_current``, the driver's state on ``damper/feedback``), all on the machine's
monotonic clock: time to the fail-safe (from the fault to the first board frame commanding the
fail-safe after the controller or the driver decided it, a mode-SAFE frame, or the board's own
time-out, whichever first; target <= 50 ms; a 0 A frame alone says nothing, the drive commands
0 A on every corner much of the time), time to recover (the first nominal command with the
driver OK after the fault ended), what was lost (the longest span without one), and the exit
codes the runner saw. The recorder's rows add its down window (from the fault to its next
start) and the bag parts written. A fault the graph did not recover from before the next one says "not
recovered". The controller's fail-safe episodes outside the fault windows are counted too (a
trip the graph makes by itself, e.g. a stale demand on a loaded machine).

``--faults`` runs only the named faults (in the order above), spread over the soak the same way.
Reuse a finished run: ``python bench/bench_soak.py --analyse DIR``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from baja_control.graph.car_graph import load_car_graph
from baja_sim.desk_graph.car_run import outside_cpus, realtime_allowed
from baja_sim.desk_graph.computer_clock import set_offset
from baja_sim.hardware.can_hub import send_fault
from baja_sim.process_group import ProcessGroup, ros_env

REPO = Path(__file__).resolve().parents[1]
FAULTS = (
    ("bus_off", [["busoff", "can0", "on"]], [["busoff", "can0", "off"]], 1.0),
    ("board_unplugged", [["detach", "can0", "on"]], [["detach", "can0", "off"]], 2.0),
    ("logger_silent", [["logger_silent", "on"]], [["logger_silent", "off"]], 2.0),
    ("clock_step", [["clock_step", "2.0"]], [], 0.0),
    ("clock_step_back", [["clock_step", "-2.0"]], [], 0.0),
    ("computer_clock_step", "computer_clock", [], 0.0),
    ("computer_clock_step_back", "computer_clock", [], 0.0),
    ("control_stack_killed", "control_stack", [], 0.0),
    ("recorder_killed", "recorder", [], 0.0),
    ("disk_full", "disk", [], 3.0),
)
TARGET_FAILSAFE_MS = 50.0
#: The car computer's clock steps [s] (see the module doc).
COMPUTER_CLOCK_STEPS = {"computer_clock_step": 2.0, "computer_clock_step_back": -2.0}
#: The simulated hardware (board, logger, bus) and the probe at SCHED_FIFO above the car's
#: processes (50, config/car/car_graph.yaml): real hardware is not late because the vehicle
#: computer is busy, and the instrument must not be late either (its receive times are the
#: decisions' and recoveries' times).
RIG_RT_PRIORITY = 60
LEVELS = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}
#: Distinct /diagnostics lines kept per fault.
MAX_DIAGNOSTICS = 8
#: How long after a fault's end its fail-safe decision is still looked for [s].
DECIDE_S = 2.0


def select_faults(names: str | None) -> list[tuple]:
    """The faults named in ``names`` (comma-separated; None: all), in FAULTS order; SystemExit
    with one line for an unknown name."""
    if names is None:
        return list(FAULTS)
    wanted = [n.strip() for n in names.split(",") if n.strip()]
    known = [f[0] for f in FAULTS]
    unknown = [n for n in wanted if n not in known]
    if unknown or not wanted:
        raise SystemExit(f"error: --faults: {','.join(unknown) or repr(names)}; expected names from {', '.join(known)}")
    return [f for f in FAULTS if f[0] in wanted]


def initial_clock_offset(faults: list[tuple]) -> float:
    """The car computer's starting clock offset [s]: the smallest that keeps every offset of the
    selected steps >= 0 (computer_clock's offsets are never negative)."""
    offset = low = 0.0
    for name, *_rest in faults:
        offset += COMPUTER_CLOCK_STEPS.get(name, 0.0)
        low = min(low, offset)
    return max(0.0, -low)


def rows(path: Path) -> list[dict]:
    """The complete records of a JSON-lines file being written."""
    from baja_sim.testing.runner_watch import jsonl_rows

    return jsonl_rows(path)


def failsafe(r: dict) -> bool:
    return r["mode"] == 0 or all(a == 0.0 for a in r["a"])


def ok_commands(cmds: list[dict], fbs: list[dict]) -> list[tuple[float, bool]]:
    """Each controller command's time and whether it was nominal with the driver OK (the driver's
    newest state before it): what reaches the board as the controller's current."""
    out, k, state = [], 0, 0
    for r in cmds:
        while k < len(fbs) and fbs[k]["t"] <= r["t"]:
            state = fbs[k]["st"]
            k += 1
        out.append((r["t"], r["fs"] == 0 and state == 0))
    return out


def background(probe: list[dict], marks: list, minutes: float, rig: list[dict] | None = None) -> dict:
    """Fail-safe episodes outside the fault windows (from each fault to 20 s after it: a
    restarted graph's bring-up): the controller's (any state), the driver's (leaving OK) and
    the board's own time-outs: the rate of the graph's own trips."""
    windows = [(a - 0.5, b + 20.0) for _n, a, b in marks]

    def outside(t: float) -> bool:
        return not any(a <= t <= b for a, b in windows)

    n = drv = 0
    prev = {"cmd": 0, "fb": 0}
    for r in probe:
        if r["k"] not in prev:
            continue
        state = r["fs"] if r["k"] == "cmd" else r["st"]
        if state != 0 and prev[r["k"]] == 0 and outside(r["t"]):
            if r["k"] == "cmd":
                n += 1
            else:
                drv += 1
        prev[r["k"]] = state
    board = sum(1 for r in rig or [] if r["ev"] == "board_timeout" and outside(r["t"]))
    per = max(minutes, 1e-9)
    return {
        "fault": "(none: background)",
        "episodes": n,
        "per_minute": round(n / per, 1),
        "driver_episodes": drv,
        "board_timeouts": board,
        "driver_per_minute": round(drv / per, 1),
        "board_per_minute": round(board / per, 1),
    }


def analyse(
    name: str, t0: float, t_end: float, t_next: float, rig: list[dict], events: list[dict], probe: list[dict]
) -> dict:
    """One fault's figures (see the module doc); every time on the machine's monotonic clock."""
    board = [r for r in rig if r["ev"] == "cmd" and t0 <= r["t"] < t_next]
    cmds = [r for r in probe if r["k"] == "cmd" and t0 - 1.0 <= r["t"] < t_next]
    fbs = [r for r in probe if r["k"] == "fb" and t0 - 1.0 <= r["t"] < t_next]
    # the decision: the controller's first fail-safe command, or the driver leaving OK, while
    # the fault lasts (and DECIDE_S after it: a clock step acts through the bridge's resync)
    horizon = min(t_end + DECIDE_S, t_next)
    decided = [r["t"] for r in cmds if t0 <= r["t"] < horizon and r["fs"] != 0][:1]
    decided += [r["t"] for r in fbs if t0 <= r["t"] < horizon and r["st"] != 0][:1]
    t_dec = min(decided) if decided else None
    # at the board: the first 0 A frame after the decision, a mode-SAFE frame (the driver's
    # close), or the board's own time-out, whichever first
    cands = [r["t"] for r in board if r["mode"] == 0 and r["t"] < horizon][:1]
    if t_dec is not None:
        cands += [r["t"] for r in board if r["t"] >= t_dec and failsafe(r)][:1]
    timeouts = [r["t"] for r in rig if r["ev"] == "board_timeout" and t0 <= r["t"] < horizon][:1]
    cands += timeouts
    t_fs = min(cands) if cands else None
    # recovered: the first nominal command after the fault ended (and after the runner stopped
    # the old graph, when a required exit restarted it) with the driver OK
    since = t_end if t_dec is None else max(t_end, t_dec)
    restarts = [e["t"] for e in events if e["ev"] == "start" and t0 < e["t"] < t_next]
    stops = [e["t"] for e in events if e["ev"] == "stop" and t0 <= e["t"] < min(restarts, default=t0)]
    if stops:
        since = max(since, max(stops))
    t_back = None
    for r in cmds:
        if r["t"] > since and r["fs"] == 0:
            before = [f["st"] for f in fbs if f["t"] <= r["t"]]
            if not before or before[-1] == 0:
                t_back = r["t"]
                break
    nominal = [t for t, ok in ok_commands(cmds, fbs) if ok and t <= (t_back if t_back is not None else t_next)]
    nominal = [t for t in nominal if t >= max([x for x in nominal if x < t0], default=t0)]
    lost = max((b - a for a, b in itertools.pairwise(nominal)), default=0.0) if t_back is not None else None
    until = t_back if t_back is not None else t_next
    exits = [f"{e['process']}:{e['code']}" for e in events if e["ev"] == "exit" and t0 - 0.1 <= e["t"] <= until]
    interrupted = t_dec is not None or bool(timeouts)
    diags, shown = [], set()
    for r in probe:  # what /diagnostics said while the fault and its recovery lasted (WARN, ERROR)
        if r["k"] == "diag" and t0 - 0.05 <= r["t"] <= until + 0.5 and r["l"] > 0:
            key = (r["n"], r["l"], r["m"][:60])
            if key not in shown:
                shown.add(key)
                diags.append(f"{r['n']}: {LEVELS.get(r['l'], r['l'])} {r['m'][:100]}")
    return {
        "fault": name,
        "failsafe_ms": None if t_fs is None or not interrupted else round((t_fs - t0) * 1e3, 1),
        "failsafe_by": "none (not interrupted)"
        if not interrupted
        else ("board timeout" if t_fs in timeouts else "driver frame"),
        "recover_s": None if t_back is None else round(max(t_back - t_end, 0.0), 3),
        "lost_s": None if lost is None else round(lost, 3),
        "fault_window_s": round(t_end - t0, 3),
        "exits": exits,
        "diagnostics": diags[:MAX_DIAGNOSTICS],
    }


HUB_FAULTS = {name: (on, off) for name, on, off, _hold in FAULTS if isinstance(on, list)}


def align_to_rig(marks: list, rig: list[dict]) -> list:
    """A fault made through the hub starts when the rig applied it (its record's ``fault`` row),
    not when this process asked: the ask may wait for a CPU on a loaded machine."""
    applied = [r for r in rig if r["ev"] == "fault"]
    out = []
    for name, t0, t_end in marks:
        if name in HUB_FAULTS:
            on, off = HUB_FAULTS[name]
            t_on = [r["t"] for r in applied if r["words"] == on[0] and t0 - 0.01 <= r["t"] <= t0 + 5.0][:1]
            t_off = [r["t"] for r in applied if off and r["words"] == off[0] and t0 <= r["t"] <= t_end + 5.0][:1]
            if t_on:
                t0 = t_on[0]
                t_end = t_off[0] if t_off else max(t_end, t0)
        out.append((name, t0, t_end))
    return out


def bridge_clock_note(out: Path, step_s: float) -> str:
    """What the sensor bridge's logs say of a computer clock step of ``step_s`` [s]: its report
    of the step, and whether it measured the logger's offset again."""
    text = " ".join(p.read_text(errors="replace") for p in sorted((out / "logs").glob("daq_bridge*.log")))
    seen = [x.split()[0] for x in text.split("system clock stepped ")[1:]]
    match = [x for x in seen if abs(float(x) - step_s) < 0.01]
    resync = text.count("offset measured again")
    said = f"daq_bridge: 'system clock stepped {match[0]} s'" if match else "daq_bridge: step not reported"
    return f"{said}; logger offset measured again {resync} time(s) in the soak"


def memory_status(probe: list[dict]) -> dict[str, dict[str, str]]:
    """Each /diagnostics status's newest memory values (memory_locked, memory_lock_error, gc_frozen)."""
    out: dict[str, dict[str, str]] = {}
    for r in probe:
        if r["k"] == "mem":
            out[r["n"]] = r["v"]
    return out


class LoadSamples:
    """The machine's 1-minute load average, noted once a minute while the soak runs."""

    def __init__(self) -> None:
        self.samples: list[float] = []
        self._next = time.monotonic()

    def note(self) -> None:
        if time.monotonic() >= self._next:
            self.samples.append(round(os.getloadavg()[0], 2))
            self._next += 60.0


def mount_tmpfs(path: Path, minutes: float) -> Path | None:
    """A tmpfs of its own for the bags (the recorder writes ~0.2 MB/s here, room for twice
    that); None if this process may not mount (not root, or a container without the right)."""
    if os.geteuid() != 0:
        return None
    path.mkdir(parents=True, exist_ok=False)
    size_mb = int(64 + 2 * 0.2 * 60 * minutes)
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size_mb}m,mode=0755", "tmpfs", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    if done.returncode != 0:
        path.rmdir()
        return None
    return path


def fill(path: Path) -> None:
    """Write ``path`` until the file system is full (ENOSPC)."""
    chunk = b"\0" * (1 << 20)
    with path.open("wb") as fh:
        try:
            while True:
                fh.write(chunk)
                fh.flush()
        except OSError:
            pass


def bag_parts(out: Path) -> list[str]:
    """The bag folders the run wrote (``run_001``, ``run_001.1``, ...: one per recorder start)."""
    listed = out / "tmpfs_bags.json"
    if listed.exists():
        return sorted(json.loads(listed.read_text()))
    bags = out / "bags"
    return sorted(p.name for p in bags.iterdir() if p.is_dir()) if bags.is_dir() else []


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--out", default=None, help="run directory (new); default: a new one under /tmp")
    ap.add_argument("--bag", default=str(REPO / "bags" / "samples" / "synthetic_bump"))
    ap.add_argument("--realtime", choices=("auto", "off"), default="auto")
    ap.add_argument(
        "--rig-rt-priority",
        type=int,
        default=RIG_RT_PRIORITY,
        help="SCHED_FIFO priority of the simulated hardware and of the probe with --realtime auto (0: normal)",
    )
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--faults", default=None, metavar="NAME,...", help="only these faults (default: all)")
    ap.add_argument("--analyse", default=None, metavar="DIR", help="only print the table of a finished soak's DIR")
    args = ap.parse_args(argv)
    if args.analyse:
        report(args, Path(args.analyse))
        return 0
    faults = select_faults(args.faults)
    out = Path(args.out) if args.out else Path(f"/tmp/baja_soak_{os.getpid()}")
    group = ProcessGroup(out.parent / f"{out.name}.logs")
    cmd = ["-m", "baja_sim.cli.main", "car", "run", args.bag, "--hardware-sim", "--out", str(out), "--restart"]
    clock: Path | None = None
    clock_offset = initial_clock_offset(faults)
    if any(f[0] in COMPUTER_CLOCK_STEPS for f in faults):
        clock = (out.parent / f"{out.name}.clock").absolute()
        set_offset(clock, clock_offset)
        cmd += ["--computer-clock", str(clock)]
    tmpfs = mount_tmpfs(out.parent / f"{out.name}.bags", args.minutes)
    if tmpfs is not None:
        cmd += ["--bag-dir", str(tmpfs)]
    marks: list = []
    load = LoadSamples()
    rig_rt = args.rig_rt_priority if args.realtime == "auto" else 0
    cmd += ["--realtime", args.realtime, "--rig-rt-priority", str(rig_rt)]
    proc = group.python("runner", cmd, env=ros_env())
    probe = [sys.executable, "-m", "baja_sim.testing.command_probe", "--out", str(out.parent / f"{out.name}.probe")]
    if rig_rt and not realtime_allowed():  # the instrument, as the hardware: above the car's processes, off its CPUs
        cpus = outside_cpus(load_car_graph())
        probe = [*(["taskset", "-c", ",".join(map(str, cpus))] if cpus else []), "chrt", "-f", str(rig_rt), *probe]
    group.start("probe", probe)
    ev_path = out / "events.jsonl"
    try:
        end = time.monotonic() + 300
        while not any(e["ev"] == "up" for e in rows(ev_path)):
            if proc.poll() is not None or time.monotonic() > end:
                print(f"error: the car graph did not come up:\n{group.log('runner')[-2000:]}", file=sys.stderr)
                return 1
            time.sleep(0.5)
        port = json.loads((out / "rig_ready.json").read_text())["port"]
        t_up = time.monotonic()
        span = args.minutes * 60.0
        slot = span / (len(faults) + 1)
        marks = []
        for i, (name, on, off, hold) in enumerate(faults):
            due = t_up + (i + 1) * slot
            while time.monotonic() < due:
                load.note()
                time.sleep(0.05)
            if on == "computer_clock" and clock is not None:
                clock_offset += COMPUTER_CLOCK_STEPS[name]
                t0 = time.monotonic()
                set_offset(clock, clock_offset)
                t_end = t0
            elif on == "disk":
                if tmpfs is None:
                    continue
                t0 = time.monotonic()
                filler = tmpfs / "filler"
                fill(filler)
                time.sleep(hold)
                filler.unlink()
                t_end = time.monotonic()
            elif isinstance(on, str):
                pid = [e["pid"] for e in rows(ev_path) if e["ev"] == "start" and e["process"] == on][-1]
                t0 = time.monotonic()
                os.kill(pid, signal.SIGKILL)
                t_end = t0
            else:
                t0 = time.monotonic()
                for w in on:
                    send_fault(port, w)
                time.sleep(hold)
                for w in off:
                    send_fault(port, w)
                t_end = time.monotonic()
            marks.append((name, t0, t_end))
            print(f"{name} at {t0 - t_up:.0f} s", file=sys.stderr, flush=True)
        while time.monotonic() < t_up + span:
            load.note()
            time.sleep(0.5)
    finally:
        group.close()  # SIGINT to the runner: every car process stopped by PID
        if tmpfs is not None:
            try:
                bags = {p.name: sum(f.stat().st_size for f in p.rglob("*") if f.is_file()) for p in tmpfs.iterdir()}
                if out.is_dir():
                    (out / "tmpfs_bags.json").write_text(json.dumps(bags))
            finally:
                subprocess.run(["umount", str(tmpfs)], check=False, timeout=60)  # only the mount made here
                tmpfs.rmdir()
    code = proc.returncode
    probe_file = out.parent / f"{out.name}.probe"
    if probe_file.exists():
        probe_file.replace(out / "probe.jsonl")
    (out / "faults.json").write_text(
        json.dumps(
            {
                "marks": marks,
                "runner_exit": code,
                "minutes": args.minutes,
                "faults": [f[0] for f in faults],
                "load_average_end": os.getloadavg(),
                "load_1min_samples": load.samples,
            }
        )
    )
    report(args, out)
    return 0


def report(args: argparse.Namespace, out: Path) -> None:
    """The table of a finished soak's run directory (its faults.json, rig and events records)."""
    saved = json.loads((out / "faults.json").read_text())
    marks, code = saved["marks"], saved["runner_exit"]
    rig, events, probe = rows(out / "rig.jsonl"), rows(out / "events.jsonl"), rows(out / "probe.jsonl")
    results = []
    # the last fault's window ends where the soak's final stop begins (the driver's mode-SAFE
    # frames on the way out are not the fault's)
    final_stop = max((e["t"] for e in events if e["ev"] == "stop"), default=float("inf"))
    marks = align_to_rig(marks, rig)
    for i, (name, t0, t_end) in enumerate(marks):
        t_next = marks[i + 1][1] if i + 1 < len(marks) else (final_stop if final_stop > t_end else float("inf"))
        results.append(analyse(name, t0, t_end, t_next, rig, events, probe))
    done = {r["fault"] for r in results}
    for i, r in enumerate(results):
        if r["fault"] in ("recorder_killed", "disk_full"):
            t0 = marks[i][1]
            back = [e["t"] for e in events if e["ev"] == "start" and e["process"] == "recorder" and e["t"] > t0][:1]
            r["recorder_down_s"] = round(back[0] - t0, 3) if back else None
            r["bag_parts"] = bag_parts(out)
            down = "not restarted" if not back else f"recorder down {back[0] - t0:.2f} s"
            r["note"] = f"{down}; bags {' '.join(r['bag_parts'])}"
        if r["fault"] == "disk_full":
            logs = " ".join(p.read_text(errors="replace") for p in (out / "logs").glob("recorder*.log"))
            exited = any(x.startswith("recorder:") for x in r["exits"])
            r["note"] = (
                ("recorder: ENOSPC reported" if "ENOSPC" in logs else "recorder: no error logged")
                + (", it exited" if exited else ", it did not exit (recording stopped at the fault?)")
                + f"; {r['note']}"
            )
            if (out / "tmpfs_bags.json").exists():
                r["bags_bytes"] = json.loads((out / "tmpfs_bags.json").read_text())
        if r["fault"] in COMPUTER_CLOCK_STEPS:
            r["note"] = bridge_clock_note(out, COMPUTER_CLOCK_STEPS[r["fault"]])
    if "disk_full" not in done and "disk_full" in saved.get("faults", [f[0] for f in FAULTS]):
        results.append(
            {
                "fault": "disk_full",
                "failsafe_ms": None,
                "recover_s": None,
                "lost_s": None,
                "exits": [],
                "note": "not run (no tmpfs: mounting needs root)",
            }
        )
    bg = background(probe, marks, float(saved.get("minutes", args.minutes)), rig)
    summary = {
        "memory": memory_status(probe),
        "load_average_end": saved.get("load_average_end"),
        "background_failsafe_episodes": bg,
        "minutes": saved.get("minutes", args.minutes),
        "runner_exit": code,
        "out": str(out),
        "faults": results,
        "target_failsafe_ms": TARGET_FAILSAFE_MS,
    }
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print(f"soak {summary['minutes']:g} min, runner exit {code}, run dir {out}")
        if any(f in COMPUTER_CLOCK_STEPS for f in saved.get("faults", [])):
            print("the car processes ran with libfaketime (the computer clock steps): more CPU per process")
        print(
            f"outside the faults: {bg['episodes']} fail-safe episodes of the controller "
            f"({bg['per_minute']}/min of soak; stale demands on this machine), {bg['driver_episodes']} of the driver "
            f"({bg['driver_per_minute']}/min), {bg['board_timeouts']} board time-outs ({bg['board_per_minute']}/min)"
        )
        print(f"{'fault':22} {'fail-safe ms':>12} {'by':14} {'recover s':>10} {'lost s':>8}  exits")
        for r in results:
            fs = "-" if r["failsafe_ms"] is None else f"{r['failsafe_ms']:.1f}"
            skipped = "not run" in r.get("note", "")
            rec = "-" if skipped else "not recovered" if r["recover_s"] is None else f"{r['recover_s']:.2f}"
            lost = "-" if r["lost_s"] is None else f"{r['lost_s']:.2f}"
            print(
                f"{r['fault']:22} {fs:>12} {r.get('failsafe_by') or '-'!s:14} {rec:>10} "
                f"{lost:>8}  {' '.join(r['exits'])}  {r.get('note', '')}"
            )
            for d in r.get("diagnostics", []):
                print(f"{'':24}diagnostics: {d}")
        print("memory per /diagnostics status (newest):")
        for name, v in sorted(summary["memory"].items()):
            print(f"  {name}: " + ", ".join(f"{k}={x}" for k, x in v.items() if x != ""))
        la = saved.get("load_1min_samples") or []
        if la:
            print(
                f"load average (1 min, noted each minute): mean {sum(la) / len(la):.2f}, min {min(la):.2f}, "
                f"max {max(la):.2f}"
            )
        if summary["load_average_end"]:
            print("load average at the end: " + " ".join(f"{x:.2f}" for x in summary["load_average_end"]))


if __name__ == "__main__":
    sys.exit(main())
