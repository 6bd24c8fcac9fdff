"""The live view's topic -> channel mapping: the recorded set, names under a namespace, ros2msg
schemas that decode the CDR rclpy produces, per-topic rates, history depths, bad input refused."""

from __future__ import annotations

import math

import pytest

from baja_control.drivers.topics import DAMPER_FEEDBACK
from baja_control.errors import ConfigError
from baja_control.graph.topics import ALL_TOPICS, CLOCK, DAQ, DIAGNOSTICS, TRUTH_BLOCK
from baja_control.live.channels import (
    HISTORY_DEPTH,
    MESSAGE_ENCODING,
    SCHEMA_ENCODING,
    channel_specs,
    live_topics,
    parse_topic_rates,
    wake_interval_s,
)
from baja_control.live.params import LiveViewParams

SEPARATOR = "=" * 80


def test_every_recorded_topic_and_the_board_feedback_get_a_channel_clock_only_on_request() -> None:
    names = [s.topic for s in channel_specs("", 25.0)]
    expected = [("/" + t.name).replace("//", "/") for t in ALL_TOPICS if t is not CLOCK]
    assert names == expected
    assert "/damper/feedback" in names  # measured beside commanded currents in the layout
    assert "/clock" in [s.topic for s in channel_specs("", 25.0, include_clock=True)]
    assert len(set(names)) == len(names)


def test_channel_topics_are_the_fully_qualified_ros_names_under_the_namespace() -> None:
    by_name = {s.msgtype + " " + s.topic for s in channel_specs("/car2", 25.0)}
    assert f"{DAQ.msgtype} /car2/sensors/daq" in by_name
    assert f"{DIAGNOSTICS.msgtype} /diagnostics" in by_name  # absolute by convention: not namespaced
    assert f"{DAMPER_FEEDBACK.msgtype} /car2/damper/feedback" in by_name


def test_history_depth_per_kind_and_encodings() -> None:
    for s in channel_specs("", 25.0):
        assert s.history_depth == (10 if s.kind == "status" else 1)
    assert HISTORY_DEPTH["status"] > 1
    assert (SCHEMA_ENCODING, MESSAGE_ENCODING) == ("ros2msg", "cdr")


def _store_from_schema(name: str, text: str):
    """A rosbags type store built from the schema text alone, as Foxglove parses it: the first
    section is ``name``, each later one starts with 'MSG: pkg/Name'."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.EMPTY)
    sections = text.split(SEPARATOR + "\n")
    types = dict(get_types_from_msg(sections[0], name))
    for sec in sections[1:]:
        head, _, body = sec.partition("\n")
        assert head.startswith("MSG: "), head
        pkg, _, typ = head[5:].strip().partition("/")
        types.update(get_types_from_msg(body, f"{pkg}/msg/{typ}"))
    store.register(types)
    return store


_SCALARS = {
    "double": 0.25,
    "float": 0.5,
    "boolean": True,
    "octet": b"\x02",
    "string": "abc",
    "uint8": 7,
    "uint16": 513,
    "uint32": 70_000,
    "uint64": 2**40 + 3,
    "int32": -12,
    "int64": -(2**40),
}


def _filled(cls: type, k: int = 0):
    """An instance of ``cls`` with every field set to a non-default value (depending on its
    position ``k``, so equal types get different values), arrays and sequences non-empty."""
    from baja_control.nodes.msg_types import ros_class

    msg = cls()
    for j, (name, tp) in enumerate(cls.get_fields_and_field_types().items()):
        seq = tp.startswith("sequence<")
        base = tp.removeprefix("sequence<").rstrip(">")
        n = 0
        if "[" in base:
            base, _, size = base.partition("[")
            n = int(size.rstrip("]"))
        count = 2 if seq else n
        if "/" in base:
            pkg, _, typ = base.partition("/")
            sub = ros_class(f"{pkg}/msg/{typ}")
            value = [_filled(sub, k + j + i) for i in range(count)] if count else _filled(sub, k + j)
        else:
            one = _SCALARS[base]
            if isinstance(one, float):
                one = one * (k + j + 1)
            value = [one] * count if count else one
            if base == "double" and count:
                value = [one + i for i in range(count)]
        setattr(msg, name, value)
    return msg


def _same(ros_msg, decoded, where: str) -> None:
    """Every field of the rclpy message equals the decoded one's, recursively."""
    for name in ros_msg.get_fields_and_field_types():
        a, b = getattr(ros_msg, name), getattr(decoded, name)
        if hasattr(a, "get_fields_and_field_types"):
            _same(a, b, f"{where}.{name}")
        elif isinstance(a, (list, tuple)) or hasattr(a, "tolist"):
            items_a, items_b = list(a), list(b)
            assert len(items_a) == len(items_b), f"{where}.{name}"
            for i, (x, y) in enumerate(zip(items_a, items_b)):
                if hasattr(x, "get_fields_and_field_types"):
                    _same(x, y, f"{where}.{name}[{i}]")
                else:
                    assert x == y, f"{where}.{name}[{i}]: {x!r} != {y!r}"
        else:
            if isinstance(a, bytes):
                a = a[0]
            assert a == b, f"{where}.{name}: {a!r} != {b!r}"


