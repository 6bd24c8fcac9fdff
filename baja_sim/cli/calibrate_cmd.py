"""``baja calibrate``: identify the unknown vehicle parameters against the seed's measured
figures (ride baseline Wb and wheel RMS, slalom peaks and contact loss, rear droop, total
mass) and write them as a config fragment with their uncertainty. The logic is
:mod:`baja_sim.calibrate`.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    p = sub.add_parser("calibrate", help="fit the unknown vehicle parameters to the seed's measured figures")
    p.add_argument("--out", required=True, metavar="FILE", help="config fragment to write (refused if it exists)")
    p.add_argument(
        "--ensemble-out",
        default=None,
        metavar="FILE",
        help="ensemble file (default: <out stem>.ensemble.json beside --out)",
    )
    p.add_argument(
        "--parameters",
        default=None,
        metavar="FILE",
        help="fitted-parameter table (default config/calibration/parameters.yaml)",
    )
    p.add_argument(
        "--targets", default=None, metavar="FILE", help="measured targets (default config/calibration/targets.yaml)"
    )
    add_vehicle_option(
        p,
        help="vehicle file laid over config/vehicle.yaml as the base car the fit starts from; repeatable, "
        "later files win",
    )
    p.add_argument("--popsize", type=int, default=None, help="differential-evolution population multiplier (default 4)")
    p.add_argument("--maxiter", type=int, default=None, help="differential-evolution generations (default 12)")
    p.add_argument(
        "--polish-nfev",
        type=int,
        default=None,
        help="local least-squares evaluations after the global search (default 8)",
    )
    p.add_argument("--seed", type=int, default=0, help="optimiser seed (results are repeatable)")
    p.add_argument("--ride-duration-s", type=float, default=None, help="ride run length [s] (default 20; --quick 3)")
    p.add_argument("--quick", action="store_true", help="few evaluations, short runs (tests)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    add_json_flag(p)
    deprecated_aliases(p, {"--config": "--vehicle", "--ride-duration": "--ride-duration-s"})
    p.set_defaults(func=main_calibrate)


def main_calibrate(args: argparse.Namespace) -> int:
    from baja_sim.calibrate import config_file
    from baja_sim.calibrate.run import run_calibration, text_report

    for name in ("popsize", "maxiter", "polish_nfev"):
        v = getattr(args, name)
        if v is not None and v < 1:
            from baja_control.errors import ConfigError

            raise ConfigError(f"--{name.replace('_', '-')}: value {v!r}; expected >= 1")
    summary = run_calibration(
        args.out,
        args.parameters,
        args.targets,
        args.vehicle,
        args.ensemble_out,
        args.force,
        args.quick,
        args.popsize,
        args.maxiter,
        args.seed,
        args.ride_duration_s,
        progress=not args.quiet,
        polish_nfev=args.polish_nfev,
    )
    from baja_sim.cli.vehicle_options import vehicle_paths

    files = [
        str(config_file(name))
        for name in (args.parameters or "calibration/parameters.yaml", args.targets or "calibration/targets.yaml")
    ] + [str(f) for f in vehicle_paths(args)]  # the files it read
    if args.json:
        emit({**summary, "config": files}, True)
    else:
        from baja_sim.cli.summary_text import file_lines

        print(text_report(summary))
        print("\n".join(file_lines(files, [])))
    return 0
