"""``baja graph run``: start the node graph as separate processes, record a bag, summarise."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from baja_control.names import DAMPER_MODES, ESTIMATORS, LAWS, SCENARIOS
from baja_sim.cli.output import add_json_flag, emit
from baja_sim.cli.parser import deprecated_aliases, refuse_ignored
from baja_sim.cli.vehicle_options import add_vehicle_option, vehicle_paths


def register(sub: Any) -> None:
    parser = sub.add_parser("graph", help="run the ROS 2 node graph (simulator, sensors, controllers, recorder)")
    cmds = parser.add_subparsers(dest="graph_command", metavar="ACTION", required=True)
    run = cmds.add_parser("run", help="run one scenario through the graph and record it to an MCAP bag")
    run.add_argument("--scenario", default="ride", choices=SCENARIOS)
    run.add_argument("--duration-s", type=float, default=None, help="scenario duration [s] (default: config)")
    run.add_argument("--mode", default="lockstep", choices=("lockstep", "realtime"))
    run.add_argument("--law", default=None, choices=LAWS, help="control law (default: config/control.yaml's, skyhook)")
    run.add_argument("--gain-nspm", type=float, default=None, metavar="G", help="control gain G [N s/m]")
    run.add_argument("--bias", type=float, default=None, help="hybrid bias a [1]")
    run.add_argument("--damper", default="ideal", choices=DAMPER_MODES)
    run.add_argument("--estimator", default=None, choices=ESTIMATORS)
    run.add_argument("--c-fac", type=float, default=None, help="passive damping factor [0..1]")
    run.add_argument("--speed-kmh", type=float, default=None, help="prescribed speed [km/h] (default: config)")
    run.add_argument(
        "--road",
        default=None,
        help="ride: belgian_block[:psd|stones|mirror][,tandem_cam|rigid_disc] | iso8608:C | bump | flat",
    )
    run.add_argument("--seed", type=int, default=None, help="ride: random road seed (default: config)")
    run.add_argument("--namespace", default="", help="run the car under this namespace")
    add_vehicle_option(run)
    run.add_argument(
        "--params-file",
        action="append",
        default=[],
        metavar="FILE",
        help="extra ROS parameter file for every node (repeatable, later files win)",
    )
    run.add_argument("--out", required=True, metavar="BAG", help="output bag directory (must not exist)")
    run.add_argument(
        "--standalone",
        action="store_true",
        help="system and damper controller as two processes (default: composed in control_stack)",
    )
    run.add_argument(
        "--rt-priority",
        type=int,
        default=0,
        metavar="N",
        help="run the controllers at SCHED_FIFO priority N (1..98, as on the car; needs the "
        "right to: root or CAP_SYS_NICE); default 0: normal scheduling",
    )
    run.add_argument(
        "--source-rt-priority",
        type=int,
        default=0,
        metavar="M",
        help="run the simulator and the sensor emulator (the stand-ins for the car's sensors) at "
        "SCHED_FIFO priority M, as on a hardware-in-the-loop rig; default 0: normal scheduling",
    )
    run.add_argument(
        "--sensor-input",
        default="daq",
        choices=("daq", "per_sensor"),
        help="daq: one sensors/daq message per sample (default); per_sensor: the four sensor topics",
    )
    run.add_argument(
        "--hardware-sim",
        action="store_true",
        help="also run the car's damper driver with a simulated current-driver board (same DBC, "
        "in-process virtual CAN): the bag gets damper/feedback, the summary the board's figures",
    )
    add_json_flag(run)
    deprecated_aliases(
        run,
        {"--duration": "--duration-s", "--control": "--law", "--gain": "--gain-nspm", "--bag": "--out"},
    )
    run.set_defaults(func=run_cmd)


#: Options only the ride scenario reads (the manoeuvres and the bump drive their own course).
RIDE_ONLY = {"road": "--road", "seed": "--seed"}


def _law(bag: Path, namespace: str) -> dict[str, Any]:
    """The law the run's system controller ran (its parameter files in the bag's run/ folder)."""
    from baja_control.control.params import SystemControllerParams
    from baja_control.errors import BajaError
    from baja_control.params.loader import load_params_files
    from baja_sim.api import law_summary

    run = bag / "run"
    files = [*sorted(run.glob("[0-9][0-9]-*.yaml")), run / "overrides.yaml"]
    try:
        params = load_params_files(
            [f for f in files if f.is_file()], SystemControllerParams, "system_controller", namespace.strip("/")
        )
    except BajaError:
        return {}
    return law_summary(params.law)


def run_cmd(args: argparse.Namespace) -> int:
    from baja_sim.bag.summary import summarize
    from baja_sim.desk_graph.bringup import GraphRun, run_graph

    if args.scenario != "ride":
        refuse_ignored(args, RIDE_ONLY, f"only the ride reads it; the {args.scenario} drives its own course")
    files = vehicle_paths(args)
    spec = GraphRun(
        bag=Path(args.out),
        scenario=args.scenario,
        mode=args.mode,
        duration_s=args.duration_s,
        speed_kmh=args.speed_kmh,
        road=args.road,
        seed=args.seed,
        control=args.law,
        gain_nspm=args.gain_nspm,
        bias=args.bias,
        damper=args.damper,
        estimator=args.estimator,
        c_fac=args.c_fac,
        namespace=args.namespace,
        extra_params=tuple(Path(p) for p in args.params_file),
        vehicle_files=tuple(files[1:]),
        composed=not args.standalone,
        sensor_input=args.sensor_input,
        rt_priority=args.rt_priority,
        source_rt_priority=args.source_rt_priority,
        hardware_sim=args.hardware_sim,
    )
    from baja_sim.cli.feedback import stage_printer

    result = run_graph(spec, progress=stage_printer(args, "graph"))
    summary = {**_law(Path(result.bag), args.namespace), **summarize(result.bag, args.scenario, args.namespace)}
    summary["config"] = [str(f) for f in [*files, *args.params_file]]
    summary["wall_s"] = result.wall_s
    summary["run_report"] = {
        k: result.report.get(k) for k in ("samples", "nominal_commands", "failsafe_commands", "problems")
    }
    if "board" in result.report:
        summary["board"] = result.report["board"]
    law = graph_law(result.files, args.namespace)
    title = f"graph run {args.scenario} ({args.mode})"
    from baja_control.names import Scenario
    from baja_sim.cli.ride_cmd import settle_note

    # the ride figures of a graph run leave out the settling too (baja_sim.bag.summary)
    notes = (
        {"figures.duration_s": settle_note(args.duration_s)} if args.scenario in (Scenario.RIDE, Scenario.BUMP) else {}
    )
    emit(summary, args.json, title=f"{title}: {law}" if law else title, notes=notes)
    return 0


def graph_law(files: dict[str, Any], namespace: str = "") -> str | None:
    """The law the graph's system controller ran, from its parameter files as the run copied
    them (``skyhook law, G 1200 N s/m``); None when they cannot be read."""
    from baja_control.control.params import SystemControllerParams
    from baja_control.errors import BajaError
    from baja_control.params.loader import load_params_files
    from baja_sim.api import law_summary
    from baja_sim.cli.summary_text import law_text

    for node in ("system_controller", "control_stack"):
        if node in files:
            try:
                params = load_params_files(files[node], SystemControllerParams, "system_controller", namespace)
            except (BajaError, OSError):
                return None
            return law_text(law_summary(params.law))
    return None
