"""What the recorder asks for on a topic, from what its publishers offer (rosbag2's rule).

A reliable request does not match a best-effort publisher (a standard driver with
``qos_profile_sensor_data``: it would never be recorded), and a transient-local request
does not match a volatile one. So the recorder asks, per topic: reliable if every publisher
offers reliable, else best effort; transient local if every publisher offers it (so their
latched messages are recorded too), else volatile. With no publisher yet: reliable and
volatile (what the car's own publishers offer). Pure: the policies come in as their
rosbag2 names (``offered_qos_dict``'s ``reliability`` and ``durability``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

RELIABLE, BEST_EFFORT = "reliable", "best_effort"
VOLATILE, TRANSIENT_LOCAL = "volatile", "transient_local"


def request_for(offers: Iterable[Mapping[str, Any]]) -> tuple[str, str]:
    """(reliability, durability) to subscribe with, given the publishers' offered profiles."""
    offered = [(str(o["reliability"]), str(o["durability"])) for o in offers]
    if not offered:
        return RELIABLE, VOLATILE
    reliability = RELIABLE if all(r == RELIABLE for r, _ in offered) else BEST_EFFORT
    durability = TRANSIENT_LOCAL if all(d == TRANSIENT_LOCAL for _, d in offered) else VOLATILE
    return reliability, durability
