"""The recorder's request per topic from the publishers' offers (rosbag2's rule), checked
against rclpy's own compatibility check for every combination."""

from __future__ import annotations

from itertools import product

import pytest
from rclpy.qos import DurabilityPolicy, QoSCompatibility, QoSProfile, ReliabilityPolicy, qos_check_compatible

from baja_control.recording.qos_match import request_for

RELIABILITY = {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT}
DURABILITY = {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL}


def _profile(rel: str, dur: str) -> QoSProfile:
    return QoSProfile(depth=10, reliability=RELIABILITY[rel], durability=DURABILITY[dur])


def test_no_publisher_asks_for_what_the_cars_publishers_offer():
    assert request_for([]) == ("reliable", "volatile")


@pytest.mark.parametrize(
    "offers", [list(c) for n in (1, 2) for c in product(product(RELIABILITY, DURABILITY), repeat=n)]
)
def test_the_request_matches_every_publisher_and_is_the_strongest_that_does(offers):
    want = request_for([{"reliability": r, "durability": d} for r, d in offers])
    request = _profile(*want)
    for r, d in offers:  # compatible with every publisher (rclpy's check: no ERROR)
        result, _reason = qos_check_compatible(_profile(r, d), request)
        assert result != QoSCompatibility.ERROR, (offers, want)
    # no stronger request would do: reliable only if all reliable, transient local only if all are
    assert (want[0] == "reliable") == all(r == "reliable" for r, _ in offers)
    assert (want[1] == "transient_local") == all(d == "transient_local" for _, d in offers)
