"""Ground truth recorded on ``sim/state`` -> a VehicleTrace (same fields, same units)."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import numpy as np

from baja_control.errors import DataError
from baja_sim.bag.reader import read_messages
from baja_sim.state import VehicleTrace


def trace_from_bag(path: str | Path, topic: str = "/sim/state") -> VehicleTrace:
    """Every VehicleState of ``topic`` in stamp order as one trace."""
    msgs = [m.msg for m in read_messages(path, [topic])]
    if not msgs:
        raise DataError(f"{path}: no messages on '{topic}'; expected baja_msgs/msg/VehicleState samples")
    msgs.sort(key=lambda m: m.time_s)
    data = {}
    for f in fields(VehicleTrace):
        values = [getattr(m, f.name) for m in msgs]
        data[f.name] = np.asarray(values, dtype=bool if f.name == "in_contact" else float)
    t = data["time_s"]
    if np.any(np.diff(t) <= 0):
        raise DataError(f"{path}: '{topic}' has non-increasing time_s (duplicated or reordered samples)")
    return VehicleTrace(**data)
