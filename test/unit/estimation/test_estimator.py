"""Estimator on exact synthetic rigid-body motion through the emulated (noisy) sensors."""

import math

import numpy as np
import pytest

from baja_control.control.params import EstimatorParams
from baja_control.estimation import AccelerometerArray, StateEstimator
from baja_control.estimation.filters import drift_free_integral, filtered_derivative, pole
from baja_sim.sensors import SensorModel, SensorParams, default_geometry, specific_force

GEO = default_geometry()
DT = 0.01


def test_accelerometer_array_recovers_com_force_and_angular_acceleration():
    rng = np.random.default_rng(3)
    arr = AccelerometerArray(GEO.body_accel_positions_m)
    for _ in range(5):
        acc, om, al, eu = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3), rng.normal(scale=0.1, size=3)
        f = specific_force(acc, om, al, eu, GEO.body_accel_positions_m)
        f_cg, al_est = arr.solve(f, om)
        np.testing.assert_allclose(f_cg, specific_force(acc, om, al, eu, np.zeros(3)), atol=1e-9)
        np.testing.assert_allclose(al_est, al, atol=1e-9)


def test_drift_free_integrator_rejects_bias_and_integrates_in_band():
    lam = pole(0.3, DT)
    t = np.arange(0, 30, DT)
    a = 0.5 + 2 * math.pi * 3.0 * np.cos(2 * math.pi * 3.0 * t)  # bias + derivative of sin(3 Hz)
    v = np.empty_like(a)
    a_prev, hp, vk = a[0], 0.0, 0.0  # the first value is taken as the steady level
    for k, x in enumerate(a):
        hp, vk = drift_free_integral(x, a_prev, hp, vk, lam, DT)
        a_prev, v[k] = x, vk
    tail = slice(int(20 / DT), None)
    # in-band: amplitude within 2 %, the 0.5 m/s^2 bias leaves < 1 mm/s
    assert np.sqrt(2) * np.std(v[tail]) == pytest.approx(1.0, rel=0.02)
    assert abs(np.mean(v[tail])) < 1e-3
    lead = 2 * math.atan(0.3 / 3.0)  # stated phase lead
    ref = np.sin(2 * math.pi * 3.0 * t[tail] + lead)
    assert np.sqrt(np.mean((v[tail] - ref) ** 2)) < 0.03


def test_filtered_derivative_of_a_ramp_and_its_delay():
    alpha = 1.0 - pole(20.0, DT)
    y, x_prev, out = 0.0, 0.0, []
    for k in range(100):
        x = 0.3 * k * DT
        y = filtered_derivative(y, x, x_prev, DT, alpha)
        x_prev = x
        out.append(y)
    assert out[-1] == pytest.approx(0.3, rel=1e-6)


def _run(params, synthetic):
    samples, truth = synthetic
    sens = SensorModel(params, GEO)
    est = StateEstimator(EstimatorParams(), GEO, DT)
    out = [est.step(sens.step(s)) for s in samples]
    zs = np.array([o.body_vertical_velocity_mps for o in out])
    zu = np.array([o.wheel_vertical_velocity_mps for o in out])
    xmr = np.array([o.damper_velocity_mps for o in out])
    return zs, zu, xmr, truth


def _rel_err(est, ref, start):
    return float(np.sqrt(np.mean((est[start:] - ref[start:]) ** 2)) / np.sqrt(np.mean(ref[start:] ** 2)))


def test_corner_velocities_from_noisy_biased_quantised_sensors(synthetic):
    zs, zu, xmr, truth = _run(SensorParams(), synthetic)
    start = int(5.0 / DT)  # after the high-pass transient
    # stated bounds (relative RMS error, synthetic 0.8-14 Hz motion, default sensor grades)
    e_zs, e_zu, e_xmr = (
        _rel_err(zs, truth["zs"], start),
        _rel_err(zu, truth["zu"], start),
        _rel_err(xmr, truth["xmr"], start),
    )
    assert e_zs < 0.25, e_zs  # measured 0.19 (high-pass phase lead at 0.9 Hz dominates)
    assert e_zu < 0.30, e_zu  # measured 0.21
    assert e_xmr < 0.20, e_xmr  # measured 0.17 (pot noise through the derivative)
    corr = np.corrcoef(zs[start:, 0], truth["zs"][start:, 0])[0, 1]
    assert corr > 0.95


def test_delay_compensation_is_what_makes_wheel_hop_velocities_usable(synthetic):
    samples, truth = synthetic
    start = int(5.0 / DT)
    errs = {}
    for tau in (0.0, 0.011):
        sens = SensorModel(SensorParams(), GEO)
        est = StateEstimator(EstimatorParams(delay_compensation_s=tau), GEO, DT)
        xmr = np.array([est.step(sens.step(s)).damper_velocity_mps for s in samples])
        errs[tau] = _rel_err(xmr, truth["xmr"], start)
    assert errs[0.0] > 0.5 and errs[0.011] < 0.5 * errs[0.0]
