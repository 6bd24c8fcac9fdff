"""``baja quarter-car``: the 2-DOF quarter car over a road track at constant speed.

Parses into :class:`baja_sim.api.QuarterCarSpec` and the quarter car's parameters, runs
:func:`baja_sim.api.run_quarter_car` and prints (and plots).
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.control_options import add_control_arguments
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    p = sub.add_parser("quarter-car", help="2-DOF quarter car over a road (ISO 8608 C by default)")
    p.add_argument(
        "--road",
        default="iso8608:C",
        help="iso8608:A..H | belgian_block[:psd|stones|mirror] | bump | flat (contact options ignored: point follower)",
    )
    p.add_argument("--speed-kmh", type=float, default=72.0, help="speed [km/h] (default 72 = 20 m/s)")
    add_vehicle_option(
        p,
        help="vehicle file laid over config/vehicle.yaml (repeatable, later files win): the corner of --axle of "
        "that car, linearised at its static design point (baja_sim.quarter_car.baja_corner), gives every "
        "parameter not named below",
    )
    p.add_argument(
        "--axle",
        default=None,
        choices=("front", "rear"),
        help="the car's corner (default rear with --vehicle); without --axle and --vehicle: a generic "
        "passenger-car corner",
    )
    p.add_argument("--sprung-mass-kg", type=float, default=None, help="sprung mass [kg] (generic corner: 250)")
    p.add_argument("--unsprung-mass-kg", type=float, default=None, help="unsprung mass [kg] (generic corner: 35)")
    p.add_argument(
        "--spring-stiffness-npm", type=float, default=None, help="suspension stiffness [N/m] (generic corner: 16000)"
    )
    p.add_argument(
        "--tyre-stiffness-npm", type=float, default=None, help="tyre stiffness [N/m] (generic corner: 160000)"
    )
    p.add_argument("--damping-nspm", type=float, default=None, help="suspension damping [N s/m] (generic corner: 1000)")
    p.add_argument("--duration-s", type=float, default=200.0, help="simulated time [s]")
    p.add_argument("--seed", type=int, default=0, help="random road seed")
    p.add_argument("--plot", default=None, metavar="DIR", help="write PNG plots into DIR")
    add_control_arguments(p, quarter_car=True)
    add_json_flag(p)
    deprecated_aliases(
        p,
        {
            "--speed-ms": "--speed-kmh",
            "--ms": "--sprung-mass-kg",
            "--mu": "--unsprung-mass-kg",
            "--ks": "--spring-stiffness-npm",
            "--kt": "--tyre-stiffness-npm",
            "--cs": "--damping-nspm",
            "--duration": "--duration-s",
        },
        convert={"--speed-ms": lambda v: v * 3.6},
        notes={"--speed-ms": "[km/h]: the value given in m/s is converted"},
    )
    p.set_defaults(func=main_quarter_car)


#: Quarter-car options -> the parameter each sets.
PARAMETER_OPTIONS = {
    "sprung_mass_kg": "sprung_mass_kg",
    "unsprung_mass_kg": "unsprung_mass_kg",
    "spring_stiffness_npm": "spring_stiffness_npm",
    "tyre_stiffness_npm": "tyre_stiffness_npm",
    "damping_nspm": "damping_nspm",
}


def params_from_args(args: argparse.Namespace):
    """(quarter-car parameters, the vehicle files read): the car's corner (``--vehicle`` / ``--axle``; else the generic
    corner) with every parameter option given applied (validated against the schema)."""
    from baja_sim.quarter_car import QuarterCarParams, baja_corner

    files: list[Any] = []
    if args.vehicle or args.axle:
        from baja_sim.cli.vehicle_options import vehicle_from_args

        vehicle, files = vehicle_from_args(args)
        base = baja_corner(vehicle, args.axle or "rear")
    else:
        base = QuarterCarParams()
    from baja_control.errors import ConfigError

    values = base.to_mapping()
    for dest, field in PARAMETER_OPTIONS.items():
        value = getattr(args, dest)
        if value is None:
            continue
        try:
            QuarterCarParams.from_mapping({**values, field: float(value)}, origin="")
        except ConfigError as exc:  # the option's name, not the parameter class's key
            raise ConfigError(f"--{dest.replace('_', '-')} {value:g}: {str(exc).rpartition('; ')[2]}") from None
        values[field] = float(value)
    return QuarterCarParams.from_mapping(values, origin="baja quarter-car options"), files


def main_quarter_car(args: argparse.Namespace) -> int:
    from baja_sim.api import QuarterCarSpec, run_quarter_car
    from baja_sim.cli.control_options import choice_from_args

    params, files = params_from_args(args)
    run = run_quarter_car(
        QuarterCarSpec(args.road, args.speed_kmh / 3.6, args.duration_s, args.seed), params, choice_from_args(args)
    )
    from baja_sim.cli.ride_cmd import settle_note
    from baja_sim.cli.summary_text import law_text

    summary, res = {"control": "none (the passive corner)", **run.summary}, run.result
    if files:
        summary["config"] = [str(f) for f in files]
    title = f"quarter car {args.road} at {args.speed_kmh:g} km/h: {law_text(summary)}"
    if args.plot:
        from pathlib import Path

        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from baja_sim.owned_files import claim

        out = Path(args.plot)
        png = claim(out / "quarter_car.png", "quarter-car")
        fig, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
        ax[0].plot(res.time_s, res.body_accel_mps2)
        ax[0].set_ylabel("body a [m/s^2]")
        ax[1].plot(res.time_s, res.suspension_travel_m)
        ax[1].set_ylabel("travel [m]")
        ax[2].plot(res.time_s, res.dynamic_tyre_load_n)
        ax[2].set_ylabel("dyn. tyre load [N]")
        ax[2].set_xlabel("t [s]")
        fig.suptitle(title, fontsize=9)
        fig.tight_layout()
        fig.savefig(png, dpi=100)
        plt.close(fig)
        summary["files"] = [str(png)]
    emit(summary, args.json, title=title, notes={"duration_s": settle_note(args.duration_s)})
    return 0
