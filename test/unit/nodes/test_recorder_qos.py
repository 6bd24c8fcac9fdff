"""The recorder's rclpy QoS -> rosbag2 version 9 mapping reads back, through rosbags, as the same policies."""

from __future__ import annotations

from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2.metadata import parse_qos

from baja_control.nodes.recorder import offered_qos_dict
from baja_control.recording.mcap_bag import QOS_KEYS


def test_offered_qos_dict_round_trips_through_rosbags():
    qos = QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=37,
        reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
        deadline=Duration(seconds=1, nanoseconds=5),
        lifespan=Duration(nanoseconds=2_500_000_000),
        liveliness=LivelinessPolicy.MANUAL_BY_TOPIC,
        liveliness_lease_duration=Duration(seconds=3),
    )
    d = offered_qos_dict(qos)
    assert tuple(d) == QOS_KEYS
    assert d["deadline"] == {"sec": 1, "nsec": 5} and d["lifespan"] == {"sec": 2, "nsec": 500_000_000}
    (back,) = parse_qos([d])
    assert (back.history.name, back.depth, back.reliability.name, back.durability.name, back.liveliness.name) == (
        "KEEP_LAST",
        37,
        "BEST_EFFORT",
        "TRANSIENT_LOCAL",
        "MANUAL_BY_TOPIC",
    )
    assert (back.liveliness_lease_duration.sec, back.liveliness_lease_duration.nsec) == (3, 0)
    assert back.avoid_ros_namespace_conventions is False
