"""``baja quarter-car``: the 2-DOF quarter car over a road track at constant speed.

Parses into :class:`baja_sim.api.QuarterCarSpec` and the quarter car's parameters, runs
:func:`baja_sim.api.run_quarter_car` and prints (and plots).
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.control_options import add_control_arguments
from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    p = sub.add_parser("quarter-car", help="2-DOF quarter car over a road (ISO 8608 C by default)")
    p.add_argument(
        "--road",
        default="iso8608:C",
        help="iso8608:A..H | belgian_block[:psd|stones|mirror] | bump | flat (contact options ignored: point follower)",
    )
    p.add_argument("--speed-ms", type=float, default=20.0, help="speed [m/s]")
    p.add_argument("--ms", type=float, default=250.0, help="sprung mass [kg]")
    p.add_argument("--mu", type=float, default=35.0, help="unsprung mass [kg]")
    p.add_argument("--ks", type=float, default=16000.0, help="suspension stiffness [N/m]")
    p.add_argument("--kt", type=float, default=160000.0, help="tyre stiffness [N/m]")
    p.add_argument("--cs", type=float, default=1000.0, help="suspension damping [N s/m]")
    p.add_argument("--duration", type=float, default=200.0, help="simulated time [s]")
    p.add_argument("--seed", type=int, default=0, help="random road seed")
    p.add_argument("--plot", default=None, metavar="DIR", help="write PNG plots into DIR")
    add_control_arguments(p, quarter_car=True)
    add_json_flag(p)
    p.set_defaults(func=main_quarter_car)


def main_quarter_car(args: argparse.Namespace) -> int:
    from baja_sim.api import QuarterCarSpec, run_quarter_car
    from baja_sim.cli.control_options import choice_from_args
    from baja_sim.quarter_car import QuarterCarParams

    params = QuarterCarParams(
        sprung_mass_kg=float(args.ms),
        unsprung_mass_kg=float(args.mu),
        spring_stiffness_npm=float(args.ks),
        tyre_stiffness_npm=float(args.kt),
        damping_nspm=float(args.cs),
    )
    run = run_quarter_car(
        QuarterCarSpec(args.road, args.speed_ms, args.duration, args.seed), params, choice_from_args(args)
    )
    from baja_sim.cli.ride_cmd import settle_note
    from baja_sim.cli.summary_text import law_text

    summary, res = dict(run.summary), run.result
    title = f"quarter car {args.road} at {args.speed_ms:g} m/s: {law_text(summary)}"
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
        summary["plots"] = [str(png)]
    emit(summary, args.json, title=title, notes={"duration_s": settle_note(args.duration)})
    return 0
