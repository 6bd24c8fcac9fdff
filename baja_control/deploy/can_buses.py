"""The CAN buses the nodes use (``config/can.yaml``) against those the unit brings up (deploy.yaml).

A node whose ``bus.interface`` is ``socketcan`` opens ``bus.channel`` on the car; unless that
channel is one of deploy.yaml's ``can_interfaces`` nobody configures its bit rate or brings it
up, and the node sits in its bus fault from the first second. ``virtual`` buses (tests, the
simulated board) need no interface.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from baja_control.deploy.params import CanInterfaceParams


@dataclass(frozen=True)
class BusUse:
    """One node's bus in a parameter file."""

    section: str  # the parameter file's section, e.g. '/**/damper_driver'
    interface: str  # python-can interface: 'socketcan', 'virtual', ...
    channel: str


def bus_uses(document: Any) -> list[BusUse]:
    """Every section of a ROS parameter file with a ``bus: {interface, channel}`` mapping."""
    out: list[BusUse] = []
    if not isinstance(document, Mapping):
        return out
    for section, body in document.items():
        params = body.get("ros__parameters") if isinstance(body, Mapping) else None
        bus = params.get("bus") if isinstance(params, Mapping) else None
        if isinstance(bus, Mapping) and "channel" in bus:
            out.append(BusUse(str(section), str(bus.get("interface", "socketcan")), str(bus["channel"])))
    return out


def uncovered_channels(document: Any, interfaces: Iterable[CanInterfaceParams], origin: str) -> list[str]:
    """One line per socketcan channel of ``document`` that is not in ``interfaces`` (empty: all covered)."""
    names = {c.name for c in interfaces}
    return [
        f"{origin}: {use.section} bus.channel '{use.channel}' is not in deploy.yaml can_interfaces "
        f"{sorted(names)}; expected every socketcan channel there (the unit brings only those up)"
        for use in bus_uses(document)
        if use.interface == "socketcan" and use.channel not in names
    ]
