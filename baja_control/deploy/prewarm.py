"""Compile every numba kernel the car-side control path uses into the numba cache.

The control stack builds its chain from the installed parameter files and runs it once
(:meth:`baja_control.graph.chain.ControlChain.warm_up`) before it subscribes; with a warm
``NUMBA_CACHE_DIR`` that start loads machine code instead of compiling it. ``prewarm``
does the same start here, at install, from the same files: every kernel the chain calls
is compiled (or loaded) and written to the cache. The report lists, per kernel, the
compiled signatures and numba's own cache statistics (hits and misses of this process),
so a second run shows from numba itself that nothing was compiled.

``NUMBA_CACHE_DIR`` must be set before numba is imported: call :func:`prewarm` in a fresh
process (the CLI does) with the cache directory in the environment.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

CONTROL_FILES = ("control.yaml", "graph.yaml")
#: Packages imported for the kernel census (the car side without the ROS nodes).
SKIP_PREFIXES = ("baja_control.nodes", "baja_control.deploy")


@dataclass(frozen=True)
class KernelReport:
    name: str  # module.function
    signatures: int  # compiled in this process (loaded or built)
    cache_hits: int
    cache_misses: int
    cache_files: int  # index files of this kernel in the cache directory


def car_side_dispatchers() -> dict[str, Any]:
    """Every numba dispatcher defined in baja_control (module.function -> dispatcher)."""
    from numba.core.registry import CPUDispatcher

    import baja_control

    found: dict[str, Any] = {}
    for info in pkgutil.walk_packages(baja_control.__path__, "baja_control."):
        if info.name.startswith(SKIP_PREFIXES):
            continue
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, CPUDispatcher) and value.py_func.__module__ == info.name:
                found[f"{info.name}.{value.py_func.__name__}"] = value
    return dict(sorted(found.items()))


def run_first_cycle(config_dir: Path | None = None) -> None:
    """Build the control stack's chain from the parameter files and run its warm-up cycle."""
    from baja_control.control.params import SystemControllerParams
    from baja_control.damper_controller import DamperControllerParams
    from baja_control.graph.chain import build_chain
    from baja_control.graph.node_params import DamperControllerNodeParams, SystemControllerNodeParams
    from baja_control.params.loader import load_params_files
    from baja_control.params.paths import resolve_config
    from baja_control.vehicle import load_vehicle_description

    def path(name: str) -> Path:
        return config_dir / name if config_dir is not None else resolve_config(name, "config")

    files: list[str | Path] = [path(f) for f in CONTROL_FILES]
    system = load_params_files(files, SystemControllerNodeParams, "system_controller")
    damper = load_params_files(files, DamperControllerNodeParams, "damper_controller")
    vehicle_file = system.graph.vehicle_file
    if config_dir is not None and not Path(vehicle_file).is_absolute():
        vehicle_file = str(config_dir / vehicle_file)
    chain = build_chain(
        load_vehicle_description(vehicle_file),
        control=system.narrow(SystemControllerParams),
        damper=damper.narrow(DamperControllerParams),
        estimator=system.graph.estimator,
    )
    chain.warm_up()


def cache_index_files(cache_dir: Path, qualified: str) -> int:
    module, _, func = qualified.rpartition(".")
    stem = module.rpartition(".")[2]
    return sum(1 for _ in cache_dir.rglob(f"{stem}.{func}-*.nbi"))


def prewarm(cache_dir: Path, config_dir: Path | None = None) -> list[KernelReport]:
    """Run the first control cycle; report every car-side kernel's compile and cache state."""
    dispatchers = car_side_dispatchers()
    run_first_cycle(config_dir)
    reports = []
    for name, disp in dispatchers.items():
        stats = disp.stats
        reports.append(
            KernelReport(
                name=name,
                signatures=len(disp.signatures),
                cache_hits=sum(stats.cache_hits.values()),
                cache_misses=sum(stats.cache_misses.values()),
                cache_files=cache_index_files(cache_dir, name),
            )
        )
    return reports
