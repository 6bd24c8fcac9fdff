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
    from baja_sim.cli.vehicle_options import add_vehicle_option

    parser.add_argument(
        "--c-fac", type=float, default=None, help="passive damping factor 0..1 (seed Ch. 5.1; default from config: 1.0)"
    )
    add_vehicle_option(parser)
    parser.add_argument("--plot", default=None, metavar="DIR", help="write PNG plots into DIR")


#: Simulated time beyond which ``baja ride`` shows its progress on stderr [s]: a 20 s ride
#: takes a few seconds of wall time, a 200 s one tens of seconds.
LONG_RIDE_S = 60.0


def register(sub: Any) -> None:
    from baja_sim.cli.parser import deprecated_aliases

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
    p.add_argument("--duration-s", type=float, default=20.0, help="simulated time [s]")
    p.add_argument(
        "--seed", type=int, default=0, help="random road seed (iso8608 synthesis, Belgian block continuation)"
    )
    add_vehicle_arguments(p)
    add_control_arguments(p)
    add_json_flag(p)
    deprecated_aliases(p, {"--config": "--vehicle", "--duration": "--duration-s"})
    p.set_defaults(func=main_ride)


def vehicle_from_args(args: argparse.Namespace):
    """(vehicle parameters, the files read): the ``--vehicle`` overlays with ``--c-fac`` applied."""
    from baja_sim.cli.vehicle_options import vehicle_from_args as merged

    return merged(args, c_fac=args.c_fac)


def control_from_args(args: argparse.Namespace, handling: bool):
    """(closed-loop settings, the file read); (None, None) without ``--law``."""
    from baja_sim.cli.control_options import control_path, settings_from_args

    if args.law is None:
        return None, None
    return settings_from_args(args, handling=handling), control_path(args)


def run_summary(
    result: Any, files: list[Any], args: argparse.Namespace, title: str, course: Any = None
) -> dict[str, Any]:
    """The printed summary: the run's figures, the parameter files read, the plots (the path
    plot with the manoeuvre's ``course``: :class:`baja_sim.maneuvers.Course`)."""
    summary = {"control": "none (the passive car, MR dampers off)", **result.summary}
    summary["config"] = [str(f) for f in _flat(files) if f is not None]
    if args.plot:
        summary["files"] = plot_trace(result.trace, args.plot, title, tool=args.command, course=course)
    return summary


def _flat(files: list[Any]) -> list[Any]:
    """``files`` with the list of merged vehicle files spliced in."""
    return [g for f in files for g in (f if isinstance(f, list) else [f])]


#: Corner labels of every per-wheel channel (REP-103 order of the trace's columns).
CORNERS = ("FL", "FR", "RL", "RR")


