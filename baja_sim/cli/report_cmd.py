"""``baja report study``: the Ch. 5 study of the dissertation "Controllable suspension design using
magnetorheological fluid" (University of Pretoria) on our model: Table 5-1 and Fig. 5-6 to 5-9,
5-18 to 5-22 with the dissertation's numbers side by side, computed trend checks, the answer to
its open question (decision strategy on combined scenarios) and, for an identified vehicle,
which of its conclusions hold across the calibration ensemble and what measurement settles each
one that does not. Resumable: the sweeps and runs are kept under ``--out`` and a rerun only redoes
what is missing. ``baja report seed`` is the same command under its former name (deprecated).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option, vehicle_paths

REPORT = "study"
#: Former name of ``study``: accepted for one release with a notice, not listed in the help.
DEPRECATED = {"seed": REPORT}


def register(sub: Any) -> None:
    from baja_sim.studies.report.report import DEFAULT_MEMBERS, STUDIES

    p = sub.add_parser(
        "report",
        help="generated study reports (study: the dissertation's Ch. 5 on our model, Table 5-1 side by side)",
    )
    p.add_argument("which", metavar=REPORT, help="which report: 'study' (the dissertation's Ch. 5 study)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (report.md, figures/, sweeps/)")
    p.add_argument("--executor", default="local", choices=("local", "dask"), help="where the ride grids run")
    p.add_argument(
        "--duration-s", type=float, default=20.0, help="ride duration [s] (default 20 s, as the dissertation)"
    )
    add_vehicle_option(
        p,
        help="vehicle file laid over vehicle.yaml of the configuration directory for every study (an identified "
        "fragment of baja calibrate --out, a whole car); repeatable, later files win; adds the validation sections "
        "and the conclusions across the ensemble",
    )
    p.add_argument(
        "--ensemble",
        default=None,
        metavar="FILE",
        help="ensemble file of the calibration (default: <stem>.ensemble.json beside the one --vehicle file that "
        "has one; two such files need --ensemble)",
    )
    p.add_argument(
        "--studies",
        default="full",
        choices=STUDIES,
        help="full: every study grid (minutes); quick: the validation sections and the conclusions (needs "
        "--vehicle); conclusions: only the conclusions across the ensemble (needs --vehicle)",
    )
    p.add_argument(
        "--members",
        type=int,
        default=DEFAULT_MEMBERS,
        metavar="N",
        help=f"ensemble members the conclusions evaluate, the identified set included (default {DEFAULT_MEMBERS}; "
        "46 runs each)",
    )
    p.add_argument(
        "--validation-duration-s",
        type=float,
        default=20.0,
        help="ride duration of the validation and conclusion grids [s] (default 20, as the full grids)",
    )
    p.add_argument("--no-sensitivity", action="store_true", help="skip the finite-difference sensitivity table")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    add_json_flag(p)
    deprecated_aliases(p, {"--duration": "--duration-s", "--validation-duration": "--validation-duration-s"})
    p.set_defaults(func=main_report)


def main_report(args: argparse.Namespace) -> int:
    from pathlib import Path

    from baja_control.errors import ConfigError, missing_file
    from baja_sim.api import control_file
    from baja_sim.studies.report.report import run_report

    if args.which in DEPRECATED:
        print(
            f"baja report {args.which}: deprecated name, use 'baja report {DEPRECATED[args.which]}' "
            "(the old name goes in the next release)",
            file=sys.stderr,
        )
    elif args.which != REPORT:
        raise ConfigError(f"report: {args.which!r}; expected '{REPORT}'")
    if not args.validation_duration_s > 1.0:
        raise ConfigError(f"--validation-duration-s: value {args.validation_duration_s!r}; expected > 1 s")
    if args.members < 1:
        raise ConfigError(f"--members: value {args.members!r}; expected at least 1 (the identified set)")
    if args.ensemble is not None and not Path(args.ensemble).is_file():
        raise ConfigError(missing_file("--ensemble", args.ensemble, "expected a file written by baja calibrate"))
    vehicles = vehicle_paths(args)  # the base first; one line naming --vehicle for a file that is no vehicle file
    files = (*(str(f) for f in vehicles), str(control_file()))
    summary = run_report(
        Path(args.out),
        progress=not args.quiet,
        duration_s=args.duration_s,
        executor=args.executor,
        vehicle=vehicles[1:],
        ensemble=Path(args.ensemble) if args.ensemble else None,
        studies=args.studies,
        validation_duration_s=args.validation_duration_s,
        sensitivity=not args.no_sensitivity,
        members=args.members,
    )
    from dataclasses import replace

    summary = replace(summary, config=files)
    title = f"report study ({args.studies}): the dissertation's Ch. 5 on our model" + (
        f", car {' + '.join(f.name for f in vehicles[1:])} over vehicle.yaml" if args.vehicle else ", car vehicle.yaml"
    )
    emit(summary.to_json() if args.json else summary.brief(), args.json, title=title)
    return 0
