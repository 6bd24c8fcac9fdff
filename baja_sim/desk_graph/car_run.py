"""The car graph without launch: every car-side process of ``config/car/car_graph.yaml`` as its own
OS process, against the desk side's simulated hardware (``baja car run --hardware-sim``).

The processes are the car's executables (``python -m baja_control.nodes.<executable>``) with
their parameter files from the description; only their bus parameters are overridden
(``bus.interface: socketcand``, ``bus.host: 127.0.0.1``, ``bus.port``: the rig's), and the
recorder's bag path. The rig (:mod:`baja_sim.hardware.car_rig`) serves virtual CAN on
loopback with the simulated damper board and a recorded drive as the logger's frames.

The policy is the launch file's: the lifecycle supervisor (``lifecycle_manager --supervise``)
configures and activates the managed nodes and re-activates them after a respawn; a
``respawn`` process is started again ``respawn_delay_s`` after it exits; a ``required``
process's exit (or the supervisor's, or the rig's) ends the run with exit code 1 — or, with
``restart`` (what systemd's ``Restart=always`` does with the launch), every car process is
stopped and the graph started again after ``restart_delay_s``, with a new bag. A stop request
(SIGINT/SIGTERM, or ``duration_s`` reached) stops every process by PID (SIGINT, then SIGTERM,
then SIGKILL, bounded) and ends with exit code 0; a second request waits for the first.
``realtime``: ``auto`` applies the description's SCHED_FIFO priorities when this machine lets
a process have them (else it says so once and runs without); ``off`` never does.

Everything goes into the run directory: ``events.jsonl`` (each start and exit: process, PID,
exit code, monotonic time), ``rig.jsonl`` (the board's frames and the faults), ``bags/run_NNN``,
``logs/``, ``summary.json``.

``vehicle_files``: overlays laid over ``vehicle.yaml`` of the configuration directory (later
files win). The merged car is written into the run directory (``vehicle.yaml``, with
``vehicle_link.yaml`` pointing ``graph.vehicle_file`` of the system controller, the damper
controller and the damper driver at it, the last parameter file of their processes;
:mod:`baja_sim.desk_graph.vehicle_link`); the first event (``vehicle``) and ``summary.json``
name the files merged. Without overlays every process runs on its parameter files alone.

Tests and benchmarks only: ``computer_clock`` (an offset file of
:mod:`baja_sim.desk_graph.computer_clock`) starts the car processes, the supervisor and the rig
(its CAN hub: the computer's SocketCAN timestamps) with their system clock that file's offset
ahead of this machine's, so the caller can step the car computer's clock while the graph runs
(:func:`~baja_sim.desk_graph.computer_clock.set_offset`).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from baja_control.atomic import write_text_atomic
from baja_control.errors import BajaError, ConfigError
from baja_control.graph.car_graph import CarGraph, CarProcess, load_car_graph
from baja_control.params.paths import config_dir
from baja_sim.desk_graph.computer_clock import faketime_env
from baja_sim.desk_graph.vehicle_link import CAR_FILE, node_path_value, reads_vehicle, write_vehicle_link
from baja_sim.process_group import ProcessGroup, ros_env

#: What a run writes into its directory (an existing directory with anything else is refused).
RUN_ENTRIES = ("events.jsonl", "rig.jsonl", "rig_ready.json", "bags", "logs", "summary.json")
SUPERVISOR = "lifecycle_supervisor"
RIG = "car_rig"
#: How long a process has to stop after SIGINT before SIGTERM [s] (the recorder's close).
STOP_TIMEOUT_S = 15.0
POLL_S = 0.05


@dataclass(frozen=True)
class CarRun:
    """One rehearsal of the car graph (see the module doc)."""

    bag: Path
    out: Path
    duration_s: float | None = None
    record: bool = True
    restart: bool = False
    restart_delay_s: float = 2.0
    realtime: str = "off"
    graph_file: Path | None = None
    #: where the bags go (default: ``<out>/bags``), e.g. a size-limited file system
    bag_dir: Path | None = None
    #: SCHED_FIFO priority of the rig (the car's hardware stand-in: board, logger, bus), applied
    #: with the car graph's priorities (``realtime`` auto, where the machine allows), on the
    #: CPUs the car's real-time processes are not pinned to (:func:`outside_cpus`): real
    #: hardware is not late because the computer is busy, nor does it take the computer's
    #: CPU; 0 = normal scheduling
    rig_rt_priority: int = 0
    startup_timeout_s: float = 120.0
    python: str = sys.executable
    #: tests and benchmarks: the car computer's system clock follows this offset file (module doc)
    computer_clock: Path | None = None
    #: vehicle files laid over the configuration's vehicle.yaml for the car-side nodes (module doc)
    vehicle_files: tuple[Path, ...] = ()

    def __post_init__(self) -> None:
        if self.duration_s is not None and not 0.0 < self.duration_s <= 7 * 86400.0:
            raise ConfigError(f"car run: duration {self.duration_s} s; expected 0 < s <= 1 week")
        if self.realtime not in ("auto", "off"):
            raise ConfigError(f"car run: realtime {self.realtime!r}; expected 'auto' or 'off'")
        if not (isinstance(self.rig_rt_priority, int) and 0 <= self.rig_rt_priority <= 98):
            raise ConfigError(f"car run: rig priority {self.rig_rt_priority!r}; expected an integer 0 (normal) .. 98")
        if not 0.0 <= self.restart_delay_s <= 600.0:
            raise ConfigError(f"car run: restart delay {self.restart_delay_s} s; expected 0..600 s")


def module_of(executable: str) -> str:
    """The module of a car-side executable (setup.py NODES: ``baja_control.nodes.<name>:main``)."""
    return f"baja_control.nodes.{executable}"


def realtime_allowed(python: str = sys.executable) -> str:
    """ "" if this machine lets a child run at SCHED_FIFO (``chrt -f 1`` works), else why not."""
    try:
        done = subprocess.run(["chrt", "-f", "1", python, "-c", "pass"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"chrt not usable: {exc}"
    if done.returncode != 0:
        return f"chrt -f refused: {(done.stderr.strip().splitlines() or ['no reason'])[-1]}"
    return ""


def outside_cpus(graph: CarGraph) -> tuple[int, ...]:
    """This machine's CPUs that no real-time process of ``graph`` is pinned to (empty: none
    left, or no pinned one): where the rig's hardware stand-ins run, off the car's CPUs."""
    pinned = {c for p in graph.processes if p.realtime.priority > 0 for c in p.realtime.cpus}
    if not pinned:
        return ()
    return tuple(sorted(set(os.sched_getaffinity(0)) - pinned))


def process_command(
    p: CarProcess,
    graph_dir: Path,
    port: int,
    bag_path: Path | None,
    python: str,
    realtime: bool,
    vehicle_link: Path | None = None,
) -> list[str]:
    """The command line of car process ``p`` in the rehearsal (see the module doc);
    ``vehicle_link`` goes last to a process that reads ``graph.vehicle_file``."""
    cmd = [*(p.realtime.prefix() if realtime else ()), python, "-m", module_of(p.executable), "--ros-args"]
    for f in p.parameter_paths(graph_dir):
        cmd += ["--params-file", str(f)]
    if vehicle_link is not None and reads_vehicle(p.nodes):
        cmd += ["--params-file", str(vehicle_link)]
    if p.can_channel is not None:
        cmd += ["-p", "bus.interface:=socketcand", "-p", "bus.host:=127.0.0.1", "-p", f"bus.port:={port}"]
    if p.record and bag_path is not None:
        cmd += ["-p", f"bag_path:={bag_path}", "-p", "include_clock:=false"]
    return cmd


def supervisor_command(graph: CarGraph, python: str) -> list[str]:
    return [
        python,
        "-m",
        module_of(graph.supervisor.executable),
        *graph.supervisor.arguments(graph.managed),
        "--ros-args",
        "-r",
        f"__node:={SUPERVISOR}",
    ]


@dataclass
class _Running:
    name: str
    proc: subprocess.Popen[bytes] | None
    required: bool
    respawn_delay_s: float | None
    command: list[str]
    due_s: float | None = None  # respawn time [monotonic s]
    starts: int = 0


@dataclass
class CarResult:
    exit_code: int
    reason: str
    events: list[dict[str, Any]] = field(default_factory=list)
    bags: list[str] = field(default_factory=list)
    realtime: str = ""
    out: str = ""
    #: the vehicle files merged for the car-side nodes, base first (empty: their parameter files alone)
    vehicle: list[str] = field(default_factory=list)


class CarRunner:
    """Starts, watches and stops the car graph of ``run`` (see the module doc)."""

    def __init__(self, run: CarRun, progress: Callable[[str], None] = lambda s: None) -> None:
        self.run = run
        self.graph = load_car_graph(run.graph_file)
        self.graph_dir = config_dir()
        self.progress = progress
        self.out = run.out
        car, self.vehicle_files = _vehicle(run.vehicle_files)  # refused before anything is written
        if car is not None:
            node_path_value(self.out / CAR_FILE)
        self._prepare_out()
        self.vehicle_link: Path | None = None
        if car is not None:
            self.vehicle_link = write_vehicle_link(car, self.out)
        if run.bag_dir is not None and not run.bag_dir.is_dir():
            raise BajaError(f"car run: bag directory {run.bag_dir} is not a directory; expected an existing one")
        self.group = ProcessGroup(self.out / "logs")
        self.events: list[dict[str, Any]] = []
        self._events_fh = (self.out / "events.jsonl").open("a", encoding="utf-8")
        self.stop_requests = 0
        self.bags: list[str] = []
        self.running: list[_Running] = []
        self.rig: subprocess.Popen[bytes] | None = None
        self.port = 0
        self._up_noted = False
        self._launches: dict[str, int] = {}
        why = realtime_allowed(run.python) if run.realtime == "auto" else "off (--realtime off)"
        self.use_realtime = run.realtime == "auto" and not why
        self.realtime_note = "SCHED_FIFO per the car graph" if self.use_realtime else f"normal scheduling: {why}"
        self.env = ros_env(self.graph.memory.env())
        if run.computer_clock is not None:
            self.env.update(faketime_env(run.computer_clock))
        if self.vehicle_link is not None:
            self.event(ev="vehicle", files=self.vehicle_files, merged=str(self.vehicle_link.with_name(CAR_FILE)))

    def _prepare_out(self) -> None:
        out = self.out
        if out.exists():
            if not out.is_dir():
                raise BajaError(f"car run: {out} exists and is not a directory")
            foreign = sorted(p.name for p in out.iterdir() if p.name not in RUN_ENTRIES)
            if foreign or (out / "events.jsonl").exists():
                raise BajaError(
                    f"car run: {out} is not empty ({(foreign or ['a previous run'])[0]}); expected a new directory"
                )
        out.mkdir(parents=True, exist_ok=True)
        (out / "bags").mkdir(exist_ok=True)

    def event(self, **row: Any) -> None:
        row = {"t": time.monotonic(), **row}
        self.events.append(row)
        self._events_fh.write(json.dumps(row) + "\n")
        self._events_fh.flush()

    # -- start -------------------------------------------------------------------------------
    def start_rig(self) -> None:
        ready = self.out / "rig_ready.json"
        ready.unlink(missing_ok=True)
        channels = {p.name: p.can_channel for p in self.graph.processes if p.can_channel}
        board = channels.get("damper_driver", "can0")
        logger = channels.get("daq_bridge", "can1")
        rt = self.run.rig_rt_priority if self.use_realtime else 0
        cpus = outside_cpus(self.graph) if rt else ()
        prefix = ["taskset", "-c", ",".join(map(str, cpus))] if cpus else []
        prefix += ["chrt", "-f", str(rt)] if rt else []
        self.rig = self.group.start(
            RIG,
            [
                *prefix,
                self.run.python,
                "-m",
                "baja_sim.hardware.car_rig",
                "--bag",
                str(self.run.bag),
                "--board-channel",
                board,
                "--logger-channel",
                logger,
                "--ready",
                str(ready),
                "--record",
                str(self.out / "rig.jsonl"),
            ],
            env=self.env,
        )
        self.event(ev="start", process=RIG, pid=self.rig.pid)
        end = time.monotonic() + self.run.startup_timeout_s
        while not ready.exists():
            if self.rig.poll() is not None:
                raise BajaError(f"car run: the rig exited ({self.rig.returncode}): {self.group.log(RIG)[-400:]}")
            if time.monotonic() > end:
                raise BajaError(f"car run: the rig did not start within {self.run.startup_timeout_s} s")
            time.sleep(0.1)
        self.port = int(json.loads(ready.read_text())["port"])

    def _log_name(self, name: str) -> str:
        n = self._launches.get(name, 0)
        return f"{name}.{n}" if n > 1 else name

    def _start(self, r: _Running) -> None:
        r.starts += 1
        self._launches[r.name] = self._launches.get(r.name, 0) + 1  # every start its own log
        log = self._log_name(r.name)
        r.proc = self.group.start(log, r.command, env=self.env)
        r.due_s = None
        self.event(ev="start", process=r.name, pid=r.proc.pid)

    def start_graph(self) -> None:
        bags = self.run.bag_dir if self.run.bag_dir is not None else self.out / "bags"
        bag = bags / f"run_{len(self.bags) + 1:03d}" if self.run.record else None
        if bag is not None:
            self.bags.append(str(bag))
        self.running = []
        for p, cmd in self.process_commands(bag):
            self.running.append(_Running(p.name, None, p.required, p.respawn_delay_s if p.respawn else None, cmd))
        self.running.append(_Running(SUPERVISOR, None, True, None, supervisor_command(self.graph, self.run.python)))
        for r in self.running:
            self._start(r)
        self.progress(f"car graph started: {', '.join(r.name for r in self.running)} ({self.realtime_note})")

    def process_commands(self, bag: Path | None) -> list[tuple[CarProcess, list[str]]]:
        """Each car process of this run and its command line, in start order (the recorder first,
        as the launch; left out without recording); ``bag``: the recorder's bag path."""
        ordered = sorted(self.graph.processes, key=lambda p: not p.record)
        return [
            (
                p,
                process_command(
                    p, self.graph_dir, self.port, bag, self.run.python, self.use_realtime, self.vehicle_link
                ),
            )
            for p in ordered
            if self.run.record or not p.record
        ]

    # -- watch -------------------------------------------------------------------------------
    def _exited(self) -> tuple[str, int] | None:
        """Handle exits; a required exit -> (process, code)."""
        now = time.monotonic()
        for r in self.running:
            if r.proc is None:
                if r.due_s is not None and now >= r.due_s and not self.stop_requests:
                    self._start(r)
                continue
            code = r.proc.poll()
            if code is None:
                continue
            self.event(ev="exit", process=r.name, pid=r.proc.pid, code=code)
            r.proc = None
            if r.required:
                return r.name, code
            if r.respawn_delay_s is not None:
                r.due_s = now + r.respawn_delay_s
                self.progress(f"{r.name} exited ({code}): respawn in {r.respawn_delay_s:g} s")
        if self.rig is not None and self.rig.poll() is not None:
            return RIG, int(self.rig.returncode)
        return None

    def stop_graph(self) -> None:
        """Every car process (not the rig): SIGINT to all at once, then bounded escalation."""
        live = [r for r in self.running if r.proc is not None]
        for r in live:
            if r.proc is not None:
                _signal_group(r.proc, signal.SIGINT)
                self.event(ev="stop", process=r.name, pid=r.proc.pid)
        end = time.monotonic() + STOP_TIMEOUT_S
        while any(r.proc.poll() is None for r in live) and time.monotonic() < end:  # type: ignore[union-attr]
            time.sleep(POLL_S)
        for r in live:
            if r.proc is None:
                continue
            code = ProcessGroup.stop(r.proc, timeout_s=2.0)
            self.event(ev="exit", process=r.name, pid=r.proc.pid, code=code, stopped=True)
            r.proc = None
        for r in self.running:
            r.due_s = None

    def execute(self) -> CarResult:
        previous = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        code, reason = 0, "stopped"
        try:
            self.start_rig()
            self.start_graph()
            t_end: float | None = None
            while True:
                if not self._up_noted and self._graph_up() and self.run.duration_s is not None:
                    t_end = time.monotonic() + self.run.duration_s  # the duration counts from the bring-up
                if self.stop_requests:
                    reason = "stop requested"
                    break
                if t_end is not None and time.monotonic() >= t_end:
                    reason = f"duration {self.run.duration_s:g} s reached"
                    break
                died = self._exited()
                if died is not None:
                    name, rc = died
                    if name != RIG and self.run.restart:
                        self.progress(f"{name} exited ({rc}): graph restart in {self.run.restart_delay_s:g} s")
                        self.event(ev="graph_restart", process=name, code=rc)
                        self.stop_graph()
                        if _sleep_unless(self.run.restart_delay_s, lambda: self.stop_requests > 0):
                            continue
                        self.start_graph()
                        continue
                    code, reason = 1, f"required process {name} exited (code {rc})"
                    self.progress(f"car run: {reason}: stopping the graph")
                    break
                time.sleep(POLL_S)
        finally:
            self.stop_graph()
            if self.rig is not None:
                rig_code = ProcessGroup.stop(self.rig)
                self.event(ev="exit", process=RIG, pid=self.rig.pid, code=rig_code, stopped=True)
            self.group.close()
            for s, h in previous.items():
                signal.signal(s, h)
            self._events_fh.close()
        result = CarResult(code, reason, self.events, self.bags, self.realtime_note, str(self.out), self.vehicle_files)
        summary: dict[str, Any] = {
            "exit_code": code,
            "reason": reason,
            "bags": self.bags,
            "realtime": self.realtime_note,
        }
        if self.vehicle_link is not None:
            summary["config"] = self.vehicle_files
            summary["vehicle_file"] = str(self.vehicle_link.with_name(CAR_FILE))
        write_text_atomic(self.out / "summary.json", json.dumps(summary, indent=1))
        return result

    def _graph_up(self) -> bool:
        """The supervisor has activated every managed node (its log says so); noted once as ``up``."""
        if self._up_noted:
            return True
        sup = next((r for r in self.running if r.name == SUPERVISOR), None)
        if sup is None:
            return False
        log = self.group.log(self._log_name(SUPERVISOR))
        if all(f"/{n} active" in log for n in self.graph.managed):
            self._up_noted = True
            self.event(ev="up")
            self.progress("car graph up: every managed node active")
            return True
        return False

    def _on_signal(self, signum: int, frame: object) -> None:
        self.stop_requests += 1
        if self.stop_requests == 2:
            print("car run: still stopping cleanly (a second stop request waits for the first)", file=sys.stderr)

    def alive_pids(self) -> list[int]:
        out = [r.proc.pid for r in self.running if r.proc is not None and r.proc.poll() is None]
        if self.rig is not None and self.rig.poll() is None:
            out.append(self.rig.pid)
        return out


def _vehicle(overlays: tuple[Path, ...]) -> tuple[Any, list[str]]:
    """(the merged car, the files merged, base first) for ``overlays``; (None, []) without any.
    ConfigError naming --vehicle for an overlay not found or without a vehicle_simulator section."""
    if not overlays:
        return None, []
    from baja_sim.api import vehicle_files
    from baja_sim.desk_graph.vehicle_link import merged_car

    files = vehicle_files(None, overlays)
    return merged_car(files), [str(f) for f in files]


def _signal_group(proc: subprocess.Popen[bytes], sig: int) -> None:
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass


def _sleep_unless(seconds: float, cancelled: Callable[[], bool]) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if cancelled():
            return True
        time.sleep(POLL_S)
    return cancelled()


def run_car(run: CarRun, progress: Callable[[str], None] = lambda s: None) -> CarResult:
    """Rehearse the car graph (see the module doc)."""
    return CarRunner(run, progress).execute()
