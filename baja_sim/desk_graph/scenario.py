"""The simulator node's scenario parameters -> the core's Scenario (pure, no rclpy)."""

from __future__ import annotations

from baja_control.names import Scenario
from baja_sim.desk_graph.node_params import ScenarioParams

DEFAULT_RIDE_DURATION_S = 15.0


def build_scenario(s: ScenarioParams, output_rate_hz: float):
    """The core's Scenario for these parameters; a nonzero duration_s overrides the
    manoeuvre's own length (a handling manoeuvre is then cut or run on straight)."""
    import dataclasses

    from baja_sim import maneuvers

    duration = s.duration_s or DEFAULT_RIDE_DURATION_S
    if s.maneuver == Scenario.RIDE:
        return maneuvers.ride(s.road, s.speed_kmh, duration, seed=s.seed, output_rate_hz=output_rate_hz)
    if s.maneuver == Scenario.BUMP:
        return maneuvers.bump_test(s.speed_kmh, duration, output_rate_hz=output_rate_hz)
    scenario = maneuvers.handling(s.maneuver, s.speed_kmh, output_rate_hz=output_rate_hz)
    return dataclasses.replace(scenario, duration_s=s.duration_s) if s.duration_s else scenario