@pytest.mark.parametrize("msgtype", sorted({s.msgtype for s in channel_specs("", 25.0)}))
def test_each_schema_alone_decodes_the_cdr_rclpy_publishes(msgtype: str) -> None:
    from rclpy.serialization import serialize_message

    from baja_control.nodes.msg_types import ros_class

    spec = next(s for s in channel_specs("", 25.0) if s.msgtype == msgtype)
    assert spec.schema.decode("utf-8").startswith(tuple("abcdefghijklmnopqrstuvwxyz"))  # the .msg text itself
    store = _store_from_schema(msgtype, spec.schema.decode("utf-8"))
    msg = _filled(ros_class(msgtype))
    _same(msg, store.deserialize_cdr(serialize_message(msg), msgtype), msgtype)


def test_topic_rates_override_the_default_and_zero_leaves_a_topic_out() -> None:
    specs = {s.topic: s for s in channel_specs("", 25.0, "sim/truth_block=5, /diagnostics=2,/sensors/extra=0")}
    assert specs["/sim/truth_block"].max_rate_hz == 5.0
    assert specs["/diagnostics"].max_rate_hz == 2.0
    assert specs["/sensors/daq"].max_rate_hz == 25.0
    assert "/sensors/extra" not in specs
    assert wake_interval_s(list(specs.values())) == pytest.approx(1 / 25.0)
    faster = channel_specs("", 25.0, "sensors/daq=100")
    assert wake_interval_s(faster) == pytest.approx(0.01)
    assert wake_interval_s([]) == 0.0


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("sensors/daq", "is not 'topic=Hz'"),
        ("sensors/daq=", "is not 'topic=Hz'"),
        ("=5", "is not 'topic=Hz'"),
        ("sensors/dac=5", "names no live topic"),
        ("sensors/daq=fast", "has rate 'fast'"),
        ("sensors/daq=-1", "has rate '-1'"),
        ("sensors/daq=nan", "has rate 'nan'"),
        ("sensors/daq=5000", "has rate '5000'"),
        ("sensors/daq=5,/sensors/daq=6", "is given twice"),
    ],
)
def test_a_bad_topic_rates_entry_is_one_line_naming_the_parameter_and_entry(text: str, fragment: str) -> None:
    with pytest.raises(ConfigError) as err:
        parse_topic_rates(text, live_topics())
    message = str(err.value)
    assert "parameter 'topic_rates'" in message and fragment in message and "\n" not in message


def test_the_node_parameters_check_host_and_rates_at_load() -> None:
    ok = LiveViewParams.from_mapping({"host": "0.0.0.0", "port": 0, "topic_rates": "sim/truth_block=5"})
    assert (ok.host, ok.port) == ("0.0.0.0", 0)
    assert LiveViewParams().host == "127.0.0.1" and LiveViewParams().port == 8765
    for bad, fragment in (
        ({"host": "my host"}, "parameter 'host'"),
        ({"port": 70000}, "port"),
        ({"topic_rates": "x=1"}, "topic_rates"),
        ({"max_rate_hz": 0.0}, "max_rate_hz"),
        ({"port": "8765"}, "port"),
    ):
        with pytest.raises(ConfigError) as err:
            LiveViewParams.from_mapping(bad, origin="live_view parameters")
        assert fragment in str(err.value) and "\n" not in str(err.value)
    assert math.isclose(channel_specs("", 10.0)[0].max_rate_hz, 10.0)
    with pytest.raises(ConfigError, match="max_rate_hz"):
        channel_specs("", 0.0)


def test_truth_block_is_a_live_topic() -> None:  # the simulator's 1 kHz truth, for desk runs
    assert TRUTH_BLOCK in live_topics()
