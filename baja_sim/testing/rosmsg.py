"""Fill ROS 2 messages deterministically and turn them into plain data.

Used by the interface tests: a publisher fills every field of every baja_msgs
type with distinct values, a subscriber in another process turns what it
received into plain data, and the test compares that with the expectation.
Works from the message classes' own introspection; no rclpy import.
"""

from __future__ import annotations

import importlib
import re
from typing import Any

_INT_RANGES = {
    "int8": (-128, 127),
    "uint8": (0, 255),
    "int16": (-32768, 32767),
    "uint16": (0, 65535),
    "int32": (-(2**31), 2**31 - 1),
    "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1),
    "uint64": (0, 2**64 - 1),
    "octet": (0, 255),
    "char": (0, 255),
    "byte": (0, 255),
}
_ARRAY = re.compile(r"^(?P<base>[^\[<]+)\[(?P<n>\d+)\]$")
_SEQ = re.compile(r"^sequence<(?P<base>[^,>]+)(,\s*\d+)?>$")


def message_class(type_name: str) -> type:
    """``"pkg/Msg"`` or ``"pkg/msg/Msg"`` -> the Python message class."""
    parts = type_name.split("/")
    pkg, name = parts[0], parts[-1]
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def _scalar(base: str, k: int) -> Any:
    if base in ("double", "float"):
        return float(k) + 0.5 if base == "float" else k * 1.25 + 0.001 * k
    if base == "boolean":
        return k % 2 == 1
    if base == "string":
        return f"s{k}"
    if base in _INT_RANGES:
        lo, hi = _INT_RANGES[base]
        return lo + (k * 7) % (min(hi - lo, 10**6) + 1) if lo < 0 else (k * 7) % (min(hi, 10**6) + 1)
    return None


def fill(msg_cls: type, seed: int = 1) -> Any:
    """An instance of ``msg_cls`` with every field set to a distinct, seed-dependent value."""
    msg = msg_cls()
    counter = [seed * 101]

    def nxt() -> int:
        counter[0] += 1
        return counter[0]

    def value_for(ftype: str) -> Any:
        m = _ARRAY.match(ftype) or _SEQ.match(ftype)
        if m:
            n = int(m.group("n")) if "n" in m.groupdict() and m.group("n") else 3
            return [value_for(m.group("base")) for _ in range(n)]
        v = _scalar(ftype, nxt())
        if v is not None:
            return v
        sub = message_class(ftype)()
        for name, t in sub.get_fields_and_field_types().items():
            setattr(sub, name, _fix_time(ftype, name, value_for(t)))
        return sub

    for name, ftype in msg.get_fields_and_field_types().items():
        setattr(msg, name, value_for(ftype))
    return msg


def _fix_time(ftype: str, name: str, value: Any) -> Any:
    # builtin_interfaces/Time.nanosec must be < 1e9.
    if ftype.startswith("builtin_interfaces/") and name == "nanosec":
        return int(value) % 1_000_000_000
    return value


def to_plain(msg: Any) -> Any:
    """Nested dict/list/scalar form of a message (numpy arrays become lists)."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: to_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if hasattr(msg, "tolist"):
        return msg.tolist()
    if isinstance(msg, (list, tuple)):
        return [to_plain(v) for v in msg]
    if isinstance(msg, bytes):
        return list(msg)
    return msg


def interface_types(package: str) -> list[str]:
    """Every message type name ("pkg/Msg") a generated interface package exports."""
    module = importlib.import_module(f"{package}.msg")
    return sorted(
        f"{package}/{name}"
        for name in dir(module)
        if not name.startswith("_") and hasattr(getattr(module, name), "get_fields_and_field_types")
    )
