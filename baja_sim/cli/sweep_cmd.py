"""``baja sweep``: passive factor x gain grids for ride or handling (seed Ch. 5, Fig. 5-6 to 5-9,
5-18 to 5-22), resumable, on both cores or on Dask.

Writes into ``--out``: ``points.jsonl`` (one record per finished point; a restarted sweep
skips those), ``sweep.csv`` (columns control, gain, c_fac, bias, damper, then every metric
key of ``baja ride --json`` / ``baja handling --json``, 4-corner lists as ``_FL.._RR``),
``sweep.json``; ``--plot DIR`` writes the PNG figures. Ideal damper + true states run batched in one numba
kernel; ``--damper model`` / ``--estimator sensors`` run the single-run closed loop per point.
The batched path has no damper controller, so its records lack the damper-controller
statistics of ``baja ride --law ... --json`` (mean_current_a, saturation_pct,
mode_switches, watchdog_events); every other key is there and equal to the single run.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_control.names import DAMPER_MODES, ESTIMATORS, SWEEP_LAWS, SWEEP_TESTS, Scenario
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases, refuse_ignored, retired_flag
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    p = sub.add_parser("sweep", help="passive factor x control gain sweep (ride or handling), resumable")
    p.add_argument("--scenario", required=True, choices=SWEEP_TESTS, help="the ride, or a handling manoeuvre")
    p.add_argument("--law", required=True, choices=SWEEP_LAWS, help="control law")
    p.add_argument(
        "--gains-nspm", required=True, metavar="START:STOP:STEP", help="control gains G [N s/m], STOP inclusive"
    )
    p.add_argument(
        "--c-fac", required=True, metavar="START:STOP:STEP", help="passive damping factors 0..1, STOP inclusive"
    )
    p.add_argument(
        "--damper",
        default="ideal",
        choices=DAMPER_MODES,
        help="ideal forces (seed Ch. 5.2.2) or the Bouc-Wen plant with the polynomial inverse (Ch. 5.2.3)",
    )
    p.add_argument(
        "--estimator",
        default="truth",
        choices=ESTIMATORS,
        help="controller inputs (default truth: the seed's ADAMS states)",
    )
    p.add_argument("--bias", type=float, default=None, help="hybrid bias a (eq. 8; default from config/control.yaml)")
    p.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output directory (resumes the same grid; another sweep there is refused)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="replace the sweep.csv / sweep.json of another sweep in --out (nothing else is deleted)",
    )
    p.add_argument("--executor", default="local", choices=("local", "dask"))
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (default: a LocalCluster on 127.0.0.1)")
    p.add_argument("--workers", type=int, default=2, help="processes (local Python path / Dask LocalCluster)")
    p.add_argument(
        "--batch-size", type=int, default=None, help="points per batch/task (default 16 batched, 1 otherwise)"
    )
    p.add_argument("--road", default=None, help="ride road (as baja ride; default belgian_block)")
    p.add_argument("--speed-kmh", type=float, default=None, help="speed [km/h] (defaults of baja ride / baja handling)")
    p.add_argument("--duration-s", type=float, default=None, help="ride duration [s] (as baja ride; default 20)")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="random road seed of the ride (iso8608 synthesis, Belgian block continuation; default 0)",
    )
    add_vehicle_option(p)
    p.add_argument("--control-config", default=None, help="control parameter file")
    p.add_argument("--plot", default=None, metavar="DIR", help="write the PNG figures into DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_json_flag(p)
    deprecated_aliases(
        p,
        {"--test": "--scenario", "--control": "--law", "--gains": "--gains-nspm", "--duration": "--duration-s"},
    )
    deprecated_aliases(p, {"--config": "--vehicle"})
    retired_flag(p, "--no-plots", "the figures are written only with --plot DIR")
    p.set_defaults(func=main_sweep)


#: Options only the ride reads: a handling manoeuvre drives its own course, speed aside.
RIDE_ONLY = {"road": "--road", "duration_s": "--duration-s", "seed": "--seed"}


def spec_from_args(args: argparse.Namespace):
    from baja_sim.api import SweepSpec
    from baja_sim.studies.grid import parse_range

    if args.scenario != Scenario.RIDE:
        refuse_ignored(args, RIDE_ONLY, f"only the ride reads it; the {args.scenario} drives its own course")
    return SweepSpec(
        test=args.scenario,
        control=args.law,
        gains=tuple(parse_range(args.gains_nspm, "--gains-nspm")),
        c_facs=tuple(parse_range(args.c_fac, "--c-fac")),
        bias=args.bias,
        damper=args.damper,
        estimator=args.estimator,
        road=args.road or "belgian_block",
        speed_kmh=args.speed_kmh,
        duration_s=20.0 if args.duration_s is None else args.duration_s,
        seed=args.seed or 0,
        control_config=args.control_config,
        vehicle_overlays=tuple(args.vehicle),
    )


def main_sweep(args: argparse.Namespace) -> int:
    import time
    from pathlib import Path

    from baja_sim.api import control_file, run_sweep, vehicle_files
    from baja_sim.studies.runner import grid_table

    spec = spec_from_args(args)
    files = [
        *vehicle_files(spec.config, spec.vehicle_overlays),
        control_file(spec.control_config, key="--control-config"),
    ]
    t0 = time.perf_counter()
    records = run_sweep(
        spec,
        args.out,
        executor=args.executor,
        batch_size=args.batch_size,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.quiet,
        force=args.force,
    )
    wall = time.perf_counter() - t0
    out = Path(args.out)
    summary: dict[str, Any] = {
        "scenario": spec.test,
        "control": spec.control,
        "points": len(records),
        "wall_s": wall,
        "files": [str(out / "sweep.csv"), str(out / "sweep.json")],
        "config": [str(f) for f in files],
    }
    if spec.test == Scenario.RIDE:
        cf, gs, Z = grid_table(records, "weighted_rms_wb")
        import numpy as np

        i, j = np.unravel_index(int(np.nanargmin(Z)), Z.shape)
        summary["best"] = {"c_fac": float(cf[i]), "gain_nspm": float(gs[j]), "weighted_rms_wb": float(Z[i, j])}
    if args.plot:
        from baja_sim.studies.figures import handling_figures, ride_figures

        car = " + ".join(Path(f).name for f in files[:-1])
        title = f"{spec.test}, {spec.control} law ({spec.damper} damper), car {car}"
        summary["files"] += (
            ride_figures(records, Path(args.plot), title, option="--plot")
            if spec.test == Scenario.RIDE
            else handling_figures(records, out, Path(args.plot), title, option="--plot", course=spec.scenario().course)
        )
    title = (
        f"sweep {spec.test}: {spec.control} law over {len(spec.c_facs)} c_fac x {len(spec.gains)} gains "
        f"({spec.damper} damper, {spec.estimator} estimator)"
    )
    emit(summary, args.json, title=title)
    return 0
