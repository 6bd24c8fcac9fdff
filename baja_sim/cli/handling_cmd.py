"""``baja handling``: single lane change, slalom, double lane change with the 12-DOF model.

Extension points as in :mod:`baja_sim.cli.ride_cmd`: ``build_handling_scenario(args)``,
``run_handling(args, controller=None, plant='ideal')`` -> (summary, trace), ``main_handling``.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_control.names import HANDLING_MANEUVERS
from baja_sim.cli.control_options import add_control_arguments
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.ride_cmd import add_vehicle_arguments, build_vehicle_params, plot_trace


def register(sub: Any) -> None:
    p = sub.add_parser("handling", help="handling manoeuvre of the 12-DOF model")
    p.add_argument("--maneuver", default="single_lane_change", choices=HANDLING_MANEUVERS)
    p.add_argument("--speed-kmh", type=float, default=None,
                   help="prescribed speed [km/h] (default 25; slalom: 27 rad/s rear wheels, seed)")
    add_vehicle_arguments(p)
    add_control_arguments(p)
    add_json_flag(p)
    p.set_defaults(func=main_handling)


def build_handling_scenario(args: argparse.Namespace):
    from baja_sim.maneuvers import handling

    return handling(args.maneuver, args.speed_kmh)


def run_handling(args: argparse.Namespace, controller: Any = None, plant: str = "ideal"):
    from baja_sim.evaluation import handling_summary
    from baja_sim.vehicle import simulate

    params = build_vehicle_params(args)
    scenario = build_handling_scenario(args)
    trace = simulate(scenario, params, controller=controller, plant=plant)
    summary = {"maneuver": args.maneuver, "c_fac": params.passive_damper.c_fac, **handling_summary(trace)}
    if scenario.path is not None:
        import numpy as np

        err = trace.position_m[:, 1] - scenario.path.y_at(trace.position_m[:, 0])
        summary["path_error_max_m"] = float(np.max(np.abs(err)))
    return summary, trace


def main_handling(args: argparse.Namespace) -> int:
    from baja_sim.cli.control_options import control_summary, controller_from_args

    controller, plant = controller_from_args(args, build_vehicle_params(args), handling=True)
    summary, trace = run_handling(args, controller, plant)
    summary.update(control_summary(controller))
    if args.plot:
        summary["plots"] = plot_trace(trace, args.plot, f"handling {args.maneuver}")
    emit(summary, args.json)
    return 0
