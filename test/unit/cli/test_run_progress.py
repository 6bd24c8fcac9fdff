"""A run with a progress callback: the same trace as without, the simulated time reported in order."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.api import ControlChoice, RideSpec, closed_loop_controller, control_settings, load_vehicle
from baja_sim.vehicle.runner import PROGRESS_CALLS, simulate_detailed


@pytest.mark.parametrize("law", [None, "skyhook"])
def test_progress_changes_nothing_and_reports_the_simulated_time(law):
    vehicle = load_vehicle()
    scenario = RideSpec(road="flat", duration_s=0.3).scenario()

    def run(progress=None):
        control = None if law is None else control_settings(ControlChoice(law, damper="ideal"))
        controller, plant = closed_loop_controller(control, vehicle)
        return simulate_detailed(scenario, vehicle, controller=controller, plant=plant, progress=progress)

    plain_trace, plain_aux = run()
    seen: list[float] = []
    trace, aux = run(seen.append)
    for field in ("time_s", "accel_body_mps2", "wheel_travel_m", "tyre_vertical_force_n", "position_m"):
        np.testing.assert_array_equal(getattr(trace, field), getattr(plain_trace, field))
    np.testing.assert_array_equal(aux, plain_aux)
    assert 2 <= len(seen) <= PROGRESS_CALLS and seen == sorted(seen)
    assert seen[-1] == pytest.approx(scenario.duration_s, abs=2 * vehicle.integration.step_s)


def test_time_reporter_moves_a_bar_to_the_time_reached():
    from baja_sim.progress import NoProgress, time_reporter

    bar = NoProgress(20.0)
    report = time_reporter(bar)
    for t in (1.0, 7.5, 20.001):
        report(t)
    assert bar.n == 20.0