def trace_figures(trace: Any, title: str, course: Any = None) -> list[tuple[str, Any]]:
    """The overview figures of a VehicleTrace as (file name, matplotlib figure): the time
    histories (body acceleration, roll and pitch, wheel travel, one tyre-load panel per corner)
    and the path with the manoeuvre's cones and reference line, and the body rates. ``title``
    names the run, the car and the law."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    t = trace.time_s
    fig, ax = plt.subplots(7, 1, figsize=(9, 15), sharex=True)
    ax[0].plot(t, trace.accel_body_mps2[:, 2], lw=0.7)
    ax[0].set_ylabel("body a_z [m/s^2]")
    euler = np.degrees(trace.euler_rad)
    ax[1].plot(t, euler[:, 0], lw=0.7, label="roll")
    ax[1].plot(t, euler[:, 1], lw=0.7, label="pitch")
    ax[1].set_ylabel("angle [deg]")
    for i, c in enumerate(CORNERS):
        ax[2].plot(t, trace.wheel_travel_m[:, i] * 1e3, lw=0.7, label=c)
        ax[3 + i].plot(t, trace.tyre_vertical_force_n[:, i], lw=0.7, color=f"C{i}")
        ax[3 + i].set_ylabel(f"{c} Fz [N]")
        ax[3 + i].set_ylim(bottom=0.0)
    ax[2].set_ylabel("wheel travel [mm]")
    ax[6].set_xlabel("t [s]")
    for a in ax[1:3]:
        a.legend(loc="upper right", ncol=4, fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title, fontsize=9)
    figures = [("time_histories.png", fig)]
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    ax[0].plot(trace.position_m[:, 0], trace.position_m[:, 1], lw=1.0, label="car (CoM)")
    if course is not None:
        ax[0].plot(course.reference_x_m, course.reference_y_m, "k--", lw=0.8, label="reference")
        if course.cones_m:
            cones = np.asarray(course.cones_m, dtype=float)
            ax[0].plot(cones[:, 0], cones[:, 1], "^", color="orange", ms=6, ls="none", label="cones", gid="cones")
        ax[0].set_title(f"path: {course.description}", fontsize=9)
    else:
        ax[0].set_title("path", fontsize=9)
    ax[0].set_xlabel("X [m]")
    ax[0].set_ylabel("Y [m]")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    rates = np.degrees(trace.angular_velocity_body_radps)
    for k, name in enumerate(("roll", "pitch", "yaw")):
        ax[1].plot(t, rates[:, k], lw=0.7, label=name)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("body rate [deg/s]")
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.suptitle(title, fontsize=9)
    figures.append(("path_rates.png", fig))
    return figures


def plot_trace(trace: Any, directory: str, title: str, tool: str = "ride", course: Any = None) -> list[str]:
    """Write the overview PNGs of a VehicleTrace (:func:`trace_figures`); returns the file
    paths. A file of those names that ``tool`` did not write there is refused first
    (:func:`baja_sim.owned_files.claim`)."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    from baja_sim.owned_files import claim

    out = Path(directory)
    paths = [claim(out / "time_histories.png", tool), claim(out / "path_rates.png", tool)]
    for path, (_name, fig) in zip(paths, trace_figures(trace, title, course), strict=True):
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
    return [str(p) for p in paths]


def main_ride(args: argparse.Namespace) -> int:
    from baja_sim.api import RideSpec, run_ride

    spec = RideSpec(args.road, args.speed_kmh, args.duration_s, args.seed)
    (vehicle, vehicle_path), (control, control_path) = vehicle_from_args(args), control_from_args(args, False)
    bar = None
    if args.duration_s > LONG_RIDE_S:
        from baja_sim.api import ride_memory
        from baja_sim.progress import progress_bar, time_reporter

        ride_memory(spec, vehicle)  # a run beyond the memory budget is refused before any progress
        bar = progress_bar(args.duration_s, "ride", "s simulated", enabled=not args.quiet)
    try:
        result = run_ride(spec, vehicle, control, progress=None if bar is None else time_reporter(bar))
    finally:
        if bar is not None:
            bar.close()
    title = run_title(f"ride {args.road} at {args.speed_kmh:g} km/h", result.summary, vehicle_path)
    summary = run_summary(result, [vehicle_path, control_path], args, title)
    emit(summary, args.json, title=title, notes={"duration_s": settle_note(args.duration_s)})
    return 0


def run_title(what: str, summary: dict[str, Any], vehicle_path: Any) -> str:
    """``ride belgian_block at 25 km/h, car vehicle.yaml: skyhook law, G 1200 N s/m, ...``: the
    run, the car (its file, or the merged files: ``vehicle.yaml + fragment.yaml``) and the law,
    for the text summary and the plots' titles."""
    from pathlib import Path

    from baja_sim.cli.summary_text import law_text

    paths = vehicle_path if isinstance(vehicle_path, (list, tuple)) else [vehicle_path]
    car = " + ".join(Path(p).name for p in paths if p is not None)
    return f"{what}, car {car}: {law_text(summary)}"


def settle_note(duration_s: float | None = None) -> str:
    """Why a ride's ``duration_s`` figure is shorter than ``--duration``: the settling left out."""
    from baja_sim.evaluation.summaries import RIDE_SETTLE_S

    run = "" if duration_s is None else f"of the {duration_s:g} s run, "
    return f"{run}the first {RIDE_SETTLE_S:g} s left out: the car settling"
