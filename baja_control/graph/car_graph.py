"""The car graph: the car-side processes as one typed, frozen description (``config/car/car_graph.yaml``).

The vehicle launch file (``launch/baja_vehicle.launch.py``) and the launch-free rehearsal
(``baja car run``, :mod:`baja_sim.car.runner`) both build their processes from it, so the
graph CI runs is the graph systemd starts. Per process: the executable, the ROS nodes it
runs, its parameter files, its policy (``required``: its exit ends the graph with a non-zero
exit; ``respawn``: started again after ``respawn_delay_s``), its managed (lifecycle) nodes
(configured and activated by the supervisor at every start), its real-time priority and
CPUs, and for a CAN node the channel its parameter files name (``bus.channel``; the bit
rates belong to the deployment's interface list). The supervisor is the lifecycle manager
in ``--supervise`` mode (:mod:`baja_control.nodes.lifecycle_manager`), required as well.

Every value is checked here (a one-line :class:`CarGraphError` naming the file, the key, the
value and what was expected): names are ROS names (they reach command lines and unit files),
parameter files are plain names in the configuration directory, priorities are SCHED_FIFO's.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, brief
from baja_control.safe_yaml import load_file

#: The description's file in the configuration directory (a directory of its own: it is not a
#: ROS parameter file, and the parameter files are the directory above's).
CAR_GRAPH_FILE = "car/car_graph.yaml"
#: A ROS node or executable name (REP-144 style: lower case, digits, underscores).
NAME_RE = re.compile(r"^[a-z][a-z0-9_]{0,62}$")
#: A parameter file name in the configuration directory (no path, no shell characters).
FILE_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}\.yaml$")
POLICIES = ("required", "respawn")
#: SCHED_FIFO priorities (Linux: 1..99); 0 = normal scheduling.
MAX_RT_PRIORITY = 99
#: Environment of a car-side process: lock its memory / freeze the collector after start-up
#: (read by :mod:`baja_control.nodes.realtime`); "1" = yes.
ENV_MLOCKALL = "BAJA_MLOCKALL"
ENV_MLOCKALL_REQUIRED = "BAJA_MLOCKALL_REQUIRED"
ENV_GC_FREEZE = "BAJA_GC_FREEZE"


class CarGraphError(ConfigError):
    """The car graph description is malformed (the message names the file, key and value)."""


@dataclass(frozen=True)
class Realtime:
    """How a process is scheduled: SCHED_FIFO ``priority`` (0: normal) on ``cpus`` (empty: any)."""

    priority: int = 0
    cpus: tuple[int, ...] = ()

    def prefix(self) -> tuple[str, ...]:
        """The command prefix that applies it (``chrt -f P``, ``taskset -c ...``); empty if none."""
        out: tuple[str, ...] = ()
        if self.cpus:
            out += ("taskset", "-c", ",".join(str(c) for c in self.cpus))
        if self.priority:
            out += ("chrt", "-f", str(self.priority))
        return out


@dataclass(frozen=True)
class CarProcess:
    """One car-side process (see the module doc)."""

    name: str
    executable: str
    nodes: tuple[str, ...]
    parameters: tuple[str, ...]
    policy: str
    respawn_delay_s: float
    managed: tuple[str, ...]
    realtime: Realtime
    record: bool
    #: The CAN channel its parameter files name (``bus.channel`` of its node), None if no CAN.
    can_channel: str | None

    @property
    def required(self) -> bool:
        return self.policy == "required"

    @property
    def respawn(self) -> bool:
        return self.policy == "respawn"

    def parameter_paths(self, config_dir: Path) -> list[Path]:
        return [config_dir / f for f in self.parameters]


@dataclass(frozen=True)
class Memory:
    """``mlockall`` and ``gc.freeze`` in every car-side process (see :mod:`baja_control.nodes.realtime`)."""

    mlockall: bool = True
    mlockall_required: bool = False
    gc_freeze: bool = True

    def env(self) -> dict[str, str]:
        """The environment that asks a process for them."""
        return {
            ENV_MLOCKALL: "1" if self.mlockall else "0",
            ENV_MLOCKALL_REQUIRED: "1" if self.mlockall_required else "0",
            ENV_GC_FREEZE: "1" if self.gc_freeze else "0",
        }


@dataclass(frozen=True)
class Supervisor:
    """The lifecycle supervisor: brings the managed nodes up and re-activates them."""

    executable: str = "lifecycle_manager"
    poll_period_s: float = 0.25
    timeout_s: float = 60.0

    def arguments(self, managed: tuple[str, ...]) -> list[str]:
        return [
            *managed,
            "--supervise",
            "--poll-period",
            f"{self.poll_period_s:g}",
            "--timeout",
            f"{self.timeout_s:g}",
        ]


@dataclass(frozen=True)
class CarGraph:
    processes: tuple[CarProcess, ...]
    memory: Memory
    supervisor: Supervisor
    source: str

    def process(self, name: str) -> CarProcess:
        for p in self.processes:
            if p.name == name:
                return p
        raise CarGraphError(f"{self.source}: no process {name!r}; expected one of {[p.name for p in self.processes]}")

    @property
    def managed(self) -> tuple[str, ...]:
        """Every managed node, in start order (the supervisor's arguments)."""
        return tuple(n for p in self.processes for n in p.managed)

    @property
    def node_names(self) -> tuple[str, ...]:
        return tuple(n for p in self.processes for n in p.nodes)


def _fail(origin: str, key: str, value: object, expected: str) -> CarGraphError:
    return CarGraphError(f"{origin}: '{key}' = {brief(value)}; expected {expected}")


def _mapping(v: object, origin: str, key: str, allowed: set[str], required: set[str]) -> Mapping[str, Any]:
    if not isinstance(v, Mapping):
        raise _fail(origin, key, v, "a mapping")
    unknown = sorted(str(k) for k in v if k not in allowed)
    if unknown:
        raise _fail(origin, f"{key}.{unknown[0]}", v[unknown[0]], f"only the keys {sorted(allowed)}")
    missing = sorted(required - set(v))
    if missing:
        raise CarGraphError(f"{origin}: '{key}' has no '{missing[0]}'; expected the keys {sorted(required)}")
    return v


def _bool(v: object, origin: str, key: str) -> bool:
    if not isinstance(v, bool):
        raise _fail(origin, key, v, "true or false")
    return v


def _float(v: object, origin: str, key: str, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= float(v) <= hi:
        raise _fail(origin, key, v, f"a number in [{lo:g}, {hi:g}]")
    return float(v)


def _int(v: object, origin: str, key: str, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise _fail(origin, key, v, f"an integer in [{lo}, {hi}]")
    return v


def _names(
    v: object, origin: str, key: str, pattern: re.Pattern[str] = NAME_RE, what: str = "ROS names"
) -> tuple[str, ...]:
    if not isinstance(v, list):
        raise _fail(origin, key, v, f"a list of {what}")
    for i, item in enumerate(v):
        if not isinstance(item, str) or not pattern.match(item):
            raise _fail(origin, f"{key}[{i}]", item, f"{what} matching {pattern.pattern}")
    if len(set(v)) != len(v):
        raise _fail(origin, key, v, "no name twice")
    return tuple(v)


def _realtime(v: object, origin: str, key: str) -> Realtime:
    m = _mapping(v, origin, key, {"priority", "cpus"}, {"priority"})
    priority = _int(m["priority"], origin, f"{key}.priority", 0, MAX_RT_PRIORITY)
    cpus = m.get("cpus", [])
    if not isinstance(cpus, list):
        raise _fail(origin, f"{key}.cpus", cpus, "a list of CPU numbers")
    out = tuple(_int(c, origin, f"{key}.cpus[{i}]", 0, 1023) for i, c in enumerate(cpus))
    if len(set(out)) != len(out):
        raise _fail(origin, f"{key}.cpus", cpus, "no CPU twice")
    return Realtime(priority, out)


def can_channel(files: list[Path], node: str) -> str | None:
    """``bus.channel`` of ``node`` in its parameter files (the last file that sets it), None if none does."""
    from baja_control.params.loader import node_section, read_yaml

    channel: str | None = None
    for path in files:
        doc = read_yaml(path)
        try:
            section = node_section(doc, node, str(path))
        except ConfigError:
            continue  # this file has no section for the node
        bus = section.get("bus")
        if isinstance(bus, Mapping) and "channel" in bus:
            value = bus["channel"]
            if not isinstance(value, str) or not NAME_RE.match(value):
                raise _fail(str(path), f"{node}.bus.channel", value, f"an interface name matching {NAME_RE.pattern}")
            channel = value
    return channel


_PROCESS_KEYS = {
    "name",
    "executable",
    "nodes",
    "parameters",
    "policy",
    "respawn_delay_s",
    "managed",
    "realtime",
    "record",
}


def _process(v: object, origin: str, key: str, config_dir: Path) -> CarProcess:
    m = _mapping(v, origin, key, _PROCESS_KEYS, {"name", "executable", "nodes", "parameters", "policy", "realtime"})
    name = m["name"]
    if not isinstance(name, str) or not NAME_RE.match(name):
        raise _fail(origin, f"{key}.name", name, f"a process name matching {NAME_RE.pattern}")
    key = f"processes.{name}"
    exe = m["executable"]
    if not isinstance(exe, str) or not NAME_RE.match(exe):
        raise _fail(origin, f"{key}.executable", exe, f"an executable name matching {NAME_RE.pattern}")
    nodes = _names(m["nodes"], origin, f"{key}.nodes")
    if not nodes:
        raise _fail(origin, f"{key}.nodes", m["nodes"], "at least one node")
    params = _names(m["parameters"], origin, f"{key}.parameters", FILE_RE, "parameter file names")
    for i, f in enumerate(params):
        if not (config_dir / f).is_file():
            raise _fail(origin, f"{key}.parameters[{i}]", f, f"a file in the configuration directory {config_dir}")
    policy = m["policy"]
    if policy not in POLICIES:
        raise _fail(origin, f"{key}.policy", policy, f"one of {list(POLICIES)}")
    delay = _float(m.get("respawn_delay_s", 0.0), origin, f"{key}.respawn_delay_s", 0.0, 600.0)
    if policy == "respawn" and delay <= 0.0:
        raise _fail(origin, f"{key}.respawn_delay_s", m.get("respawn_delay_s"), "a delay > 0 s for a respawned process")
    managed = _names(m.get("managed", []), origin, f"{key}.managed")
    stray = [n for n in managed if n not in nodes]
    if stray:
        raise _fail(origin, f"{key}.managed", stray[0], f"one of its nodes {list(nodes)}")
    record = _bool(m.get("record", False), origin, f"{key}.record")
    channels = {n: can_channel([config_dir / f for f in params], n) for n in nodes}
    named = sorted({c for c in channels.values() if c is not None})
    if len(named) > 1:
        raise _fail(origin, f"{key}.nodes", list(nodes), f"nodes on one CAN channel (their files name {named})")
    return CarProcess(
        name=name,
        executable=exe,
        nodes=nodes,
        parameters=params,
        policy=policy,
        respawn_delay_s=delay,
        managed=managed,
        realtime=_realtime(m["realtime"], origin, f"{key}.realtime"),
        record=record,
        can_channel=named[0] if named else None,
    )


def parse_car_graph(document: object, origin: str, config_dir: Path) -> CarGraph:
    """The description in ``document`` (parsed YAML); parameter files are looked up in ``config_dir``."""
    top = _mapping(document, origin, "(top level)", {"memory", "supervisor", "processes"}, {"processes"})
    mem = _mapping(top.get("memory", {}), origin, "memory", {"mlockall", "mlockall_required", "gc_freeze"}, set())
    memory = Memory(
        mlockall=_bool(mem.get("mlockall", True), origin, "memory.mlockall"),
        mlockall_required=_bool(mem.get("mlockall_required", False), origin, "memory.mlockall_required"),
        gc_freeze=_bool(mem.get("gc_freeze", True), origin, "memory.gc_freeze"),
    )
    sup = _mapping(top.get("supervisor", {}), origin, "supervisor", {"executable", "poll_period_s", "timeout_s"}, set())
    exe = sup.get("executable", "lifecycle_manager")
    if not isinstance(exe, str) or not NAME_RE.match(exe):
        raise _fail(origin, "supervisor.executable", exe, f"an executable name matching {NAME_RE.pattern}")
    supervisor = Supervisor(
        executable=exe,
        poll_period_s=_float(sup.get("poll_period_s", 0.25), origin, "supervisor.poll_period_s", 0.01, 10.0),
        timeout_s=_float(sup.get("timeout_s", 60.0), origin, "supervisor.timeout_s", 1.0, 600.0),
    )
    raw = top["processes"]
    if not isinstance(raw, list) or not raw:
        raise _fail(origin, "processes", raw, "a non-empty list of processes")
    processes = tuple(_process(p, origin, f"processes[{i}]", config_dir) for i, p in enumerate(raw))
    for what, values in (
        ("process names", [p.name for p in processes]),
        ("node names", [n for p in processes for n in p.nodes]),
    ):
        twice = sorted({v for v in values if values.count(v) > 1})
        if twice:
            raise _fail(origin, "processes", twice[0], f"{what} that appear once")
    channels = [p.can_channel for p in processes if p.can_channel is not None]
    twice = sorted({c for c in channels if channels.count(c) > 1})
    if twice:
        raise _fail(origin, "processes", twice[0], "each CAN channel used by one process (one board or logger per bus)")
    if sum(p.record for p in processes) > 1:
        raise _fail(origin, "processes", [p.name for p in processes if p.record], "at most one recorder")
    return CarGraph(processes, memory, supervisor, origin)


def load_car_graph(path: str | Path | None = None, config_dir: str | Path | None = None) -> CarGraph:
    """The car graph of ``path`` (default: ``car/car_graph.yaml`` in the configuration
    directory); its parameter files are names in ``config_dir`` (default: the configuration
    directory, :func:`baja_control.params.paths.config_dir`)."""
    from baja_control.params.paths import config_dir as default_dir
    from baja_control.params.paths import resolve_config

    file = Path(path) if path is not None else resolve_config(CAR_GRAPH_FILE, "car graph")
    origin = f"car graph '{file}'"
    where = Path(config_dir) if config_dir is not None else default_dir()
    return parse_car_graph(load_file(file, what="car graph", error=CarGraphError, origin=origin), origin, where)
