"""The batched closed-loop kernel reproduces the Python closed loop (truth estimator, ideal plant)."""

from dataclasses import replace

import numpy as np
import pytest

from baja_sim.api import ControlChoice, control_settings, load_vehicle
from baja_sim.closed_loop import run_closed_loop
from baja_sim.maneuvers import ride, single_lane_change
from baja_sim.studies.batch_control import BatchControl, simulate_controlled_batch


def _choice(control, gain, bias, estimator="truth"):
    return ControlChoice(control, gain, bias, damper="ideal", estimator=estimator)


FIELDS = ("accel_body_mps2", "mr_damper_force_n", "wheel_travel_m", "euler_rad", "tyre_vertical_force_n")


def _compare(a, b):
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        assert x.shape == y.shape
        scale = max(1.0, float(np.max(np.abs(x))))
        assert np.max(np.abs(x - y)) <= 1e-7 * scale, f


@pytest.mark.parametrize("control,gain,bias,c_fac,latency", [
    ("hybrid", 2500.0, 0.6, 0.3, None),
    ("skyhook", 1200.0, None, 0.0, 0.0),
    ("groundhook", 3000.0, None, 1.0, 0.02),
])
def test_ride_matches_python_closed_loop(control, gain, bias, c_fac, latency):
    vp = load_vehicle(c_fac=c_fac)
    settings = replace(control_settings(_choice(control, gain, bias)), latency_s=latency)
    sc = ride("belgian_block", 25.0, 1.5)
    ref = run_closed_loop(sc, vp, settings).trace
    got = simulate_controlled_batch(sc, [vp], [BatchControl.from_settings(settings)],
                                    control_period_s=settings.control.period_s, latency_s=latency)[0]
    assert np.max(np.abs(ref.mr_damper_force_n)) > 100.0  # the controller did act
    _compare(ref, got)


def test_handling_eq60_matches_and_batch_is_independent():
    vp = load_vehicle(c_fac=0.5)
    settings = control_settings(_choice("skyhook", 8000.0, None), handling=True)
    assert settings.control.law.use_damper_velocity
    sc = single_lane_change(duration_s=2.5)
    ref = run_closed_loop(sc, vp, settings).trace
    vp2 = load_vehicle(c_fac=1.0)
    other = BatchControl("passive", 0.0)
    got = simulate_controlled_batch(sc, [vp2, vp], [other, BatchControl.from_settings(settings)])
    _compare(ref, got[1])
    assert np.all(got[0].mr_damper_force_n == 0.0)


def test_rejects_sensor_estimator():
    from baja_control.errors import ConfigError

    with pytest.raises(ConfigError):
        BatchControl.from_settings(control_settings(_choice("skyhook", 1.0, None, estimator="sensors")))
