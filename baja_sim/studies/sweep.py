"""Passive factor x gain sweeps (seed Ch. 5.2-5.3, Fig. 5-6 to 5-9 and 5-18 to 5-22).

A :class:`~baja_sim.api.SweepSpec` names the test (``ride`` with the defaults of
``baja ride``, or a handling manoeuvre with those of ``baja handling``), the law and the two
axes. :func:`evaluate_points` runs a list of points and returns one record per point: the
point's settings plus every figure of the single run (:func:`baja_sim.api.run_ride` /
:func:`baja_sim.api.run_handling`, what ``baja ride --json`` / ``baja handling --json`` print).

Two paths, same numbers (test/unit/studies proves it):

- ideal damper + true states (the seed's Ch. 5.2.2 / 5.3.2 "ideal forces"): all points of a
  chunk in one numba kernel (:mod:`baja_sim.studies.batch_control`); a ride chunk whose
  traces are not kept writes only the channels the ride summary reads;
- anything else (``damper='model'``, ``estimator='sensors'``): the Python closed loop of
  the single run per point (:func:`run_point`).

Both paths take the vehicle, control and scenario of a point from the same functions of
:mod:`baja_sim.api` (load_vehicle, control_settings, the spec's scenario and summaries).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from baja_control.names import DamperMode, Estimator, Scenario
from baja_sim.api import (
    SWEEP_CONTROLS,
    TESTS,
    RunResult,
    SweepSpec,
    control_settings,
    handling_summary,
    ride_summary,
    run_handling,
    run_ride,
    with_c_fac,
)
from baja_sim.studies.grid import SweepPoint

__all__ = ["SWEEP_CONTROLS", "TESTS", "SweepSpec", "evaluate_chunks", "evaluate_points", "run_point", "uses_kernel"]

#: Trace channels kept per handling point for the time-trace figures (Fig. 5-18 to 5-22).
TRACE_RATE_HZ = 100.0


def _control_columns(point: SweepPoint) -> dict[str, Any]:
    return {
        "test": point.test,
        "control": point.control,
        "gain_nspm": point.gain,
        "c_fac": point.c_fac,
        "bias": point.bias,
        "damper": point.damper,
        "estimator": point.estimator,
    }


def compact_trace(trace) -> dict[str, np.ndarray]:
    """The channels of Fig. 5-18 to 5-22 at 100 Hz (angles, rates, tyre forces, path, accel)."""
    t = np.asarray(trace.time_s)
    step = max(1, int(round(1.0 / (TRACE_RATE_HZ * float(np.median(np.diff(t)))))))
    s = slice(None, None, step)
    return {
        "time_s": t[s],
        "euler_rad": trace.euler_rad[s],
        "angular_velocity_body_radps": trace.angular_velocity_body_radps[s],
        "tyre_vertical_force_n": trace.tyre_vertical_force_n[s],
        "position_m": trace.position_m[s],
        "accel_body_mps2": trace.accel_body_mps2[s],
        "mr_damper_force_n": trace.mr_damper_force_n[s],
    }


def run_point(spec: SweepSpec, point: SweepPoint) -> RunResult:
    """The single run of ``point``: :func:`baja_sim.api.run_ride` / :func:`~baja_sim.api.run_handling`."""
    vehicle = spec.vehicle(c_fac=point.c_fac)
    settings = control_settings(spec.choice(point), spec.handling, spec.control_config)
    if spec.handling:
        return run_handling(spec.handling_spec(), vehicle, settings)
    return run_ride(spec.ride_spec(), vehicle, settings)


def uses_kernel(spec: SweepSpec) -> bool:
    return spec.damper == DamperMode.IDEAL and spec.estimator == Estimator.TRUTH


def evaluate_points(spec: SweepSpec, points: Sequence[SweepPoint], keep_traces: bool | None = None) -> list[dict]:
    """Records (settings + metrics, and ``trace`` for handling tests) of ``points``, in order."""
    keep = spec.handling if keep_traces is None else keep_traces
    if not points:
        return []
    if not uses_kernel(spec):
        out = []
        for p in points:
            run = run_point(spec, p)
            rec = {**run.summary, **_control_columns(p)}
            if keep:
                rec["trace"] = compact_trace(run.trace)
            out.append(rec)
        return out
    return _evaluate_kernel(spec, points, keep)


def point_settings(spec: SweepSpec, points: Sequence[SweepPoint], base=None) -> list:
    """ClosedLoopSettings of each point, as :func:`baja_sim.api.control_settings` builds them.

    The control file is read once (for the first point, or ``base``: settings of a point of
    the same spec and control); the other points differ from it only in the law's gain and
    bias, which are replaced (the test suite checks the result equals control_settings
    point by point).
    """
    if not points:
        return []
    base_control = spec.control
    if base is None:
        base = control_settings(spec.choice(points[0]), spec.handling, spec.control_config)
        base_control = points[0].control
    out = []
    for p in points:
        if p.control != base_control:
            out.append(control_settings(spec.choice(p), spec.handling, spec.control_config))
            continue
        law = base.control.law.replace(gain_nspm=float(p.gain), bias=float(p.bias))
        out.append(replace(base, control=base.control.replace(law=law)))
    return out


class KernelContext:
    """What the kernel path reads once per sweep instead of once per chunk: the scenario, the
    base closed-loop settings and the vehicle file (each chunk reading the files and building
    the road again cost about 0.6 s: 17 s of a 28-chunk grid). The results are those of
    per-chunk reading (same functions, same files; the files must not change mid-sweep).
    """

    def __init__(self, spec: SweepSpec) -> None:
        self.spec = spec
        self.scenario = spec.scenario()
        self.base = control_settings(spec.choice(spec.points()[0]), spec.handling, spec.control_config)
        self._vehicle = spec.vehicle()
        self._vp: dict[float, Any] = {}

    def vehicle_params(self, point: SweepPoint):
        """The vehicle at the point's c_fac."""
        if point.c_fac not in self._vp:
            self._vp[point.c_fac] = with_c_fac(self._vehicle, point.c_fac)
        return self._vp[point.c_fac]


