"""``baja handling``: single lane change, slalom, double lane change with the 12-DOF model.

Parses into :class:`baja_sim.api.HandlingSpec`, the vehicle file and the control settings
(handling conditions, seed eq. 60), runs :func:`baja_sim.api.run_handling` and prints.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_control.names import HANDLING_MANEUVERS
from baja_sim.cli.control_options import add_control_arguments
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.ride_cmd import (
    add_vehicle_arguments,
    control_from_args,
    run_summary,
    run_title,
    vehicle_from_args,
)


def register(sub: Any) -> None:
    p = sub.add_parser("handling", help="handling manoeuvre of the 12-DOF model")
    p.add_argument("--scenario", default="single_lane_change", choices=HANDLING_MANEUVERS, help="the manoeuvre")
    p.add_argument(
        "--speed-kmh",
        type=float,
        default=None,
        help="prescribed speed [km/h] (default 25; slalom: 27 rad/s rear wheels, seed)",
    )
    add_vehicle_arguments(p)
    add_control_arguments(p)
    add_json_flag(p)
    deprecated_aliases(p, {"--maneuver": "--scenario", "--config": "--vehicle"})
    p.set_defaults(func=main_handling)


def main_handling(args: argparse.Namespace) -> int:
    from baja_sim.api import HandlingSpec, run_handling

    spec = HandlingSpec(args.scenario, args.speed_kmh)
    (vehicle, vehicle_path), (control, control_path) = vehicle_from_args(args), control_from_args(args, True)
    result = run_handling(spec, vehicle, control)
    speed = "" if args.speed_kmh is None else f" at {args.speed_kmh:g} km/h"
    title = run_title(f"handling {args.scenario}{speed}", result.summary, vehicle_path)
    summary = run_summary(result, [vehicle_path, control_path], args, title, course=spec.scenario().course)
    emit(summary, args.json, title=title)
    return 0
