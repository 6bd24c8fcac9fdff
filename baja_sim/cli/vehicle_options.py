"""``--vehicle FILE``: the car of every command that builds one, as repeatable overlays.

The base is ``vehicle.yaml`` of the configuration directory (``BAJA_CONFIG_DIR``, else the
installed or checked-out ``config/``); each ``--vehicle`` file is laid over it in order, later
files winning, as ROS reads repeated ``--params-file`` options. A file may be a whole car or a
fragment (``baja identify ... --out``, ``baja calibrate --out``), so ``--vehicle
identified.yaml`` is the default car with the identified values. The summary lists every
file merged (``config``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

VEHICLE_HELP = (
    "vehicle parameter file laid over vehicle.yaml of the configuration directory; repeatable, "
    "later files win (a whole car, or a fragment written by baja identify / baja calibrate)"
)


def add_vehicle_option(parser: Any, help: str = VEHICLE_HELP) -> None:
    """``--vehicle FILE`` (repeatable, ``args.vehicle``: the files in order)."""
    parser.add_argument("--vehicle", action="append", default=[], metavar="FILE", help=help)


def vehicle_paths(args: argparse.Namespace) -> list[Path]:
    """The vehicle files the options name, in merge order (the base first)."""
    from baja_sim.api import vehicle_files

    return vehicle_files(None, getattr(args, "vehicle", None) or ())


def vehicle_from_args(args: argparse.Namespace, c_fac: float | None = None) -> tuple[Any, list[Path]]:
    """(the merged vehicle parameters with ``c_fac`` applied when given, the files read)."""
    from baja_sim.api import load_vehicle, with_c_fac

    files = vehicle_paths(args)
    params = load_vehicle(files[0], overlays=files[1:])
    return (params if c_fac is None else with_c_fac(params, c_fac, key="--c-fac")), files
