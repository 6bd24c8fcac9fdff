"""Topics of the hardware drivers (relative names; defined with the graph's topics in
:mod:`baja_control.graph.topics`, so the recorder takes them)."""

from __future__ import annotations

from baja_control.graph.topics import DAMPER_FEEDBACK

__all__ = ["DAMPER_FEEDBACK"]
