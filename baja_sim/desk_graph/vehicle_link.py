"""The car-side nodes' car as one merged file in a run's directory (``--vehicle`` overlays).

A run given vehicle overlays (``baja replay``, ``baja hil``, ``baja car run``) writes two files
into its own directory: ``vehicle.yaml``, the base car with the overlays laid over it in
order (later files winning, as ROS reads repeated ``--params-file``), and
``vehicle_link.yaml``, a parameter file that sets ``graph.vehicle_file`` of every node of
:data:`VEHICLE_READERS` to that file. The link goes last to those nodes' processes.

The files are read as hostile input: only their ``vehicle_simulator`` sections are read,
merged into the typed parameters (every key known, typed and within its range), and the
merged car is written from those parameters, so nothing else of an overlay (another node's
section, an unknown key) reaches a node. The one value the link adds, the merged file's
absolute path, is refused if it holds a newline or control character.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

#: The nodes that read the car's description from ``graph.vehicle_file``.
VEHICLE_READERS = ("system_controller", "damper_controller", "damper_driver")
#: The merged car and the parameter file pointing the nodes at it (names in the run directory).
CAR_FILE = "vehicle.yaml"
LINK_FILE = "vehicle_link.yaml"
#: The vehicle file's section.
VEHICLE_NODE = "vehicle_simulator"


def merged_car(files: Sequence[Path]) -> Any:
    """The vehicle parameters of ``files`` merged in order (later files win); ConfigError
    (one line naming the file and key) for a value the car's schema refuses."""
    from baja_control.params import load_params_files
    from baja_sim.vehicle_params import VehicleParams

    return load_params_files(list(files), VehicleParams, VEHICLE_NODE)


def node_path_value(path: Path) -> str:
    """``path`` (absolute) as a node parameter value; ConfigError if it holds a newline or
    control character (it would end a log line or a YAML scalar early)."""
    from baja_control.errors import ConfigError, brief

    text = str(path.resolve())
    if any(ord(c) < 0x20 or ord(c) == 0x7F for c in text):
        raise ConfigError(
            f"graph.vehicle_file: value {brief(text)} holds a newline or control character; "
            "expected a run directory whose path is one line"
        )
    return text


def write_vehicle_link(car: Any, work: Path, force: bool = False) -> Path:
    """Write ``work/vehicle.yaml`` (the car ``car``, VehicleParams) and ``work/vehicle_link.yaml``
    (every node of :data:`VEHICLE_READERS` pointed at it), atomically; returns the link.
    ``force``: replace the files of an earlier run (the caller owns ``work``); else an
    existing one is refused."""
    from baja_control.atomic import write_text_atomic
    from baja_control.params import dump_params

    path = work / CAR_FILE
    value = node_path_value(path)
    write_text_atomic(path, dump_params(car, VEHICLE_NODE), force=force)
    link = work / LINK_FILE
    body = {f"/**/{n}": {"ros__parameters": {"graph": {"vehicle_file": value}}} for n in VEHICLE_READERS}
    write_text_atomic(link, yaml.safe_dump(body, sort_keys=False), force=force)
    return link


def reads_vehicle(nodes: Sequence[str]) -> bool:
    """Whether a process running ``nodes`` reads ``graph.vehicle_file`` (gets the link)."""
    return any(n in VEHICLE_READERS for n in nodes)
