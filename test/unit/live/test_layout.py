"""The Foxglove layout in the repository (config/foxglove/baja_layout.json) shows only what the
live view advertises: every topic it names is a channel of the node, every message path a field
of that channel's type (array indices in range), and it has the panels the pit needs."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from baja_control.live.channels import channel_specs
from baja_control.nodes.msg_types import ros_class

LAYOUT = Path(__file__).resolve().parents[3] / "config" / "foxglove" / "baja_layout.json"
_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$")


def _layout() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(LAYOUT.read_text(encoding="utf-8"))
    return data


def _panels(node: Any) -> Iterator[str]:
    if isinstance(node, str):
        yield node
    else:
        yield from _panels(node["first"])
        yield from _panels(node["second"])


def _references(config: dict[str, Any]) -> Iterator[str]:
    """Every message path or topic a panel config names."""
    for p in config.get("paths", []):
        yield p["value"]
    for key in ("topicToRender", "topicPath"):
        if config.get(key):
            yield config[key]


def _advertised() -> dict[str, str]:
    return {s.topic: s.msgtype for s in channel_specs("", 25.0)}


def _check_path(path: str, channels: dict[str, str]) -> None:
    topic = max((t for t in channels if path == t or path.startswith(t + ".")), key=len, default=None)
    assert topic is not None, f"'{path}' names no channel the live view advertises ({sorted(channels)})"
    cls: Any = ros_class(channels[topic])
    for part in path[len(topic) + 1 :].split(".") if path != topic else []:
        assert cls is not None, f"'{path}': '{part}' follows a field that is not a message"
        m = _PART.match(part)
        assert m, f"'{path}': '{part}' is not a field[index]"
        name, index = m.group(1), m.group(2)
        fields = cls.get_fields_and_field_types()
        assert name in fields, f"'{path}': {cls.__name__} has no field '{name}' (fields {sorted(fields)})"
        tp = fields[name]
        size = re.search(r"\[(\d+)\]$", tp)
        if index is not None:
            assert size or tp.startswith("sequence<"), f"'{path}': '{name}' ({tp}) is not an array"
            if size:
                assert int(index) < int(size.group(1)), f"'{path}': index {index} outside {tp}"
            tp = re.sub(r"\[\d+\]$", "", tp.removeprefix("sequence<").rstrip(">"))
        if "/" in tp:
            pkg, _, typ = tp.partition("/")
            cls = ros_class(f"{pkg}/msg/{typ}")
        else:
            cls = None  # a leaf: nothing may follow


def test_every_topic_and_field_the_layout_names_is_advertised() -> None:
    layout = _layout()
    channels = _advertised()
    refs = [r for cfg in layout["configById"].values() for r in _references(cfg)]
    assert len(refs) > 10
    for ref in refs:
        _check_path(ref, channels)


def test_the_path_check_catches_a_wrong_topic_field_or_index() -> None:
    channels = _advertised()
    for bad in (
        "/sensors/dac.damper_stroke_m[0]",
        "/sensors/daq.damper_strokes[0]",
        "/sensors/daq.damper_stroke_m[4]",
        "/control/damper_current.current_a[1].x",
        "/car2/sensors/daq.damper_stroke_m[0]",
    ):
        with pytest.raises(AssertionError):
            _check_path(bad, channels)


def test_the_layout_tree_and_panels_match_and_cover_what_the_pit_needs() -> None:
    layout = _layout()
    placed = list(_panels(layout["layout"]))
    assert sorted(placed) == sorted(layout["configById"]), "every panel placed once, every placed panel configured"
    kinds = {pid.split("!")[0] for pid in placed}
    assert {"Plot", "StateTransitions", "DiagnosticSummary"} <= kinds
    refs = {r for cfg in layout["configById"].values() for r in _references(cfg)}
    topics_fields = {r.split("[")[0] for r in refs}
    assert "/sensors/daq.body_accel_mps2" in topics_fields  # body accelerations
    assert "/sensors/daq.damper_stroke_m" in topics_fields  # damper strokes
    assert "/control/damper_current.current_a" in topics_fields  # commanded currents
    assert "/control/force_demand.control_mode" in refs  # the control law in force
    assert "/diagnostics" in refs
    for cfg in layout["configById"].values():
        for p in cfg.get("paths", []):
            assert p["timestampMethod"] == "receiveTime"  # the log time the live view sends
