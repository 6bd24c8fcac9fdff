"""The car graph's real-time settings against the unit's (``deploy.yaml``): one source, one cap.

Each car-side process's SCHED_FIFO priority and CPUs are its ``realtime`` in the car graph
(``config/car/car_graph.yaml``); the vehicle launch file prefixes each process with them. The
unit only caps and places: ``rt_priority`` is its ``LimitRTPRIO=`` (no process may ask for
more), ``cpu_affinity`` its ``CPUAffinity=``, the CPUs of every process that does not pin
itself (the launch process, the supervisor, the recorder, any process with ``cpus: []``).
``CPUAffinity=`` is a scheduler affinity, not a cgroup cpuset, so a process that pins itself
with ``taskset`` may run on CPUs outside it: a real-time process's ``cpus`` only have to be
online on the car (``baja-deploy check``), while a normal-priority process that pins itself
must stay within ``cpu_affinity`` (it is not real time, so it has no business on the CPUs kept
for real time).
"""

from __future__ import annotations

from baja_control.deploy.params import DeployParams
from baja_control.errors import ConfigError
from baja_control.graph.car_graph import CarGraph, CarProcess


def rt_processes(graph: CarGraph) -> tuple[CarProcess, ...]:
    """The processes that run at SCHED_FIFO (priority > 0)."""
    return tuple(p for p in graph.processes if p.realtime.priority > 0)


def max_priority(graph: CarGraph) -> int:
    """The highest SCHED_FIFO priority of the graph (0: none is real time)."""
    return max((p.realtime.priority for p in graph.processes), default=0)


def rt_cpus(graph: CarGraph, params: DeployParams) -> set[int]:
    """The CPUs the real-time processes run on: their ``cpus``, or the unit's for one that does not pin itself.

    Empty when a real-time process may run on every CPU (it pins to nothing and cpu_affinity is empty).
    """
    out: set[int] = set()
    for p in rt_processes(graph):
        cpus = p.realtime.cpus or params.cpu_affinity
        if not cpus:
            return set()
        out |= set(cpus)
    return out


def check_graph_limits(graph: CarGraph, params: DeployParams, origin: str) -> None:
    """ConfigError (one line: the process and both values) when the graph asks for more than the unit allows."""
    affinity = set(params.cpu_affinity)
    for p in graph.processes:
        rt = p.realtime
        if rt.priority > params.rt_priority:
            raise ConfigError(
                f"{graph.source}: process '{p.name}' realtime.priority {rt.priority} exceeds {origin} rt_priority "
                f"{params.rt_priority} (the unit's LimitRTPRIO); expected at most {params.rt_priority}"
            )
        outside = sorted(set(rt.cpus) - affinity)
        if rt.priority == 0 and affinity and outside:
            raise ConfigError(
                f"{graph.source}: process '{p.name}' (normal priority) realtime.cpus {list(rt.cpus)} are outside "
                f"{origin} cpu_affinity {list(params.cpu_affinity)}; expected CPUs of cpu_affinity (only "
                "SCHED_FIFO processes pin outside it)"
            )
