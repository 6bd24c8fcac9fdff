"""Ride or handling figures computed from a recorded graph run, plus the bag's health."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from baja_control.names import Scenario
from baja_sim.bag.reader import read_messages, topic_summary
from baja_sim.bag.trace import trace_from_bag


def command_stats(bag: str | Path, topic: str = "/control/damper_current") -> dict[str, Any]:
    """Mean current per corner, % of cycles saturated, fail-safe cycles, NaN count."""
    rows, sat, fs, nan = [], [], 0, 0
    for m in read_messages(bag, [topic]):
        cur = np.asarray(m.msg.current_a, dtype=float)
        nan += int(np.sum(~np.isfinite(cur)))
        rows.append(cur)
        sat.append(np.asarray(m.msg.saturated_high, bool) | np.asarray(m.msg.saturated_low, bool))
        fs += int(m.msg.failsafe_state != 0)
    if not rows:
        return {"commands": 0}
    cur = np.array(rows)
    return {
        "commands": len(rows),
        "mean_current_a": cur.mean(axis=0).tolist(),
        "max_current_a": cur.max(axis=0).tolist(),
        "min_current_a": cur.min(axis=0).tolist(),
        "saturation_pct": (100.0 * np.mean(sat, axis=0)).tolist(),
        "failsafe_commands": fs,
        "non_finite_currents": nan,
    }


def summarize(bag: str | Path, scenario: str, namespace: str = "") -> dict[str, Any]:
    from baja_sim.evaluation import handling_summary, ride_summary

    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    trace = trace_from_bag(bag, f"{ns}/sim/state")
    figures = ride_summary(trace) if scenario in (Scenario.RIDE, Scenario.BUMP) else handling_summary(trace)
    return {
        "bag": str(bag),
        "scenario": scenario,
        "figures": figures,
        "commands": command_stats(bag, f"{ns}/control/damper_current"),
        "topics": topic_summary(bag),
    }