@dataclass
class KernelChunk:
    """A simulated chunk, waiting for its metrics."""

    points: Sequence[SweepPoint]
    params: list
    controls: list
    traces: list
    scenario: Any


def kernel_fields(spec: SweepSpec, keep: bool) -> tuple[str, ...] | None:
    """The trace fields a kernel chunk must keep: those the ride summary reads when no trace
    is kept (ride tests), else None (every field: handling metrics and compact traces)."""
    from baja_sim.studies.batch_control import RIDE_SUMMARY_FIELDS

    return RIDE_SUMMARY_FIELDS if spec.test == Scenario.RIDE and not keep else None


def _prepare_kernel(spec: SweepSpec, points: Sequence[SweepPoint], ctx: KernelContext, fields: Sequence[str] | None):
    """(chunk without traces, ControlledBatch) of ``points``; ``fields``: trace fields to keep."""
    from baja_sim.studies.batch_control import BatchControl, ControlledBatch

    settings = point_settings(spec, points, base=ctx.base)
    params, controls = [], []
    for p, st in zip(points, settings):
        params.append(ctx.vehicle_params(p))
        controls.append(BatchControl.from_settings(st, params[-1].mr_damper.force_limits_n))
    batch = ControlledBatch(
        ctx.scenario,
        params,
        controls,
        control_period_s=settings[0].control.period_s,
        latency_s=settings[0].latency_s,
        fields=fields,
    )
    return KernelChunk(points, params, controls, [], ctx.scenario), batch


def simulate_kernel(
    spec: SweepSpec, points: Sequence[SweepPoint], ctx: KernelContext | None = None, fields: Sequence[str] | None = None
) -> KernelChunk:
    """Run ``points`` in one kernel call (numba threads); ``fields``: trace fields to keep (None: all)."""
    if ctx is None or ctx.spec != spec:
        ctx = KernelContext(spec)
    ch, batch = _prepare_kernel(spec, points, ctx, fields)
    batch.run_all()
    ch.traces = batch.traces()
    return ch


def kernel_records(spec: SweepSpec, ch: KernelChunk, keep: bool) -> list[dict]:
    """The records of a simulated chunk: the single run's summary of each trace, the point's
    settings, and its compact trace when ``keep``."""
    out = []
    for p, vp, bc, tr in zip(ch.points, ch.params, ch.controls, ch.traces):
        m = (
            handling_summary(spec.handling_spec(), vp, ch.scenario, tr)
            if spec.handling
            else ride_summary(spec.ride_spec(), vp, tr)
        )
        rec = {**m, "gain_nspm": bc.gain_nspm, **_control_columns(p)}
        if keep:
            rec["trace"] = compact_trace(tr)
        out.append(rec)
    return out


def _evaluate_kernel(
    spec: SweepSpec, points: Sequence[SweepPoint], keep: bool, ctx: KernelContext | None = None
) -> list[dict]:
    return kernel_records(spec, simulate_kernel(spec, points, ctx, kernel_fields(spec, keep)), keep)


def evaluate_chunks(
    spec: SweepSpec, chunks: Sequence[Sequence[SweepPoint]], keep_traces: bool | None = None, workers: int | None = None
):
    """Yield ``(chunk, records)`` in order, as :func:`evaluate_points` would give them.
    ``workers``: kernel worker threads (None: numba's thread count, NUMBA_NUM_THREADS).

    Kernel path: the parameter files are read once (:class:`KernelContext`); the runs of the
    next chunk (GIL released) are taken one at a time by one worker thread per numba thread
    while this thread computes the metrics of the current chunk, so the metrics leave no core
    idle and no worker waits at a chunk's end for another one's share of the runs.
    Two chunks of 1 kHz traces are alive at a time: for a ride (only the fields the ride
    summary reads, :func:`kernel_fields`) about 90 MB each for 16 x 20 s, with full traces
    (handling tests) about 0.3 GB.
    """
    keep = spec.handling if keep_traces is None else keep_traces
    chunks = [c for c in chunks if c]
    if not uses_kernel(spec):
        for c in chunks:
            yield c, evaluate_points(spec, c, keep)
        return
    if not chunks:
        return
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    import numba

    ctx = KernelContext(spec)
    fields = kernel_fields(spec, keep)
    queued: deque = deque()  # (chunk, prepared chunk, batch, futures of its runs), in order

    def launch(pool, c) -> None:
        ch, batch = _prepare_kernel(spec, c, ctx, fields)
        queued.append((c, ch, batch, [pool.submit(batch.run, b) for b in range(len(batch))]))

    # one worker per numba thread takes the runs one at a time, in order: the next chunk's runs
    # are queued behind the current one's, so no worker waits for another at a chunk's end
    n_workers = numba.get_num_threads() if workers is None else max(1, int(workers))
    with ThreadPoolExecutor(max_workers=n_workers, thread_name_prefix="sweep-kernel") as pool:
        try:
            for c in chunks[:2]:
                launch(pool, c)
            for i in range(len(chunks)):
                c, ch, batch, futs = queued.popleft()
                for f in futs:
                    f.result()
                ch.traces = batch.traces()
                recs = kernel_records(spec, ch, keep)
                del ch, batch, futs
                if i + 2 < len(chunks):
                    launch(pool, chunks[i + 2])
                yield c, recs
        finally:
            for _, _, _, futs in queued:
                for f in futs:
                    f.cancel()
