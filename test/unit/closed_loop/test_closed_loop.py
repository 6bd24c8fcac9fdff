"""Offline closed loop on the measured Belgian block (short runs): the seed's Ch. 5.2 findings
and the estimator against the simulator's truth."""

import numpy as np
import pytest

from baja_control.control.params import LawParams, SystemControllerParams
from baja_sim.closed_loop import ClosedLoopSettings, run_closed_loop, run_passive
from baja_sim.maneuvers import ride
from baja_sim.metrics import weighted_rms
from baja_sim.vehicle_params import VehicleParams

FS = 1000.0
SKIP_S = 1.0  # settle after the start


@pytest.fixture(scope="module")
def scenario():
    return ride(duration_s=6.0, output_rate_hz=FS)


def _vp(c_fac):
    vp = VehicleParams()
    return vp.replace(passive_damper=vp.passive_damper.replace(c_fac=c_fac))


def _body_wrms(trace):
    k = int(SKIP_S * FS)
    return float(weighted_rms(trace.accel_body_mps2[k:, 2], "Wb", fs_hz=FS))


def _wheel_rms(trace):
    k = int(SKIP_S * FS)
    return np.sqrt(np.mean(trace.wheel_vertical_accel_mps2[k:] ** 2, axis=0))


def _settings(law, gain, **kw):
    control = SystemControllerParams(law=LawParams(law=law, gain_nspm=gain), **kw.pop("control", {}))
    return ClosedLoopSettings(control=control, **kw)


@pytest.fixture(scope="module")
def baseline(scenario):
    return run_passive(scenario, _vp(1.0))


@pytest.fixture(scope="module")
def skyhook_ideal(scenario):
    return run_closed_loop(scenario, _vp(0.0), _settings("skyhook", 1200.0, damper_mode="ideal", estimator="truth"))


def test_skyhook_at_cfac0_beats_the_passive_baseline(baseline, skyhook_ideal):
    # seed Ch. 5.2.2.1: G = 1200 N s/m, c_fac = 0 -> 0.8827 m/s^2 vs baseline 2.047 m/s^2
    assert _body_wrms(skyhook_ideal.trace) < 0.8 * _body_wrms(baseline)


def test_skyhook_from_sensors_also_beats_the_baseline(scenario, baseline):
    res = run_closed_loop(scenario, _vp(0.0), _settings("skyhook", 1200.0, damper_mode="ideal", estimator="sensors"))
    assert _body_wrms(res.trace) < 0.8 * _body_wrms(baseline)
    assert res.mean_current_a.shape == (4,) and np.all(res.mean_current_a >= 0.0)
    assert np.all((res.saturation_pct >= 0.0) & (res.saturation_pct <= 100.0))


def test_model_damping_is_worse_than_ideal_for_the_same_setting(scenario, skyhook_ideal):
    # seed Ch. 5.2.3: 0.8827 (ideal forces) -> 1.02 m/s^2 with the damper models
    model = run_closed_loop(scenario, _vp(0.0), _settings("skyhook", 1200.0, damper_mode="model", estimator="truth"))
    assert _body_wrms(model.trace) > _body_wrms(skyhook_ideal.trace)
    assert np.all(model.mean_current_a > 0.0)


def test_groundhook_lowers_the_wheel_accelerations(scenario):
    # seed Ch. 5.2.2.2 (ideal forces, true states). Fast loop, no latency: the seed's
    # co-simulation assumption; at 100 Hz with one sample of latency the wheel-hop
    # (10-15 Hz) phase lag removes most of the effect (see the closing note of issue 5).
    passive = run_passive(scenario, _vp(0.0))
    fast = dict(control={"period_s": 0.002}, latency_s=0.0, damper_mode="ideal", estimator="truth")
    gh = run_closed_loop(scenario, _vp(0.0), _settings("groundhook", 2000.0, **fast))
    assert np.all(_wheel_rms(gh.trace) < _wheel_rms(passive))
    # and groundhook does not improve ride (seed: it deteriorates it)
    assert _body_wrms(gh.trace) > _body_wrms(passive)


def test_estimator_error_on_the_belgian_block_within_stated_bounds(skyhook_ideal, scenario):
    res = run_closed_loop(scenario, _vp(1.0), _settings("passive", 0.0, damper_mode="ideal", estimator="sensors"))
    log = res.log
    k = int(2.0 / 0.01)  # after the 0.2 Hz high-pass transient

    def rel(est, true):
        return np.sqrt(np.mean((est[k:] - true[k:]) ** 2, axis=0)) / np.sqrt(np.mean(true[k:] ** 2, axis=0))

    # stated bounds (relative RMS error per corner, 100 Hz, default sensor grades);
    # measured about 0.17-0.21 / 0.42-0.50 / 0.36-0.47: the truth has content above the
    # seed's 20 Hz acquisition low-pass that no 100 Hz estimator sees.
    assert np.all(rel(log.est_body_velocity_mps, log.true_body_velocity_mps) < 0.30)
    assert np.all(rel(log.est_wheel_velocity_mps, log.true_wheel_velocity_mps) < 0.65)
    assert np.all(rel(log.est_damper_velocity_mps, log.true_damper_velocity_mps) < 0.60)
    # the skyhook condition's sign agrees with the truth most of the time
    agree = np.sign(log.est_body_velocity_mps * log.est_damper_velocity_mps) == np.sign(
        log.true_body_velocity_mps * log.true_damper_velocity_mps
    )
    assert np.mean(agree[k:]) > 0.75


def test_decision_mode_stays_in_ride_on_straight_paving(scenario):
    res = run_closed_loop(scenario, _vp(0.075), _settings("decision", 0.0, damper_mode="ideal", estimator="sensors"))
    assert res.mode_switches == 0 and not res.log.handling.any()


def test_decision_mode_enters_handling_in_the_lane_change():
    from baja_sim.maneuvers import single_lane_change

    res = run_closed_loop(
        single_lane_change(duration_s=5.0, output_rate_hz=100.0),
        _vp(0.075),
        _settings("decision", 0.0, damper_mode="ideal", estimator="sensors"),
    )
    assert res.mode_switches >= 1 and res.log.handling.any()
    t_first = res.log.time_s[np.argmax(res.log.handling)]
    assert 1.0 < t_first < 2.5  # the rack sine starts at 1 s


def test_command_acts_one_control_period_later_and_is_held():
    res = run_closed_loop(
        ride(duration_s=1.0, output_rate_hz=FS),
        _vp(0.0),
        _settings("skyhook", 1200.0, damper_mode="ideal", estimator="truth"),
    )
    lo, hi = _vp(0.0).mr_damper.force_limits_n
    demand = np.clip(res.log.mr_force_demand_n, lo, hi)
    t = res.trace.time_s
    f = res.trace.mr_damper_force_n
    assert np.any(demand != 0.0)
    for j in range(5, len(res.log.time_s) - 2):
        t0 = res.log.time_s[j] + 0.01  # computed at t_j, applied on [t_j + 10 ms, t_j + 20 ms)
        sel = (t >= t0 + 1e-6) & (t < t0 + 0.01 - 1e-6)
        np.testing.assert_allclose(f[sel], np.broadcast_to(demand[j], f[sel].shape), atol=1e-9)
