"""``baja report seed``: reproduce the seed's Ch. 5 (Table 5-1, Fig. 5-6 to 5-9, 5-18 to 5-22)
with the seed's numbers side by side, computed trend checks, and the answer to its open
question (decision strategy on combined scenarios). Resumable: the sweeps and runs are
kept under ``--out`` and a rerun only redoes what is missing.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    p = sub.add_parser("report", help="generated study reports (seed: reproduce the seed's Ch. 5 and Table 5-1)")
    p.add_argument("which", choices=("seed",), help="which report")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (report.md, figures/, sweeps/)")
    p.add_argument("--executor", default="local", choices=("local", "dask"), help="where the ride grids run")
    p.add_argument("--duration", type=float, default=20.0, help="ride duration [s] (seed-like default 20 s)")
    p.add_argument(
        "--vehicle",
        default=None,
        metavar="FILE",
        help="identified vehicle fragment (baja calibrate --out) over config/vehicle.yaml for every study; "
        "adds the validation sections (seed / before / after / ensemble, sensitivities)",
    )
    p.add_argument(
        "--ensemble",
        default=None,
        metavar="FILE",
        help="ensemble file of the calibration (default: <vehicle stem>.ensemble.json beside --vehicle)",
    )
    p.add_argument(
        "--studies",
        default="full",
        choices=("full", "quick"),
        help="full: every study grid (minutes); quick: only the validation sections (needs --vehicle)",
    )
    p.add_argument(
        "--validation-duration",
        type=float,
        default=20.0,
        help="ride duration of the validation grid [s] (default 20, as the full grids)",
    )
    p.add_argument("--no-sensitivity", action="store_true", help="skip the finite-difference sensitivity table")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    add_json_flag(p)
    p.set_defaults(func=main_report)


def main_report(args: argparse.Namespace) -> int:
    from pathlib import Path

    from baja_control.errors import ConfigError
    from baja_sim.api import control_file, vehicle_file
    from baja_sim.studies.seed_report import run_report

    if not args.validation_duration > 1.0:
        raise ConfigError(f"--validation-duration: value {args.validation_duration!r}; expected > 1 s")
    for name in ("vehicle", "ensemble"):
        f = getattr(args, name)
        if f is not None and not Path(f).is_file():
            raise ConfigError(f"--{name}: {f} does not exist; expected a file written by baja calibrate")
    files = [str(f) for f in (vehicle_file(), args.vehicle, control_file()) if f is not None]
    summary = run_report(
        Path(args.out),
        progress=not args.quiet,
        duration_s=args.duration,
        executor=args.executor,
        vehicle=Path(args.vehicle) if args.vehicle else None,
        ensemble=Path(args.ensemble) if args.ensemble else None,
        studies=args.studies,
        validation_duration_s=args.validation_duration,
        sensitivity=not args.no_sensitivity,
    )
    summary["config"] = files
    if not args.json:
        summary = {k: v for k, v in summary.items() if k in ("report", "vehicle", "config", "checks_hold", "checks")}
    emit(summary, args.json)
    return 0
