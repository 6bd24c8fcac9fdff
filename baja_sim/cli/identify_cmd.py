"""``baja identify cg|inertia|unit DATA...``: vehicle parameters from test-bench data.

cg       one tilt-test CSV -> mass.sprung_mass_kg, cg_from_front_pivot_m, cg_height_m
inertia  one CSV per oscillation run (one axis) -> mass.<axis>_inertia_kgm2
unit     the rig CSVs of one spring-damper unit -> spring.precharge_<corner>_pa,
         spring.gas_column_<corner>_m, passive_damper.forces_<corner>_n, and the
         full-resolution spring / damper tables in their own section

CSV layouts: docs/identify.md. The config fragment goes to --out (else it is
printed, or returned under "yaml" with --json); --plot DIR writes a PNG.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "identify",
        help="identify CoM, inertia and spring-damper curves from bench data (seed Ch. 4.2)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("kind", choices=("cg", "inertia", "unit"), help="which test the DATA files are")
    p.add_argument("data", nargs="+", metavar="DATA", help="bench CSV file(s)")
    p.add_argument("--out", metavar="FILE", help="write the config fragment (ROS parameter file) to this new file")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--plot", metavar="DIR", help="write a PNG of the fit into DIR")
    p.add_argument(
        "--min-angle-deg", type=float, default=3.0, help="cg: smallest lift angle used for h (default 3 deg)"
    )
    p.add_argument(
        "--corner",
        choices=("front", "rear"),
        help="unit: which unit (default: 'corner' metadata of the first file, else rear)",
    )
    p.add_argument(
        "--precharge-pa",
        type=float,
        help="unit: pre-charge for the P*A check (default: 'precharge_pa' metadata, else config default of the corner)",
    )
    p.add_argument(
        "--piston-diameter-m",
        type=float,
        help="unit: gas piston diameter (default: 'piston_diameter_m' metadata, else 0.0449)",
    )
    add_vehicle_option(
        p,
        help="unit: vehicle file laid over config/vehicle.yaml whose spring and passive_damper breakpoints to use "
        "(repeatable, later files win)",
    )
    p.add_argument(
        "--extrapolate-to-mps",
        type=float,
        default=2.0,
        help="unit: extend the damper curve linearly to this speed, flagged (default 2.0; 0 = off)",
    )
    add_json_flag(p)
    deprecated_aliases(p, {"--config": "--vehicle"})
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from baja_sim.identify import output
    from baja_sim.identify.io import read_bench_csv

    tables = [read_bench_csv(path) for path in args.data]
    plot_path = None
    read: list[Any] = []  # the vehicle files read (unit)
    if args.kind == "cg":
        from baja_control.errors import DataError
        from baja_sim.identify.cg import identify_cg_table

        if len(tables) != 1:
            raise DataError(f"identify cg: {len(tables)} files given; expected one tilt-test CSV")
        res: Any = identify_cg_table(tables[0], min_angle_deg=args.min_angle_deg)
        text = output.cg_yaml(res)
        if args.plot:
            plot_path = output.plot_cg(res, args.plot)
    elif args.kind == "inertia":
        from baja_sim.identify.inertia import identify_inertia, run_trace

        res = identify_inertia(tables)
        text = output.inertia_yaml(res)
        if args.plot:
            traces, signal = [], None
            for tab in tables:
                signal, t, y, w = run_trace(tab)
                traces.append((tab.path, t[w], y[w]))
            plot_path = output.plot_inertia(res, traces, args.plot, signal=signal)
    else:
        from baja_sim.cli.vehicle_options import vehicle_from_args

        vehicle, read = vehicle_from_args(args)
        res = _run_unit(args, tables, vehicle)
        breakpoints = getattr(getattr(vehicle, "passive_damper", None), "velocities_mps", None)
        text = output.unit_yaml(res, breakpoints)
        if args.plot:
            plot_path = output.plot_unit(res, args.plot)

    result: dict[str, Any] = dict(res.summary())
    if read:  # the car whose breakpoints the curves were resampled on
        result["config"] = [str(f) for f in read]
    written = []  # the files this run wrote
    if args.out:
        written.append(str(output.write_text(args.out, text, force=args.force)))
    if plot_path is not None:
        written.append(str(plot_path))
    if written:
        result["files"] = written
    if not args.out and args.json:
        result["yaml"] = text
    emit(result, args.json)
    if not args.out and not args.json:
        print()
        print(text, end="")
    return 0


def _run_unit(args: argparse.Namespace, tables: list[Any], vehicle: Any) -> Any:
    from baja_sim.identify.unit import identify_unit

    first = tables[0]
    corner = args.corner or first.text("corner", "rear")
    spring = vehicle.spring
    default_p = spring.precharge_front_pa if corner == "front" else spring.precharge_rear_pa
    precharge = args.precharge_pa if args.precharge_pa is not None else first.number("precharge_pa", default_p)
    diameter = (
        args.piston_diameter_m
        if args.piston_diameter_m is not None
        else first.number("piston_diameter_m", spring.piston_diameter_m)
    )
    return identify_unit(
        tables,
        corner,
        precharge,
        diameter,
        args.extrapolate_to_mps,
        polytropic_n=getattr(spring, "polytropic_exponent", 1.0),
        bump_stop_onset_m=spring.bump_stop_onset_m,
    )
