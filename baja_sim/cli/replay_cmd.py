"""``baja replay BAG --mode controller|validate``: replay a bag through the controllers or the model."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    p = sub.add_parser("replay", help="replay a bag: through the controller nodes, or validate the model against it")
    p.add_argument("bag", metavar="BAG")
    p.add_argument("--mode", required=True, choices=("controller", "validate"))
    p.add_argument("--plot", default=None, metavar="DIR", help="validate: write overlay plots (PNG) to DIR")
    add_vehicle_option(
        p,
        help="vehicle file, repeatable, later files win: validate: laid over config/vehicle.yaml (default: a "
        "graph run's own car, else the nominal car); controller: laid over the recorded car the controllers run on",
    )
    p.add_argument(
        "--road",
        default=None,
        help="validate: road of the drive (default: the bag's record: import info or graph run; else flat)",
    )
    p.add_argument(
        "--speed-source",
        default="auto",
        choices=("auto", "vbox", "cvt"),
        help="validate: speed input source (auto: VBox if recorded, else CVT; the CVT speed is the "
        "model's own input, the rear axle spin, when the ratio is right)",
    )
    p.add_argument("--cvt-ratio", type=float, default=None, help="validate: CVT secondary / axle speed ratio [1]")
    p.add_argument("--params-file", action="append", default=[], help="controller: extra ROS parameter file")
    p.add_argument(
        "--work",
        default=None,
        help="controller: work directory (default: work/<BAG>-<hash>.replay in $BAJA_STATE_DIR, else "
        "~/.local/state/baja); "
        "an existing directory not made by a replay is refused",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="controller: use an existing --work directory anyway (nothing in it is deleted)",
    )
    p.add_argument("--tolerance-a", type=float, default=1e-6, help="controller: regression tolerance on currents [A]")
    p.add_argument("--tolerance-n", type=float, default=1e-6, help="controller: regression tolerance on forces [N]")
    p.add_argument(
        "--allow-incomplete",
        action="store_true",
        help="replay without samples the bag lost (they are listed; regression is also given up to the first)",
    )
    p.add_argument("--namespace", default="")
    add_json_flag(p)
    deprecated_aliases(p, {"--speed": "--speed-source"})
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from baja_sim.cli.feedback import stage_printer
    from baja_sim.cli.verdicts import print_verdict, replay_verdict

    if args.mode == "controller":
        from baja_sim.bag.replay import replay_controller
        from baja_sim.cli.vehicle_options import vehicle_paths

        result = replay_controller(
            args.bag,
            work=args.work,
            params_files=tuple(Path(f) for f in args.params_file),
            namespace=args.namespace,
            vehicle_files=tuple(vehicle_paths(args)[1:]),
            tolerance_a=args.tolerance_a,
            tolerance_n=args.tolerance_n,
            allow_incomplete=args.allow_incomplete,
            force=args.force,
            progress=stage_printer(args, "replay"),
        )
        emit(result, args.json, title=f"replay {args.bag} through the controllers")
        return print_verdict(*replay_verdict(result, args.allow_incomplete), as_json=args.json)
    from baja_sim.bag.validate import plot_overlays, report_rows, validate_drive

    params, vehicle = None, None
    if args.vehicle:
        from baja_sim.cli.vehicle_options import vehicle_from_args

        params, vehicle = vehicle_from_args(args)
    drive = validate_drive(
        args.bag,
        params=params,
        road=args.road,
        speed_source=args.speed_source,
        cvt_ratio=args.cvt_ratio,
        namespace=args.namespace,
    )
    report = drive.report()
    if vehicle is not None:
        report["config"] = [str(f) for f in vehicle]
    if args.plot:
        car = None if vehicle is None else " + ".join(Path(f).name for f in vehicle)
        report["files"] = [str(p) for p in plot_overlays(drive, args.plot, car=car)]
    if args.json:
        emit(report, True)
        return 0
    from baja_sim.cli.summary_text import file_lines, format_summary

    head: dict[str, Any] = {
        k: report[k] for k in ("inputs", "duration_s", "sim_wall_s", "realtime_factor") if k in report
    }
    sys.stdout.write(format_summary(head, title=f"replay {args.bag}: the model driven by the drive's inputs"))
    print("\n".join(report_rows(drive.metrics)))
    for line in file_lines(report.get("config", []), report.get("files", [])):
        print(line)
    print(
        f"compared {len(drive.metrics)} channels over {report['duration_s']:.1f} s; the validation has no "
        "pass/fail threshold: the table is the result"
    )
    return 0
