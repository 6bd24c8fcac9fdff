"""Validation figures (closed forms) and the synthetic sample: the perturbation is recovered."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.bag.make_samples import perturbed_vehicle, scenario
from baja_sim.bag.validate import channel_metrics, plot_overlays, report_rows, validate_drive

T = np.arange(0.0, 4.0, 0.01)
BUMP = np.where(T > 1.0, np.sin(2 * np.pi * (T - 1.0)) * np.exp(-(T - 1.0)), 0.0)


def test_peak_valley_percent_against_a_common_baseline():
    m = 9.81 + BUMP  # e.g. an accelerometer on 1 g
    s = 9.81 + 1.2 * BUMP
    r = channel_metrics(T, m, s)
    assert r["baseline"] == pytest.approx(9.81)
    assert r["peak_diff_pct"] == pytest.approx(20.0)
    assert r["valley_diff_pct"] == pytest.approx(20.0)
    assert r["correlation"] == pytest.approx(1.0)
    assert r["lag_s"] == pytest.approx(0.0)


def test_rms_nrms_and_correlation():
    s = BUMP + 0.1
    r = channel_metrics(T, BUMP, s)
    assert r["rms_error"] == pytest.approx(0.1)
    assert r["nrms"] == pytest.approx(0.1 / (BUMP.max() - BUMP.min()))
    assert r["correlation"] == pytest.approx(1.0)
    anti = channel_metrics(T, BUMP, -BUMP)
    assert anti["correlation"] == pytest.approx(-1.0)


@pytest.mark.parametrize("shift", [5, -3])
def test_lag_sign_simulation_late_is_positive(shift):
    s = np.roll(BUMP, shift)  # s(t) = m(t - shift dt)
    r = channel_metrics(T, BUMP, s)
    assert r["lag_s"] == pytest.approx(shift * 0.01)


def test_constant_signal_has_no_correlation():
    r = channel_metrics(T, np.ones_like(T), np.ones_like(T))
    assert r["correlation"] is None and r["lag_s"] is None and r["nrms"] is None


def test_ideal_frames_match_the_streaming_sensor_model():
    from baja_sim.bag.make_samples import nominal_vehicle
    from baja_sim.bag.model_channels import ideal_frames
    from baja_sim.closed_loop.plant_info import geometry_from_model
    from baja_sim.maneuvers import bump_test
    from baja_sim.sensors import SensorParams
    from baja_sim.sensors.model import emulate, stack_frames
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model

    p = nominal_vehicle()
    model = build_model(p)
    trace = simulate(bump_test(duration_s=0.6), p, model=model)
    geo = geometry_from_model(model, p)
    sens = SensorParams().ideal()
    ref = stack_frames(emulate(trace, sens, geo))
    fast = ideal_frames(trace, sens, geo)
    for key, value in ref.items():
        np.testing.assert_allclose(fast[key], value, rtol=1e-9, atol=1e-9, err_msg=key)


@pytest.fixture(scope="module")
def nominal_and_truth():
    from .conftest import SAMPLES

    bag = SAMPLES / "synthetic_bump"
    return validate_drive(bag), validate_drive(bag, params=perturbed_vehicle())


def test_sample_inputs_are_taken_from_the_drive(nominal_and_truth):
    nominal, _ = nominal_and_truth
    assert nominal.inputs["speed_from"] == "vbox_speed" and nominal.inputs["road"] == "bump"
    sc = scenario()  # the generator's programs: the measured rack (sign -1 in the map) must come back
    rack = nominal.measured["steering_rack"]
    np.testing.assert_allclose(rack, sc.rack_m(nominal.time_s), atol=5e-4)


def test_validation_recovers_the_rear_damper_perturbation(nominal_and_truth):
    nominal, truth = nominal_and_truth
    n, t = nominal.metrics, truth.metrics
    for c in ("rl", "rr"):  # the rear damper differs: errors grow with the nominal model
        assert n[f"damper_stroke_{c}"]["nrms"] > 1.5 * t[f"damper_stroke_{c}"]["nrms"]
        assert t[f"damper_stroke_{c}"]["correlation"] > 0.98
    for c in ("fl", "fr"):  # front parameters match in both runs: small errors either way
        assert n[f"damper_stroke_{c}"]["nrms"] < 0.04 and t[f"damper_stroke_{c}"]["nrms"] < 0.04
    # with the true parameters only the sensor noise/bias remains on the pitch rate
    assert t["gyro_pitch_rate"]["nrms"] < n["gyro_pitch_rate"]["nrms"]


def test_report_and_plots(nominal_and_truth, tmp_path):
    nominal, _ = nominal_and_truth
    rows = report_rows(nominal.metrics)
    assert rows[0].split()[0] == "channel" and len(rows) == 2 + len(nominal.metrics)
    files = plot_overlays(nominal, tmp_path, groups=("damper_stroke",))
    assert [f.name for f in files] == ["validate_damper_stroke.png"] and files[0].stat().st_size > 10_000
