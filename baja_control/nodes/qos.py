"""QoS profiles per topic kind (the kinds are documented in baja_control.graph.topics).

``qos_for`` is what a publisher offers; ``subscription_qos`` what a controller asks for:
sensor data best effort (``rclpy.qos.qos_profile_sensor_data``'s policies, matching every
standard driver); commands reliable, keep last 1 (the damper driver: a command queued behind
a newer one is never worth sending, so after a stall only the newest goes out). The recorder
asks for what the publishers offer (:mod:`baja_control.recording.qos_match`).
Every subscription and publisher of the car's nodes is created with
``QoSOverridingOptions``, so ``qos_overrides.<topic>.<publisher|subscription>.<policy>``
parameters (e.g. in a parameter file) are honoured, as ROS 2 tools expect.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions

from baja_control.graph.topics import Topic

PROFILES: dict[str, QoSProfile] = {
    "sensor": QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=100,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    ),
    "command": QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=100,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    ),
    "state": QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=100,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    ),
    "status": QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=100,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    ),
    "clock": QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=1,
        reliability=ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.VOLATILE,
    ),
}

#: What a controller's sensor subscription asks for: the sensor-data profile's policies.
SENSOR_SUBSCRIPTION = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)


#: What a command consumer on the car (the damper driver) asks for: the newest command only.
LATEST_COMMAND_SUBSCRIPTION = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)


def qos_for(topic: Topic) -> QoSProfile:
    """The profile a publisher of ``topic`` offers (and a reader that must see everything asks for)."""
    return PROFILES[topic.qos]


def subscription_qos(topic: Topic) -> QoSProfile:
    """The profile a controller or the damper driver subscribes to ``topic`` with."""
    if topic.qos == "sensor":
        return SENSOR_SUBSCRIPTION
    return LATEST_COMMAND_SUBSCRIPTION if topic.qos == "command" else PROFILES[topic.qos]


def overriding() -> QoSOverridingOptions:
    """Reliability, history, depth and durability overridable by ``qos_overrides`` parameters."""
    return QoSOverridingOptions.with_default_policies()
