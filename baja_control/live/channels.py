"""The graph's topics as Foxglove channels: which topics, their schemas, rates and history depths.

Every topic the recorder records (:data:`baja_control.graph.topics.ALL_TOPICS`, the damper
board's feedback among them; ``/clock`` only on request) is offered. A channel's topic is the
fully qualified ROS name (``/sensors/daq``, ``/car2/sensors/daq`` under a namespace), its
schema the ROS 2 message definition with its dependencies (encoding ``ros2msg``, the
``.msg`` text rosbag2 puts in an MCAP bag) and its messages the CDR bytes as received
(encoding ``cdr``): the car deserialises nothing, Foxglove decodes them with the schema.

Rates: ``max_rate_hz`` for every channel, ``topic_rates`` ("sim/truth_block=5,/diagnostics=10")
for single topics; a rate of 0 leaves a topic out. History depth: a stream of samples
(sensor, command, state, clock) keeps only its newest message (depth 1: whatever arrived
between two wake-ups is one message to take, the older ones are never worth showing);
status topics keep 10 (every report of several publishers is a separate event).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from baja_control.errors import ConfigError
from baja_control.graph.topics import ALL_TOPICS, Topic, resolve

SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
#: Highest rate a channel may be given [Hz] (the graph's fastest topic, /clock, runs at 1 kHz).
MAX_RATE_HZ = 1000.0
#: Receive history per topic kind (see the module doc).
HISTORY_DEPTH: dict[str, int] = {"sensor": 1, "command": 1, "state": 1, "clock": 1, "status": 10}


@dataclass(frozen=True)
class ChannelSpec:
    """One Foxglove channel fed by one ROS topic."""

    topic: str  # fully qualified ROS topic name, also the channel's topic
    msgtype: str  # ROS type "pkg/msg/Name", also the schema's name
    kind: str  # the topic's QoS kind (baja_control.graph.topics)
    schema: bytes  # ros2msg definition, UTF-8, dependencies after '=' separator lines
    max_rate_hz: float  # messages forwarded per second at most [Hz]
    history_depth: int  # receive history of the ROS subscription [messages]


def live_topics(include_clock: bool = False) -> tuple[Topic, ...]:
    """The topics the live view offers: the recorded set (``/clock`` only when asked)."""
    return tuple(t for t in ALL_TOPICS if t.qos != "clock" or include_clock)


def parse_topic_rates(text: str, topics: tuple[Topic, ...], where: str = "topic_rates") -> dict[str, float]:
    """``"name=Hz,name=Hz"`` -> {topic name: rate [Hz]}; names as in ``topics`` (``sim/truth_block``,
    ``/diagnostics``; a leading '/' on a relative name is accepted). ConfigError on one line for
    a malformed entry, an unknown topic, a repeated one or a rate outside [0, MAX_RATE_HZ]."""
    names = {t.name: t.name for t in topics}
    names.update({"/" + t.name: t.name for t in topics if not t.name.startswith("/")})
    expected = f"expected 'topic=Hz' entries separated by commas, topic one of {sorted(t.name for t in topics)}"
    out: dict[str, float] = {}
    for entry in (e.strip() for e in text.split(",")):
        if not entry:
            continue
        name, sep, value = (part.strip() for part in entry.partition("="))
        if not sep or not name or not value:
            raise ConfigError(f"parameter '{where}': entry {entry!r} is not 'topic=Hz'; {expected}")
        if name not in names:
            raise ConfigError(f"parameter '{where}': entry {entry!r} names no live topic; {expected}")
        try:
            rate = float(value)
        except ValueError:
            rate = float("nan")
        if not 0.0 <= rate <= MAX_RATE_HZ:
            raise ConfigError(
                f"parameter '{where}': entry {entry!r} has rate {value!r}; expected a number of Hz "
                f"in [0, {MAX_RATE_HZ:g}] (0 leaves the topic out)"
            )
        if names[name] in out:
            raise ConfigError(f"parameter '{where}': topic '{names[name]}' is given twice; expected one rate per topic")
        out[names[name]] = rate
    return out


def ros2msg_schema(msgtype: str) -> str:
    """The full ROS 2 definition of ``msgtype`` (its ``.msg`` text, then each dependency after a
    '=' line and ``MSG: pkg/Name``), as rosbag2 writes it into an MCAP schema."""
    from baja_control.recording.typestore import typestore

    try:
        return str(typestore().generate_msgdef(msgtype, ros_version=2)[0])
    except Exception as exc:
        raise ConfigError(f"message type '{msgtype}' is not in the type store ({exc})") from None


def channel_specs(
    namespace: str,
    max_rate_hz: float,
    topic_rates: str = "",
    include_clock: bool = False,
    schema_of: Callable[[str], str] = ros2msg_schema,
) -> list[ChannelSpec]:
    """The channels of the live view under ``namespace``, in the order of :func:`live_topics`
    (topics given a rate of 0 are left out). ``schema_of(msgtype)`` gives the schema text."""
    if not 0.0 < max_rate_hz <= MAX_RATE_HZ:
        raise ConfigError(f"parameter 'max_rate_hz': value {max_rate_hz!r}; expected 0 < rate <= {MAX_RATE_HZ:g} Hz")
    topics = live_topics(include_clock)
    rates = parse_topic_rates(topic_rates, topics)
    schemas: dict[str, bytes] = {}
    out = []
    for topic in topics:
        rate = rates.get(topic.name, max_rate_hz)
        if rate == 0.0:
            continue
        if topic.msgtype not in schemas:
            schemas[topic.msgtype] = schema_of(topic.msgtype).encode("utf-8")
        out.append(
            ChannelSpec(
                topic=resolve(topic, namespace),
                msgtype=topic.msgtype,
                kind=topic.qos,
                schema=schemas[topic.msgtype],
                max_rate_hz=rate,
                history_depth=HISTORY_DEPTH[topic.qos],
            )
        )
    return out


def wake_interval_s(specs: list[ChannelSpec]) -> float:
    """How long the node sleeps between two takes [s]: one period of the fastest channel, so no
    channel is starved and a depth-1 history holds the newest sample of each wake-up."""
    if not specs:
        return 0.0
    return 1.0 / max(s.max_rate_hz for s in specs)
