"""One small study grid for many vehicles (an ensemble) in the batch kernel.

Every (vehicle, point) pair of a sub-grid goes into kernel calls of ``chunk`` runs (numba
threads over the runs of a call: the cost is the runs, not the vehicles), ideal forces on
true states, records exactly as :func:`baja_sim.studies.sweep.evaluate_points` gives them.
Every vehicle runs on the first one's effective road, so a member's figures do not depend on
which chunk it ran in.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from baja_sim.api import SweepSpec


@dataclass(frozen=True)
class SubGrid:
    """``study``: the results key the records go to; ``test``: ride / single_lane_change;
    ``law``: the control law; ``gains`` [N s/m] x ``c_facs`` [1]."""

    study: str
    test: str
    law: str
    gains: tuple[float, ...]
    c_facs: tuple[float, ...]


#: Memory per kernel call: 16 ride runs of 20 s keep about 90 MB of trace fields.
DEFAULT_CHUNK = 16


def run_grid(
    vehicles: Sequence[Any],
    grid: Sequence[SubGrid],
    duration_s: float = 20.0,
    chunk: int = DEFAULT_CHUNK,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, list[dict[str, Any]]]]:
    """Per vehicle (VehicleParams), its results: study key -> records of ``grid``."""
    from baja_sim.calibrate.experiments import fixed_road_scenario, with_c_fac
    from baja_sim.studies.batch_control import BatchControl, simulate_controlled_batch
    from baja_sim.studies.sweep import KernelChunk, KernelContext, kernel_fields, kernel_records, point_settings

    out: list[dict[str, list[dict[str, Any]]]] = [{g.study: [] for g in grid} for _ in vehicles]
    at_c_fac: dict[tuple[int, float], Any] = {}

    def vp(m: int, c: float) -> Any:
        if (m, c) not in at_c_fac:
            at_c_fac[(m, c)] = with_c_fac(vehicles[m], c)
        return at_c_fac[(m, c)]

    for g in grid:
        spec = SweepSpec(g.test, g.law, g.gains, g.c_facs, duration_s=duration_s)
        ctx = KernelContext(spec)
        scenario = fixed_road_scenario(ctx.scenario, vehicles[0])
        pairs = [(m, p) for m in range(len(vehicles)) for p in spec.points()]
        for j in range(0, len(pairs), chunk):
            part = pairs[j : j + chunk]
            points = [p for _, p in part]
            settings = point_settings(spec, points, base=ctx.base)
            params = [vp(m, p.c_fac) for m, p in part]
            controls = [BatchControl.from_settings(st, pr.mr_damper.force_limits_n) for st, pr in zip(settings, params)]
            traces = simulate_controlled_batch(
                scenario,
                params,
                controls,
                control_period_s=settings[0].control.period_s,
                latency_s=settings[0].latency_s,
                fields=kernel_fields(spec, keep=False),
            )
            recs = kernel_records(spec, KernelChunk(points, params, controls, traces, scenario), keep=False)
            for (m, _), r in zip(part, recs):
                out[m][g.study].append(r)
        if progress:
            progress(f"{g.study}: {g.test}, {g.law}, {len(pairs)} runs done for {len(vehicles)} vehicles")
    return out
