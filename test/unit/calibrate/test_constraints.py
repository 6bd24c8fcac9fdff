"""Identification of buildable cars: hard-point coordinates as fitted keys, the passive
ride study's experiments, and the constraints that reject a candidate (geometry first,
without simulating)."""

import math

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_sim.calibrate.experiments import (
    EXPERIMENTS,
    Experiments,
    ExperimentSettings,
    optimum_summary,
    split_experiment,
)
from baja_sim.calibrate.fit import PENALTY, Problem
from baja_sim.calibrate.space import ParameterSpace, parse_parameters, split_component
from baja_sim.calibrate.targets import parse_targets
from baja_sim.vehicle.buildable import BuildLimits, build_problems, limit_violations
from baja_sim.vehicle_params import VehicleParams


def _hp_car(**groups) -> VehicleParams:
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    p = p.replace(steering=p.steering.replace(steering_arm_m=0.07))  # the points' tie-rod arm
    for g, changes in groups.items():
        p = p.replace(**{g: getattr(p, g).replace(**changes)})
    return p


def test_a_coordinate_of_a_hard_point_is_a_fitted_key():
    table = parse_parameters(
        {"parameters": [{"key": "hard_points_front.upper_inner_m[2]", "lo": 0.30, "hi": 0.37, "source": "a"}]},
        "p.yaml",
    )
    assert table[0].unit == "m" and split_component(table[0].key) == ("hard_points_front.upper_inner_m", 2)
    base = _hp_car()
    space = ParameterSpace(table, base)
    assert space.base_values()[0] == pytest.approx(base.hard_points_front.upper_inner_m[2])
    p = space.params([0.345])
    assert p.hard_points_front.upper_inner_m == (0.0, 0.25, 0.345)  # x and y untouched
    assert p.hard_points_rear.upper_inner_m == base.hard_points_rear.upper_inner_m
    assert space.changed_leaves([0.345])["hard_points_front.upper_inner_m"] == [0.0, 0.25, 0.345]


@pytest.mark.parametrize(
    "key",
    ["hard_points_front.upper_inner_m[3]", "mass.sprung_mass_kg[0]", "hard_points_front.no_such_m[1]"],
)
def test_a_bad_coordinate_key_is_one_line_naming_it(key):
    with pytest.raises(ConfigError) as e:
        parse_parameters({"parameters": [{"key": key, "lo": 0.0, "hi": 0.1, "source": "a"}]}, "p.yaml")
    msg = str(e.value)
    assert key in msg and "\n" not in msg and "expected" in msg


def _target(experiment: str) -> dict:
    return {
        "name": "t",
        "experiment": experiment,
        "metric": "weighted_rms_wb",
        "value": 1.0,
        "sigma": 0.1,
        "unit": "m/s^2",
        "source": "s",
    }


def test_a_ride_at_a_damping_factor_is_an_experiment():
    (t,) = parse_targets({"targets": [_target("ride@0.075")]}, "t.yaml", EXPERIMENTS)
    assert split_experiment(t.experiment) == ("ride", 0.075)
    for bad in ("ride@1.5", "slalom@0.2", "ride@x", "ride@", "passive"):
        with pytest.raises(ConfigError) as e:
            parse_targets({"targets": [_target(bad)]}, "t.yaml", EXPERIMENTS)
        assert repr(bad) in str(e.value) and "\n" not in str(e.value)


def test_the_passive_optimum_is_the_vertex_in_log_c_fac():
    # Wb = 0.95 + 2 (ln c - ln 0.06)^2: a parabola in ln c through any three points -> exact
    cs = (0.025, 0.075, 0.2)
    wb = {c: 0.95 + 2.0 * (math.log(c) - math.log(0.06)) ** 2 for c in cs}
    o = optimum_summary(wb)
    assert o["c_fac"] == pytest.approx(0.06, rel=1e-9)
    assert o["weighted_rms_wb"] == pytest.approx(0.95, rel=1e-9)
    # falling all the way down: the optimum is the lowest c_fac run, not an extrapolation
    assert optimum_summary({0.025: 0.8, 0.075: 0.9, 0.2: 1.0})["c_fac"] == 0.025
    assert optimum_summary({0.025: 1.2, 0.075: 1.1, 0.2: 1.0})["c_fac"] == 0.2


def test_geometry_that_breaks_a_limit_is_rejected_before_anything_is_simulated(monkeypatch):
    import baja_sim.vehicle as V

    def no_runs(*a, **k):
        raise AssertionError("simulated a candidate the geometry already rejects")

    monkeypatch.setattr(V, "simulate_batch", no_runs)
    # a soft rear spring (low pre-charge) sags beyond 45 %
    soft = _hp_car(spring={"precharge_rear_pa": 3.0e5})
    # the upper pivots level with the ball joints: near-parallel arms, the instant centre far outside the track
    wide_ic = _hp_car(hard_points_front={"upper_inner_m": (0.0, 0.25, 0.3605)})
    ex = Experiments({"ride", "slalom", "static"}, ExperimentSettings.quick())
    out = ex.evaluate_checked([soft, wide_ic, None])
    assert all(o.summaries is None and o.excess > 0 for o in out)
    assert any("rear axle: static sag" in s and "hard_points_rear.unit_arm_m" in s for s in out[0].problems)
    assert any("front-view instant centre" in s and "track" in s for s in out[1].problems)
    assert all("\n" not in s for o in out for s in o.problems)


def test_limit_violations_name_the_parameter_and_the_limit():
    base = _hp_car()
    assert build_problems(base) == []
    # the MR damper's body mount 20 mm lower: it bottoms before the unit does
    low_mr = _hp_car(hard_points_rear={"mr_body_m": (0.0, 0.2007, 0.3854)})
    (v,) = [v for v in limit_violations(low_mr) if "MR damper" in v.line]
    assert "hard_points_rear.mr_body_m" in v.line and "73 mm" in v.line and v.excess > 0
    arm = _hp_car(steering={"steering_arm_m": 0.052})
    (line,) = build_problems(arm)
    assert line.startswith("steering.steering_arm_m = 0.0520 m") and "tie_outer_m" in line
    # the limit is the track: a wider allowance (2 tracks) accepts the near-parallel arms' centre
    wide_ic = _hp_car(hard_points_front={"upper_inner_m": (0.0, 0.25, 0.345)})
    assert any("inside the car's track" in s for s in build_problems(wide_ic))
    assert not any(
        "inside the car's track" in s for s in build_problems(wide_ic, BuildLimits(swing_arm_max_tracks=5.0))
    )


def test_rejected_candidates_rank_after_every_feasible_one_and_by_their_excess():
    from baja_sim.calibrate.targets import Target

    base = _hp_car()
    table = parse_parameters(
        {"parameters": [{"key": "spring.precharge_rear_pa", "lo": 2.0e5, "hi": 6.0e5, "source": "a"}]}, "p.yaml"
    )
    space = ParameterSpace(table, base)
    targets = [Target("mass", "static", "total_mass_kg", 300.0, 5.0, "kg", "s")]
    prob = Problem(space, targets, ExperimentSettings(constraints=True), None)
    # static-only targets: the driveability runs still happen for an accepted candidate, so
    # keep this to the geometric rejections: pre-charges of 2.0 and 2.4 bar sag the rear far beyond 45 %
    ev = prob.experiments.evaluate_checked([space.params([2.0e5]), space.params([2.4e5])])
    assert ev[0].excess > ev[1].excess > 0
    chi = [PENALTY * (1.0 + o.excess) for o in ev]
    assert chi[0] > chi[1] > PENALTY
    assert np.isfinite(chi).all()
