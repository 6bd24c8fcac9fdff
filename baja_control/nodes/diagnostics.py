"""One ``diagnostic_msgs/DiagnosticArray`` with one status, as the car's nodes publish them on
``/diagnostics`` (levels: DiagnosticStatus.OK / WARN / ERROR); every status also says whether
its process's memory is locked and its collector frozen (:func:`baja_control.nodes.realtime.diagnostic_values`)."""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from baja_control.nodes import realtime


def diagnostic_array(
    stamp: Any, name: str, hardware_id: str, level: bytes, message: str, values: dict[str, Any]
) -> DiagnosticArray:
    """``values`` become key/value pairs (``str(value)``: lists and numbers as Python prints them),
    followed by the process's memory settings."""
    status = DiagnosticStatus()
    status.name, status.hardware_id = name, hardware_id
    status.level, status.message = level, message
    status.values = [KeyValue(key=k, value=str(v)) for k, v in {**values, **realtime.diagnostic_values()}.items()]
    arr = DiagnosticArray()
    arr.header.stamp = stamp
    arr.status = [status]
    return arr
