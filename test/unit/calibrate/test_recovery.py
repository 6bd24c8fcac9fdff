"""The calibration recovers a known parameter set from targets that set produced, and
finds the flat direction of a problem whose data fix only a sum."""

import numpy as np
import pytest

from baja_sim.calibrate.experiments import ExperimentSettings
from baja_sim.calibrate.fit import FitOptions, Problem, calibrate
from baja_sim.calibrate.space import ParameterSpace, parse_parameters
from baja_sim.calibrate.targets import Target
from baja_sim.vehicle_params import VehicleParams


def _table(rows):
    return parse_parameters(
        {"parameters": [{"key": k, "lo": lo, "hi": hi, "source": "test"} for k, lo, hi in rows]}, "t"
    )


def test_recovers_a_known_parameter_set():
    space = ParameterSpace(
        _table(
            [
                ("passive_damper.curve_scale", 0.8, 2.0),
                ("installation.mr_lever_ratio_rear", 0.12, 0.30),
                ("mass.unsprung_mass_front_kg", 8.0, 16.0),
            ]
        ),
        VehicleParams(),
    )
    settings = ExperimentSettings(ride_duration_s=3.0, ride_skip_s=0.5)
    truth = np.array([0.6, 0.3, 0.7])
    probe = [
        Target("wb", "ride", "weighted_rms_wb_lp20hz", 0.0, 0.02, "m/s^2", "synthetic"),
        Target("fl", "ride", "wheel_rms_lp20hz[0]", 0.0, 0.3, "m/s^2", "synthetic"),
        Target("droop", "static", "rear_mr_droop_m", 0.0, 0.0005, "m", "synthetic"),
        Target("mass", "static", "total_mass_kg", 0.0, 1.0, "kg", "synthetic"),
    ]
    model = Problem(space, probe, settings).evaluate(truth[None, :])[0].model
    targets = [
        Target(t.name, t.experiment, t.metric, float(v), t.sigma, t.unit, t.source) for t, v in zip(probe, model)
    ]
    res = calibrate(space, targets, settings, FitOptions(popsize=4, maxiter=6, polish_nfev=10, ensemble_members=3))
    # stated tolerance: within 5 % of each plausible range, and the targets matched within their sigma
    assert np.all(np.abs(res.best.u - truth) < 0.05), (res.best.u, truth)
    assert res.best.chi2 < 1.0
    assert res.best.chi2 < res.base.chi2
    assert res.best in res.ensemble and res.members[0] is res.best
    rows = res.parameter_table()
    assert [r["key"] for r in rows] == space.names
    assert all(r["ensemble_min"] <= r["identified"] <= r["ensemble_max"] for r in rows)


def test_flat_direction_of_a_sum():
    """Total mass fixes m_front + m_rear only: the flat direction is (1, -1)/sqrt(2), each
    axis lies half in it, and the posterior sd follows the closed form."""
    space = ParameterSpace(
        _table([("mass.unsprung_mass_front_kg", 8.0, 16.0), ("mass.unsprung_mass_rear_kg", 8.0, 16.0)]), VehicleParams()
    )
    targets = [Target("mass", "static", "total_mass_kg", 300.0, 1.0, "kg", "synthetic")]
    res = calibrate(
        space, targets, ExperimentSettings(constraints=False), FitOptions(popsize=5, maxiter=5, polish_nfev=5)
    )
    flat = res.flat_directions()
    assert len(flat) == 1
    comb = flat[0]["combination"]
    assert abs(abs(comb["mass.unsprung_mass_front_kg"]) - 2**-0.5) < 1e-3
    assert comb["mass.unsprung_mass_front_kg"] == pytest.approx(-comb["mass.unsprung_mass_rear_kg"], abs=1e-3)
    assert np.allclose(res.flat_share(), 0.5, atol=1e-6)
    # d(total)/du = 2 x 8 kg per unit coordinate, sigma 1 kg: J = [16, 16]
    assert np.allclose(res.jacobian, [[16.0, 16.0]], rtol=1e-6)
    sd = np.sqrt(0.5 / (512.0 + 12.0) + 0.5 / 12.0)
    assert np.allclose(res.gauss_newton_sd(), sd, rtol=1e-6)
    assert res.best.chi2 < 0.01


def test_lean_ride_summary_equals_ride_summary():
    from baja_sim.calibrate.experiments import LEAN_RIDE_KEYS, lean_ride_summary
    from baja_sim.evaluation import ride_summary
    from baja_sim.maneuvers import ride
    from baja_sim.vehicle import simulate_batch

    tr = simulate_batch(ride("belgian_block", 25.0, 2.0), [VehicleParams()])[0]
    a, b = lean_ride_summary(tr, 0.5), ride_summary(tr, skip_s=0.5)
    drift = {"lateral_drift_m", "lateral_wander_m"}  # the drivability check's, not in ride_summary
    for k in set(LEAN_RIDE_KEYS) - drift:
        assert np.allclose(a[k], b[k], rtol=1e-12, atol=0.0), k
    y = tr.position_m[:, 1] - tr.position_m[0, 1]
    assert a["lateral_drift_m"] == abs(y[-1]) and a["lateral_wander_m"] == np.max(np.abs(y))


def test_a_parameter_the_data_cannot_see_keeps_its_base_value():
    base = VehicleParams()
    space = ParameterSpace(
        _table([("mass.unsprung_mass_front_kg", 8.0, 16.0), ("steering.steering_arm_m", 0.045, 0.10)]), base
    )
    targets = [Target("mass", "static", "total_mass_kg", 303.0, 1.0, "kg", "synthetic")]
    res = calibrate(
        space, targets, ExperimentSettings(constraints=False), FitOptions(popsize=5, maxiter=4, polish_nfev=5)
    )
    rows = {r["key"]: r for r in res.parameter_table()}
    assert rows["steering.steering_arm_m"]["verdict"] == "undetermined"
    assert rows["steering.steering_arm_m"]["sd_over_prior"] == pytest.approx(1.0)
    assert rows["mass.unsprung_mass_front_kg"]["verdict"] == "determined"
    assert res.kept_at_base == ["steering.steering_arm_m"]
    assert res.best_values()[1] == pytest.approx(base.steering.steering_arm_m, rel=1e-12)
    # 303 kg = sprung + 2 (m_f + 12 kg): m_f = (303 - 251.71) / 2 - 12
    assert res.best_values()[0] == pytest.approx((303.0 - 251.71) / 2 - 12.0, abs=0.05)


def test_a_candidate_scores_the_same_in_any_batch():
    """The effective road is fixed to the base car: a candidate's figures do not depend on
    which other candidates share its kernel batch."""
    space = ParameterSpace(_table([("mass.unsprung_mass_front_kg", 8.0, 16.0)]), VehicleParams())
    settings = ExperimentSettings(ride_duration_s=1.5, ride_skip_s=0.5, chunk=2, constraints=False)
    t = [Target("fl", "ride", "wheel_rms_lp20hz[0]", 20.0, 1.0, "m/s^2", "synthetic")]
    prob = Problem(space, t, settings)
    alone = prob.evaluate(np.array([[0.9]]))[0].model
    paired = prob.evaluate(np.array([[0.0], [0.9]]))[1].model
    assert np.array_equal(alone, paired)
