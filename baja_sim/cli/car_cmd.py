"""``baja car run --hardware-sim BAG``: the car graph (config/car/car_graph.yaml) without launch."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from baja_sim.cli.output import add_quiet_flag
from baja_sim.cli.parser import deprecated_aliases
from baja_sim.cli.vehicle_options import add_vehicle_option


def register(sub: Any) -> None:
    p = sub.add_parser("car", help="the car-side graph as deployed (config/car/car_graph.yaml), rehearsed on the desk")
    car = p.add_subparsers(dest="car_command", metavar="ACTION")
    r = car.add_parser(
        "run",
        help="start every car-side process as its own process against the simulated board and logger "
        "(virtual CAN over loopback), with the launch file's bring-up, respawn and shutdown policy",
    )
    r.add_argument("bag", metavar="BAG", help="the drive the simulated logger plays, looped (e.g. bags/samples/...)")
    r.add_argument("--hardware-sim", action="store_true", required=True, help="the simulated board and logger")
    r.add_argument("--out", required=True, help="run directory (new or empty): events, rig record, bags, logs")
    r.add_argument(
        "--duration-s", type=float, default=None, metavar="S", help="stop after S seconds (default: on SIGINT)"
    )
    r.add_argument("--no-record", action="store_true", help="no recorder")
    r.add_argument("--bag-dir", default=None, help="where the bags go (default: OUT/bags; an existing directory)")
    r.add_argument(
        "--restart", action="store_true", help="a required process's exit restarts the graph (systemd's Restart=always)"
    )
    r.add_argument("--restart-delay-s", type=float, default=2.0, metavar="S", help="delay of --restart [s]")
    r.add_argument(
        "--realtime",
        choices=("auto", "off"),
        default="auto",
        help="auto: the car graph's SCHED_FIFO priorities where this machine allows them",
    )
    r.add_argument(
        "--rig-rt-priority",
        type=int,
        default=0,
        metavar="P",
        help="the simulated hardware (board, logger, bus) at SCHED_FIFO P with --realtime auto (0: normal)",
    )
    r.add_argument("--graph", default=None, help="the car graph description (default: config/car/car_graph.yaml)")
    r.add_argument(
        "--computer-clock",
        default=None,
        metavar="FILE",
        help="tests and benchmarks: the car processes' system clock runs FILE's offset ('+SECONDS') ahead of "
        "this machine's, read at every clock read (libfaketime), so a test can step it "
        "(baja_sim.desk_graph.computer_clock)",
    )
    add_vehicle_option(
        r,
        help="vehicle file laid over vehicle.yaml of the configuration directory for the car-side nodes "
        "(system controller, damper controller, damper driver); repeatable, later files win; the merged car "
        "is written into --out (vehicle.yaml)",
    )
    deprecated_aliases(r, {"--duration": "--duration-s", "--restart-delay": "--restart-delay-s"})
    add_quiet_flag(r)
    r.set_defaults(func=run)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def run(args: argparse.Namespace) -> int:
    from baja_sim.desk_graph.car_run import CarRun, run_car

    spec = CarRun(
        bag=Path(args.bag),
        out=Path(args.out),
        duration_s=args.duration_s,
        record=not args.no_record,
        restart=args.restart,
        restart_delay_s=args.restart_delay_s,
        realtime=args.realtime,
        graph_file=Path(args.graph) if args.graph else None,
        bag_dir=Path(args.bag_dir) if args.bag_dir else None,
        rig_rt_priority=args.rig_rt_priority,
        computer_clock=Path(args.computer_clock).absolute() if args.computer_clock else None,
        vehicle_files=tuple(Path(f) for f in args.vehicle),
    )
    say = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    result = run_car(spec, progress=say)
    from baja_sim.cli.summary_text import file_lines

    print(f"car run: {result.reason}; exit code {result.exit_code}; {result.realtime}")
    if result.vehicle:
        print("\n".join(file_lines(result.vehicle, [str(Path(result.out) / "vehicle.yaml")])))
    print("\n".join(file_lines([], result.bags)) if result.bags else "wrote  no bag")
    return result.exit_code
