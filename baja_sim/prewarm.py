"""Compile every numba kernel of ``make demo``'s nodes and of ``baja ride`` into the numba cache.

``make setup`` runs this (``python -m baja_sim.prewarm``) so that a fresh checkout's first
``make demo`` loads machine code instead of compiling it in every node while the lockstep
graph waits. It is the desk's counterpart of ``baja-deploy prewarm`` (which covers the car's
control stack only): the same calls the processes make, from the same parameter files, on
runs a few control periods long. A kernel is compiled once per argument-type signature, not
per value or duration, so a short run compiles what the long one calls.

- the control stack (system and damper controller): the chain's warm-up cycle from
  ``control.yaml`` and ``graph.yaml`` (:func:`baja_control.deploy.prewarm.run_first_cycle`);
- the vehicle simulator: :func:`baja_sim.vehicle.simulate` with the node's parameters
  (``vehicle.yaml``, ``control.yaml``, ``graph.yaml``) and a controller hook, for both plants
  (``ideal`` and ``bouc_wen``: ``baja graph run --damper model``);
- ``baja ride``: the integration of :func:`baja_sim.api.run_ride` for the passive car and
  for the closed loop with each damper mode (ideal forces; the Bouc-Wen plant with the
  polynomial inverse).

``NUMBA_CACHE_DIR`` must be set before numba is imported, so this runs in a fresh process
with the cache directory in the environment (the Makefile exports the one the demo uses).
The report counts, per process, numba's own cache statistics: compiled now (misses) and
loaded (hits); a second run compiles nothing.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: [s] simulated time of each warm-up run: ten 100 Hz control periods (the kernels' types,
#: not the run's length, decide what is compiled)
WARM_DURATION_S = 0.1
#: The plants of the simulator node (config/graph.yaml ``sim.plant``).
PLANTS = ("ideal", "bouc_wen")
#: The damper modes of ``baja ride --law`` (ideal forces; Bouc-Wen plant + inverse).
DAMPER_MODES = ("ideal", "model")
#: The law of the closed-loop warm-up: every law is one kernel (an integer code selects it).
WARM_LAW = "skyhook"


class PrewarmError(Exception):
    """The pre-warm cannot run (no cache directory); the message is one line."""


@dataclass(frozen=True)
class CacheCount:
    """numba's cache statistics of this process over the kernels it called."""

    kernels: int  # dispatchers with at least one compiled or loaded signature
    compiled: int  # signatures compiled now (cache misses)
    loaded: int  # signatures loaded from the cache (cache hits)


class _ZeroCommand:
    """The simulator's controller hook without ROS: zero commands at the node's period and
    latency (the node's hook returns the commands it received as a float64 array of 4)."""

    def __init__(self, period_s: float, latency_s: float) -> None:
        self.period_s = period_s
        self.latency_s = latency_s

    def step(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        return np.zeros(4)


def warm_control_stack() -> None:
    """The control stack's first cycle, as the node runs it before it subscribes."""
    from baja_control.deploy.prewarm import run_first_cycle

    run_first_cycle()


def warm_simulator() -> None:
    """The vehicle simulator node's integration, from its parameter files, for each plant."""
    from baja_control.params.loader import load_params_files
    from baja_control.params.paths import resolve_config
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams
    from baja_sim.desk_graph.scenario import build_scenario
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle_params import VehicleParams

    files = [resolve_config(name) for name in ("vehicle.yaml", "control.yaml", "graph.yaml")]
    params = load_params_files(files, VehicleSimulatorParams, "vehicle_simulator")
    sim = params.sim
    scenario = build_scenario(
        params.scenario.replace(duration_s=WARM_DURATION_S), output_rate_hz=1.0 / sim.state_period_s
    )
    vehicle = params.narrow(VehicleParams)
    for plant in PLANTS:
        simulate(scenario, vehicle, controller=_ZeroCommand(sim.control_period_s, sim.command_latency_s), plant=plant)


def warm_ride() -> None:
    """``baja ride``'s integration (:func:`baja_sim.api.run_ride` without its summary, which
    needs seconds of trace and no kernel) on its default road and speed: the passive car,
    then the closed loop with each damper mode."""
    from baja_sim.api import ControlChoice, RideSpec, closed_loop_controller, control_settings, load_vehicle
    from baja_sim.vehicle.runner import simulate_detailed

    scenario = RideSpec(duration_s=WARM_DURATION_S).scenario()
    vehicle = load_vehicle()
    for control in (None, *(control_settings(ControlChoice(WARM_LAW, damper=d)) for d in DAMPER_MODES)):
        controller, plant = closed_loop_controller(control, vehicle)
        simulate_detailed(scenario, vehicle, controller=controller, plant=plant)


def used_dispatchers() -> dict[str, Any]:
    """Every numba dispatcher of baja_control and baja_sim loaded in this process that has a
    signature (module.function -> dispatcher)."""
    from numba.core.registry import CPUDispatcher

    found: dict[str, Any] = {}
    for name, module in list(sys.modules.items()):
        if module is None or not name.startswith(("baja_control.", "baja_sim.")):
            continue
        for value in vars(module).values():
            if isinstance(value, CPUDispatcher) and value.py_func.__module__ == name and value.signatures:
                found[f"{name}.{value.py_func.__name__}"] = value
    return dict(sorted(found.items()))


def count(dispatchers: dict[str, Any]) -> CacheCount:
    compiled = loaded = 0
    for disp in dispatchers.values():
        compiled += sum(disp.stats.cache_misses.values())
        loaded += sum(disp.stats.cache_hits.values())
    return CacheCount(kernels=len(dispatchers), compiled=compiled, loaded=loaded)


def cache_dir_from_env() -> Path:
    """``NUMBA_CACHE_DIR`` as an absolute path; PrewarmError when it is unset or blank."""
    value = os.environ.get("NUMBA_CACHE_DIR", "").strip()
    if not value:
        raise PrewarmError("NUMBA_CACHE_DIR is unset; expected the cache directory the demo's nodes use")
    return Path(value).expanduser().absolute()


def prewarm() -> CacheCount:
    """Run every warm-up; return numba's cache statistics of this process."""
    warm_control_stack()
    warm_simulator()
    warm_ride()
    return count(used_dispatchers())


def main() -> int:
    from baja_control.errors import BajaError

    try:
        cache = cache_dir_from_env()
        if "numba" in sys.modules:
            raise PrewarmError("numba is already imported; expected a fresh process (python -m baja_sim.prewarm)")
        cache.mkdir(parents=True, exist_ok=True)
        if not os.access(cache, os.W_OK):
            raise PrewarmError(f"NUMBA_CACHE_DIR '{cache}' is not writable; expected a writable cache directory")
        os.environ["NUMBA_CACHE_DIR"] = str(cache)
        result = prewarm()
    except (PrewarmError, BajaError, OSError) as exc:
        print(f"baja prewarm: error: {exc}", file=sys.stderr)
        return 2
    print(
        f"numba cache {cache}: {result.kernels} kernels of the demo's nodes and baja ride, "
        f"{result.compiled} compiled now, {result.loaded} loaded"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
