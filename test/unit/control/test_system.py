"""System controller: law selection, eq. 59 with a passive damper, axis conversion."""

import numpy as np
import pytest

from baja_control.control.params import DecisionParams, LawParams, SystemControllerParams
from baja_control.control.system import SystemController
from baja_control.errors import ConfigError
from baja_control.estimation import StateEstimate

K = np.array([0.6, 0.6, 0.7, 0.7])


def _est(zs, zu, xmr, t=0.0, ay=0.0):
    zs, zu = np.asarray(zs, float), np.asarray(zu, float)
    return StateEstimate(t, zs, zu, zs - zu, np.asarray(xmr, float), np.zeros(4), ay, 0.0, 0.0)


def test_skyhook_share_with_linear_passive_damper():
    c_pass = 500.0  # N s/m vertical
    ctl = SystemController(
        SystemControllerParams(law=LawParams(law="skyhook", gain_nspm=1200.0)),
        K,
        passive_vertical_force=lambda zsu: c_pass * zsu,
    )
    zs = np.array([0.5, 0.5, -0.5, 0.2])
    zu = np.array([0.0, 1.0, 0.0, 0.0])
    cmd = ctl.step(_est(zs, zu, K * (zs - zu)))
    exp_demand = np.where(zs * (zs - zu) > 0, 1200.0 * zs, 0.0)
    np.testing.assert_allclose(cmd.demand_vertical_n, exp_demand)
    exp_share = np.where((exp_demand - c_pass * (zs - zu)) * exp_demand > 0, exp_demand - c_pass * (zs - zu), 0.0)
    np.testing.assert_allclose(cmd.mr_force_axial_n, exp_share / K)
    assert cmd.mr_force_axial_n[0] == pytest.approx((600.0 - 250.0) / 0.6)


def test_groundhook_hybrid_and_passive_laws():
    zs, zu = np.array([0.3, -0.3, 0.3, -0.3]), np.array([0.6, -0.6, -0.1, 0.1])
    est = _est(zs, zu, K * (zs - zu))
    gh = SystemController(SystemControllerParams(law=LawParams(law="groundhook", gain_nspm=400.0)), K).step(est)
    np.testing.assert_allclose(gh.demand_vertical_n, np.where(zu * (zs - zu) < 0, -400.0 * zu, 0.0))
    pas = SystemController(SystemControllerParams(law=LawParams(law="passive")), K).step(est)
    assert np.all(pas.mr_force_axial_n == 0.0)


def test_eq60_option_uses_damper_velocity():
    p = SystemControllerParams(law=LawParams(law="skyhook", gain_nspm=1000.0, use_damper_velocity=True))
    ctl = SystemController(p, K)
    zs = np.full(4, 0.4)
    cmd = ctl.step(_est(zs, np.zeros(4), xmr=np.array([0.1, -0.1, 0.1, -0.1])))
    np.testing.assert_allclose(cmd.demand_vertical_n, [400.0, 0.0, 400.0, 0.0])


def test_decision_law_switches_gain_with_lateral_acceleration():
    p = SystemControllerParams(
        law=LawParams(law="decision"),
        decision=DecisionParams(ride_gain_nspm=0.0, handling_gain_nspm=4000.0, indicator_cutoff_hz=50.0),
    )
    ctl = SystemController(p, K)
    zs = np.full(4, 0.2)
    ride = ctl.step(_est(zs, np.zeros(4), K * zs, t=0.0, ay=0.0))
    assert ride.mode == "ride" and np.all(ride.mr_force_axial_n == 0.0)
    for k in range(1, 30):
        cmd = ctl.step(_est(zs, np.zeros(4), K * zs, t=k * 0.01, ay=9.0))
    assert cmd.mode == "handling" and ctl.mode_switches == 1
    np.testing.assert_allclose(cmd.mr_force_axial_n, 4000.0 * 0.2 / K)


def test_bad_ratio_and_bad_law_rejected():
    with pytest.raises(ConfigError):
        SystemController(SystemControllerParams(), np.array([0.6, 0.6, 0.0, 0.6]))
    with pytest.raises(ConfigError):
        LawParams(law="lqr")


def test_estimator_and_controller_on_sensor_frames():
    from baja_control.estimation import StateEstimator
    from baja_sim.sensors import SensorModel, SensorParams, default_geometry

    geo = default_geometry()
    params = SystemControllerParams(law=LawParams(law="skyhook", gain_nspm=1000.0))
    estimator = StateEstimator(params.estimator, geo, params.period_s)
    controller = SystemController(params, geo.damper_ratio)
    sens = SensorModel(SensorParams().ideal(), geo)
    t = np.arange(300) * 0.01
    for tk in t:  # body heaving at 1.5 Hz, wheels following: zsu = 0, no demand expected
        zdd = -((2 * np.pi * 1.5) ** 2) * 0.02 * np.sin(2 * np.pi * 1.5 * tk)
        s = dict(
            time_s=np.array(tk),
            accel_body_mps2=np.array([0, 0, zdd]),
            angular_velocity_body_radps=np.zeros(3),
            angular_accel_body_radps2=np.zeros(3),
            euler_rad=np.zeros(3),
            wheel_vertical_accel_mps2=np.full(4, zdd),
            damper_stroke_m=np.zeros(4),
            steering_rack_m=np.array(0.0),
        )
        est = estimator.step(sens.step(s))
        cmd = controller.step(est)
    v_true = 2 * np.pi * 1.5 * 0.02 * np.cos(2 * np.pi * 1.5 * t[-1])
    assert np.allclose(est.body_vertical_velocity_mps, v_true, atol=0.03)
    assert np.all(cmd.mr_force_axial_n == 0.0)  # no stroke velocity: nothing deliverable
