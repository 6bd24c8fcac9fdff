"""Passive factor x gain sweeps (seed Ch. 5.2-5.3, Fig. 5-6 to 5-9 and 5-18 to 5-22).

A :class:`SweepSpec` names the test (``ride`` with the defaults of ``baja ride``, or a
handling manoeuvre with those of ``baja handling``), the law and the two axes.
:func:`evaluate_points` runs a list of points and returns one record per point: the point's
settings plus every metric key of ``baja ride --json`` / ``baja handling --json``.

Two paths, same numbers (test/unit/studies proves it):

- ideal damper + true states (the seed's Ch. 5.2.2 / 5.3.2 "ideal forces"): all points of a
  chunk in one numba kernel (:mod:`baja_sim.studies.batch_control`); a ride chunk whose
  traces are not kept writes only the channels the ride summary reads;
- anything else (``--damper model``, ``estimator='sensors'``): the Python closed loop of
  ``baja ride``/``baja handling`` per point (the CLI's own functions).

The CLI-level argument namespace is built here once (:func:`point_args`) so both paths and
the single-run commands take their vehicle, control and scenario settings from the same
functions (ride_cmd / handling_cmd / control_options).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
from typing import Any, Sequence

import numpy as np

from baja_control.errors import ConfigError
from baja_sim.studies.grid import SweepPoint

TESTS = ("ride", "single_lane_change", "slalom", "double_lane_change")
SWEEP_CONTROLS = ("skyhook", "groundhook", "hybrid")
#: Trace channels kept per handling point for the time-trace figures (Fig. 5-18 to 5-22).
TRACE_RATE_HZ = 100.0


@dataclass(frozen=True)
class SweepSpec:
    """What to sweep. ``bias`` None: the configured bias (config/control.yaml)."""

    test: str
    control: str
    gains: tuple[float, ...]
    c_facs: tuple[float, ...]
    bias: float | None = None
    damper: str = "ideal"
    estimator: str = "truth"
    road: str = "belgian_block"
    speed_kmh: float | None = None
    duration_s: float = 20.0
    seed: int = 0
    config: str | None = None
    control_config: str | None = None

    def __post_init__(self) -> None:
        if self.test not in TESTS:
            raise ConfigError(f"sweep: test = {self.test!r}; expected one of {list(TESTS)}")
        if self.control not in SWEEP_CONTROLS:
            raise ConfigError(f"sweep: control = {self.control!r}; expected one of {list(SWEEP_CONTROLS)}")
        if self.damper not in ("ideal", "model"):
            raise ConfigError(f"sweep: damper = {self.damper!r}; expected 'ideal' or 'model'")
        if self.estimator not in ("truth", "sensors"):
            raise ConfigError(f"sweep: estimator = {self.estimator!r}; expected 'truth' or 'sensors'")
        for c in self.c_facs:
            if not 0.0 <= c <= 1.0:
                raise ConfigError(f"sweep: c_fac {c!r}; expected 0 <= c_fac <= 1")
        for g in self.gains:
            if not g >= 0.0:
                raise ConfigError(f"sweep: gain {g!r}; expected >= 0 N s/m")
        if self.bias is not None and not 0.0 <= self.bias <= 1.0:
            raise ConfigError(f"sweep: bias {self.bias!r}; expected 0 <= a <= 1")

    @property
    def handling(self) -> bool:
        return self.test != "ride"

    def points(self) -> list[SweepPoint]:
        bias = self.bias if self.bias is not None else _configured_bias(self)
        return [SweepPoint(self.test, self.control, float(g), float(c), float(bias), self.damper, self.estimator)
                for c in self.c_facs for g in self.gains]

    def scenario_key(self) -> dict:
        from baja_sim.road.spec import canonical_road_spec

        # the road with its defaults spelled out: a changed default is a different scenario
        return {"road": canonical_road_spec(self.road), "speed_kmh": self.speed_kmh, "duration_s": self.duration_s, "seed": self.seed,
                "config": self.config, "control_config": self.control_config}


def _configured_bias(spec: SweepSpec) -> float:
    args = point_args(spec, SweepPoint(spec.test, spec.control, 0.0, 1.0, 1.0, spec.damper, spec.estimator), bias=None)
    from baja_sim.cli.control_options import settings_from_args

    return float(settings_from_args(args, handling=spec.handling).control.law.bias)


def point_args(spec: SweepSpec, point: SweepPoint, bias: float | None | str = "point") -> argparse.Namespace:
    """The namespace ``baja ride``/``baja handling`` would parse for this point."""
    ns = argparse.Namespace(
        c_fac=point.c_fac, config=spec.config, plot=None, json=True,
        control=point.control, gain=point.gain, bias=point.bias if bias == "point" else bias,
        damper=point.damper, estimator=point.estimator, control_config=spec.control_config)
    if spec.test == "ride":
        ns.road, ns.duration, ns.seed = spec.road, spec.duration_s, spec.seed
        ns.speed_kmh = 25.0 if spec.speed_kmh is None else spec.speed_kmh
    else:
        ns.maneuver, ns.speed_kmh = spec.test, spec.speed_kmh
    return ns


def _control_columns(point: SweepPoint) -> dict[str, Any]:
    return {"test": point.test, "control": point.control, "gain": point.gain, "c_fac": point.c_fac,
            "bias": point.bias, "damper": point.damper, "estimator": point.estimator}


def ride_metrics(args: argparse.Namespace, params, trace) -> dict[str, Any]:
    """Exactly the summary of :func:`baja_sim.cli.ride_cmd.run_ride` for ``trace``."""
    from baja_sim.evaluation import ride_summary

    return {"road": args.road, "speed_kmh": args.speed_kmh, "c_fac": params.passive_damper.c_fac,
            **ride_summary(trace, bump_stop_onset_m=params.spring.bump_stop_onset_m)}


def handling_metrics(args: argparse.Namespace, params, scenario, trace) -> dict[str, Any]:
    """Exactly the summary of :func:`baja_sim.cli.handling_cmd.run_handling` for ``trace``."""
    from baja_sim.evaluation import handling_summary

    out = {"maneuver": args.maneuver, "c_fac": params.passive_damper.c_fac, **handling_summary(trace)}
    if scenario.path is not None:
        err = trace.position_m[:, 1] - scenario.path.y_at(trace.position_m[:, 0])
        out["path_error_max_m"] = float(np.max(np.abs(err)))
    return out


def compact_trace(trace) -> dict[str, np.ndarray]:
    """The channels of Fig. 5-18 to 5-22 at 100 Hz (angles, rates, tyre forces, path, accel)."""
    t = np.asarray(trace.time_s)
    step = max(1, int(round(1.0 / (TRACE_RATE_HZ * float(np.median(np.diff(t)))))))
    s = slice(None, None, step)
    return {"time_s": t[s], "euler_rad": trace.euler_rad[s], "angular_velocity_body_radps": trace.angular_velocity_body_radps[s],
            "tyre_vertical_force_n": trace.tyre_vertical_force_n[s], "position_m": trace.position_m[s],
            "accel_body_mps2": trace.accel_body_mps2[s], "mr_damper_force_n": trace.mr_damper_force_n[s]}


def _run_python_point(spec: SweepSpec, point: SweepPoint):
    """The single-run command path: controller_from_args + run_ride / run_handling."""
    from baja_sim.cli import control_options, handling_cmd, ride_cmd

    args = point_args(spec, point)
    params = ride_cmd.build_vehicle_params(args)
    ctl, plant = control_options.controller_from_args(args, params, handling=spec.handling)
    if spec.handling:
        summary, trace = handling_cmd.run_handling(args, controller=ctl, plant=plant)
    else:
        summary, trace = ride_cmd.run_ride(args, controller=ctl, plant=plant)
    return {**summary, **control_options.control_summary(ctl)}, trace


def uses_kernel(spec: SweepSpec) -> bool:
    return spec.damper == "ideal" and spec.estimator == "truth"


def evaluate_points(spec: SweepSpec, points: Sequence[SweepPoint], keep_traces: bool | None = None) -> list[dict]:
    """Records (settings + metrics, and ``trace`` for handling tests) of ``points``, in order."""
    keep = spec.handling if keep_traces is None else keep_traces
    if not points:
        return []
    if not uses_kernel(spec):
        out = []
        for p in points:
            summary, trace = _run_python_point(spec, p)
            rec = {**summary, **_control_columns(p)}
            if keep:
                rec["trace"] = compact_trace(trace)
            out.append(rec)
        return out
    return _evaluate_kernel(spec, points, keep)


def point_settings(spec: SweepSpec, points: Sequence[SweepPoint], base=None) -> list:
    """ClosedLoopSettings of each point, as control_options.settings_from_args builds them.

    The parameter files are read once (settings_from_args on the first point, or ``base``:
    settings of a point of the same spec and control); the other points differ from it only
    in the law's gain and bias, which are replaced (the test suite checks the result equals
    settings_from_args point by point).
    """
    from baja_sim.cli import control_options

    if not points:
        return []
    base_control = spec.control
    if base is None:
        base = control_options.settings_from_args(point_args(spec, points[0]), handling=spec.handling)
        base_control = points[0].control
    out = []
    for p in points:
        if p.control != base_control:
            out.append(control_options.settings_from_args(point_args(spec, p), handling=spec.handling))
            continue
        law = base.control.law.replace(gain_nspm=float(p.gain), bias=float(p.bias))
        out.append(replace(base, control=base.control.replace(law=law)))
    return out


class KernelContext:
    """What the kernel path reads once per sweep instead of once per chunk: the scenario, the
    base closed-loop settings and one VehicleParams per passive level (each is 5 YAML files
    and a road build, about 0.6 s a chunk: 17 s of a 28-chunk grid). The results are those
    of per-chunk reading (same functions, same files; the files must not change mid-sweep).
    """

    def __init__(self, spec: SweepSpec) -> None:
        from baja_sim.cli import control_options, handling_cmd, ride_cmd

        self.spec = spec
        p0 = spec.points()[0]
        args0 = point_args(spec, p0)
        self.scenario = handling_cmd.build_handling_scenario(args0) if spec.handling else ride_cmd.build_ride_scenario(args0)
        self.base = control_options.settings_from_args(args0, handling=spec.handling)
        self._vp: dict[float, Any] = {}

    def vehicle_params(self, point: SweepPoint, args: argparse.Namespace):
        from baja_sim.cli import ride_cmd

        if point.c_fac not in self._vp:
            self._vp[point.c_fac] = ride_cmd.build_vehicle_params(args)
        return self._vp[point.c_fac]


@dataclass
class _KernelChunk:
    """A simulated chunk, waiting for its metrics."""

    points: Sequence[SweepPoint]
    args: list
    params: list
    controls: list
    traces: list
    scenario: Any


def kernel_fields(spec: SweepSpec, keep: bool) -> tuple[str, ...] | None:
    """The trace fields a kernel chunk must keep: those the ride summary reads when no trace
    is kept (ride tests), else None (every field: handling metrics and compact traces)."""
    from baja_sim.studies.batch_control import RIDE_SUMMARY_FIELDS

    return RIDE_SUMMARY_FIELDS if spec.test == "ride" and not keep else None


def _prepare_kernel(spec: SweepSpec, points: Sequence[SweepPoint], ctx: KernelContext,
                    fields: Sequence[str] | None):
    """(chunk without traces, ControlledBatch) of ``points``; ``fields``: trace fields to keep."""
    from baja_sim.studies.batch_control import BatchControl, ControlledBatch

    settings = point_settings(spec, points, base=ctx.base)
    params, controls, argss = [], [], []
    for p, st in zip(points, settings):
        a = point_args(spec, p)
        params.append(ctx.vehicle_params(p, a))
        controls.append(BatchControl.from_settings(st, params[-1].mr_damper.force_limits_n))
        argss.append(a)
    batch = ControlledBatch(ctx.scenario, params, controls, control_period_s=settings[0].control.period_s,
                            latency_s=settings[0].latency_s, fields=fields)
    return _KernelChunk(points, argss, params, controls, [], ctx.scenario), batch


def _simulate_kernel(spec: SweepSpec, points: Sequence[SweepPoint], ctx: KernelContext | None = None,
                     fields: Sequence[str] | None = None) -> _KernelChunk:
    """Run ``points`` in one kernel call (numba threads); ``fields``: trace fields to keep (None: all)."""
    if ctx is None or ctx.spec != spec:
        ctx = KernelContext(spec)
    ch, batch = _prepare_kernel(spec, points, ctx, fields)
    batch.run_all()
    ch.traces = batch.traces()
    return ch


def _kernel_records(spec: SweepSpec, ch: _KernelChunk, keep: bool) -> list[dict]:
    out = []
    for p, a, vp, bc, tr in zip(ch.points, ch.args, ch.params, ch.controls, ch.traces):
        m = handling_metrics(a, vp, ch.scenario, tr) if spec.handling else ride_metrics(a, vp, tr)
        rec = {**m, "gain_nspm": bc.gain_nspm, **_control_columns(p)}
        if keep:
            rec["trace"] = compact_trace(tr)
        out.append(rec)
    return out


def _evaluate_kernel(spec: SweepSpec, points: Sequence[SweepPoint], keep: bool,
                     ctx: KernelContext | None = None) -> list[dict]:
    return _kernel_records(spec, _simulate_kernel(spec, points, ctx, kernel_fields(spec, keep)), keep)


def evaluate_chunks(spec: SweepSpec, chunks: Sequence[Sequence[SweepPoint]], keep_traces: bool | None = None,
                    workers: int | None = None):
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
                recs = _kernel_records(spec, ch, keep)
                del ch, batch, futs
                if i + 2 < len(chunks):
                    launch(pool, chunks[i + 2])
                yield c, recs
        finally:
            for _, _, _, futs in queued:
                for f in futs:
                    f.cancel()
