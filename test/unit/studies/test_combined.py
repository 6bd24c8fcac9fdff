"""Combined scenarios and the Pareto front."""

import itertools

import numpy as np

from baja_sim.studies.combined import SCENARIOS, combined_scenario, pareto_front


def test_pareto_front_equals_brute_force():
    rng = np.random.default_rng(3)
    P = rng.random((40, 2))
    P[5] = P[7]  # duplicates are both kept (neither strictly dominates)
    front = set(pareto_front(P))
    brute = {i for i in range(len(P)) if not any(np.all(P[j] <= P[i]) and np.any(P[j] < P[i]) for j in range(len(P)))}
    assert front == brute
    for i, j in itertools.combinations(sorted(front), 2):
        assert not (np.all(P[i] <= P[j]) and np.any(P[i] < P[j]))


def test_combined_scenarios_layout():
    for name in SCENARIOS:
        cs = combined_scenario(name, rough_s=4.0)
        sc = cs.scenario
        v = sc.speed_mps(np.array([0.0]))[0]
        x0, x1 = cs.rough_x_m
        assert abs((x1 - x0) - 4.0 * v) < 1e-9
        t0, t1 = cs.rack_window_s
        t = np.arange(0.0, sc.duration_s, 0.01)
        rack = sc.rack_m(t)
        on = np.abs(rack) > 0
        assert t[on].min() >= t0 - 1e-9 and t[on].max() <= t1 + 1e-9
        assert abs(np.max(rack) - 0.020) < 1e-4
        s = sc.road.s_m
        z = np.abs(sc.road.z_left_m)
        assert np.max(z[(s > x0 + 1.0) & (s < x1)]) > 0.005  # rough where it should be
        assert np.all(z[s > x1 + 2.0] == 0.0)  # flat after it
        if name == "ride_then_lane_change":
            assert t0 * v > x1  # the manoeuvre is on the flat
        else:
            assert t1 * v < x0


def test_a_car_that_never_reaches_the_rough_section_is_reported_as_left_course():
    from dataclasses import replace

    from baja_sim.studies.combined import combined_metrics
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle_params import VehicleParams

    cs = combined_scenario("lane_change_then_ride", rough_s=3.0)
    trace = simulate(cs.scenario, VehicleParams())
    on = combined_metrics(cs, trace)
    assert on["left_course"] is False and on["weighted_rms_wb"] > 0.0
    # the same run, but the car stops 1 m short of the rough section (as a car that spun out)
    x0 = cs.rough_x_m[0]
    pos = trace.position_m.copy()
    pos[:, 0] = np.minimum(pos[:, 0], x0 - 1.0)
    off = combined_metrics(cs, replace(trace, position_m=pos))
    assert off["left_course"] is True and "weighted_rms_wb" not in off
    assert off["x_max_m"] == x0 - 1.0
    assert off["roll_max_deg"] == on["roll_max_deg"]  # the manoeuvre window's figures are still given
