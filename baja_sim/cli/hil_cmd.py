"""``baja hil BAG``: a recorded drive through the car's CAN nodes and controllers (no simulator)."""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option

#: The figures printed first (the rest follows).
HEADLINE = ("samples", "max_current_diff_a", "latency_p50_ms", "latency_p99_ms", "failsafe_commands")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "hil",
        help="hardware-in-the-loop rehearsal: a bag as CAN logger frames -> daq_bridge -> "
        "control_stack -> damper_driver -> a simulated board, checked offline",
    )
    p.add_argument("bag", metavar="BAG", help="a bag with sensor samples (baja graph run, baja bag import)")
    p.add_argument(
        "--stop-after-s",
        type=float,
        default=None,
        metavar="S",
        help="stop the logger frames after S seconds of the drive (the fail-safe must reach the board)",
    )
    p.add_argument(
        "--tail-s", type=float, default=0.5, metavar="S", help="keep the rig running S seconds after the last frame [s]"
    )
    p.add_argument(
        "--work",
        default=None,
        help="work directory (default: work/<BAG>-<hash>.hil in $BAJA_STATE_DIR, else "
        "~/.local/state/baja); an existing "
        "directory not made by a HIL run is refused",
    )
    p.add_argument(
        "--force", action="store_true", help="use an existing --work directory anyway (nothing in it is deleted)"
    )
    p.add_argument(
        "--startup-timeout-s",
        type=float,
        default=120.0,
        metavar="S",
        help="longest wait for the controllers to start [s]",
    )
    p.add_argument(
        "--params-file",
        action="append",
        default=[],
        help="extra ROS parameter file for every process and the offline chain (e.g. other timeouts)",
    )
    add_vehicle_option(
        p,
        help="vehicle file laid over the recorded car (the bag's, else vehicle.yaml of the configuration "
        "directory) for the controllers, the driver and the offline check; repeatable, later files win",
    )
    p.add_argument("--namespace", default="")
    add_json_flag(p)
    deprecated_aliases(
        p, {"--stop-after": "--stop-after-s", "--tail": "--tail-s", "--startup-timeout": "--startup-timeout-s"}
    )
    p.set_defaults(func=run)


def _overlays(args: argparse.Namespace) -> list[Any]:
    """The ``--vehicle`` files, found and checked (a one-line error before anything starts)."""
    from baja_sim.cli.vehicle_options import vehicle_paths

    return vehicle_paths(args)[1:]


def run(args: argparse.Namespace) -> int:
    from baja_sim.cli.feedback import stage_printer
    from baja_sim.cli.verdicts import hil_verdict, print_verdict
    from baja_sim.hardware.hil import run_hil

    result = run_hil(
        args.bag,
        work=args.work,
        stop_after_s=args.stop_after_s,
        tail_s=args.tail_s,
        startup_timeout_s=args.startup_timeout_s,
        namespace=args.namespace,
        force=args.force,
        params_files=tuple(args.params_file),
        vehicle_files=tuple(_overlays(args)),
        progress=stage_printer(args, "hil"),
    )
    ordered = {k: result[k] for k in HEADLINE}
    ordered.update({k: v for k, v in result.items() if k not in ordered})
    emit(ordered, args.json, title=f"hil {args.bag}: the drive through the car's CAN nodes and controllers")
    return print_verdict(*hil_verdict(result, clean=args.stop_after_s is None), as_json=args.json)
