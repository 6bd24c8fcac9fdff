"""``baja ride``: the 12-DOF model driven straight over a road; BS 6841 / ISO 2631 summary.

Parses into :class:`baja_sim.api.RideSpec`, the vehicle file and the control settings, runs
:func:`baja_sim.api.run_ride` and prints its summary. ``add_vehicle_arguments`` and
``vehicle_from_args`` are shared with ``baja handling``.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.cli.control_options import add_control_arguments
from baja_sim.cli.output import add_json_flag, emit


def add_vehicle_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--c-fac", type=float, default=None, help="passive damping factor 0..1 (seed Ch. 5.1; default from config: 1.0)"
    )
    parser.add_argument(
        "--config", default=None, help="vehicle parameter file (default: vehicle.yaml of the configuration directory)"
    )
    parser.add_argument("--plot", default=None, metavar="DIR", help="write PNG plots into DIR")


def register(sub: Any) -> None:
    p = sub.add_parser("ride", help="ride comfort run of the 12-DOF model (Belgian block by default)")
    p.add_argument(
        "--road",
        default="belgian_block",
        help=(
            "belgian_block[:psd|stones|mirror][,tandem_cam|rigid_disc] | iso8608:C[,contact] | bump | "
            "flat (default belgian_block = psd continuation, tandem-cam contact)"
        ),
    )
    p.add_argument("--speed-kmh", type=float, default=25.0, help="prescribed speed [km/h] (seed 23-26)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated time [s]")
    p.add_argument(
        "--seed", type=int, default=0, help="random road seed (iso8608 synthesis, Belgian block continuation)"
    )
    add_vehicle_arguments(p)
    add_control_arguments(p)
    add_json_flag(p)
    p.set_defaults(func=main_ride)


def vehicle_from_args(args: argparse.Namespace):
    """(vehicle parameters, the file read): ``--config`` with ``--c-fac`` applied."""
    from baja_sim.api import load_vehicle, vehicle_file, with_c_fac

    path = vehicle_file(args.config, key="--config")
    params = load_vehicle(path)
    return (params if args.c_fac is None else with_c_fac(params, args.c_fac, key="--c-fac")), path


def control_from_args(args: argparse.Namespace, handling: bool):
    """(closed-loop settings, the file read); (None, None) without ``--control``."""
    from baja_sim.cli.control_options import control_path, settings_from_args

    if args.control is None:
        return None, None
    return settings_from_args(args, handling=handling), control_path(args)


def run_summary(result: Any, files: list[Any], args: argparse.Namespace, title: str) -> dict[str, Any]:
    """The printed summary: the run's figures, the parameter files read, the plots."""
    summary = {**result.summary, "config": [str(f) for f in files if f is not None]}
    if args.plot:
        summary["plots"] = plot_trace(result.trace, args.plot, title, tool=args.command)
    return summary


def plot_trace(trace: Any, directory: str, title: str, tool: str = "ride") -> list[str]:
    """Write overview PNGs of a VehicleTrace; returns the file paths. A file of those names
    that ``tool`` did not write there is refused first (:func:`baja_sim.owned_files.claim`)."""
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from baja_sim.owned_files import claim

    out = Path(directory)
    p1, p2 = claim(out / "time_histories.png", tool), claim(out / "path_rates.png", tool)
    t = trace.time_s
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    ax[0].plot(t, trace.accel_body_mps2[:, 2])
    ax[0].set_ylabel("body a_z [m/s^2]")
    ax[1].plot(t, np.degrees(trace.euler_rad[:, :2]))
    ax[1].set_ylabel("roll, pitch [deg]")
    ax[2].plot(t, trace.wheel_travel_m)
    ax[2].set_ylabel("wheel travel [m]")
    ax[3].plot(t, trace.tyre_vertical_force_n)
    ax[3].set_ylabel("Fz [N]")
    ax[3].set_xlabel("t [s]")
    ax[3].legend(["FL", "FR", "RL", "RR"], ncol=4)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(p1, dpi=100)
    plt.close(fig)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(trace.position_m[:, 0], trace.position_m[:, 1])
    ax[0].set_xlabel("X [m]")
    ax[0].set_ylabel("Y [m]")
    ax[0].set_title("path")
    ax[1].plot(t, np.degrees(trace.angular_velocity_body_radps))
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("rates [deg/s]")
    ax[1].legend(["roll", "pitch", "yaw"])
    fig.tight_layout()
    fig.savefig(p2, dpi=100)
    plt.close(fig)
    return [str(p1), str(p2)]


def main_ride(args: argparse.Namespace) -> int:
    from baja_sim.api import RideSpec, run_ride

    spec = RideSpec(args.road, args.speed_kmh, args.duration, args.seed)
    (vehicle, vehicle_path), (control, control_path) = vehicle_from_args(args), control_from_args(args, False)
    result = run_ride(spec, vehicle, control)
    title = run_title(f"ride {args.road} at {args.speed_kmh:g} km/h", result.summary, vehicle_path)
    summary = run_summary(result, [vehicle_path, control_path], args, title)
    emit(summary, args.json, title=title, notes={"duration_s": settle_note(args.duration)})
    return 0


def run_title(what: str, summary: dict[str, Any], vehicle_path: Any) -> str:
    """``ride belgian_block at 25 km/h, car vehicle.yaml: skyhook law, G 1200 N s/m, ...``: the
    run, the car (its file) and the law, for the text summary and the plots' titles."""
    from pathlib import Path

    from baja_sim.cli.summary_text import law_text

    return f"{what}, car {Path(vehicle_path).name}: {law_text(summary)}"


def settle_note(duration_s: float) -> str:
    """Why a ride's ``duration_s`` figure is shorter than ``--duration``: the settling left out."""
    from baja_sim.evaluation.summaries import RIDE_SETTLE_S

    return f"of the {duration_s:g} s run, the first {RIDE_SETTLE_S:g} s left out: the car settling"
