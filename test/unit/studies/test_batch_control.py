"""The batched closed-loop kernel reproduces the Python closed loop (truth estimator, ideal plant)."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.names import FIXED_LAWS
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


@pytest.mark.parametrize(
    "control,gain,bias,c_fac,latency",
    [
        ("hybrid", 2500.0, 0.6, 0.3, None),
        ("skyhook", 1200.0, None, 0.0, 0.0),
        ("groundhook", 3000.0, None, 1.0, 0.02),
        ("groundhook_2state", None, None, 0.5, None),
    ],
)
def test_ride_matches_python_closed_loop(control, gain, bias, c_fac, latency):
    vp = load_vehicle(c_fac=c_fac)
    settings = replace(control_settings(_choice(control, gain, bias)), latency_s=latency)
    sc = ride("belgian_block", 25.0, 1.5)
    ref = run_closed_loop(sc, vp, settings).trace
    got = simulate_controlled_batch(
        sc, [vp], [BatchControl.from_settings(settings)], control_period_s=settings.control.period_s, latency_s=latency
    )[0]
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


_v4 = st.lists(st.floats(-3.0, 3.0, allow_nan=False), min_size=4, max_size=4)


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(FIXED_LAWS), _v4, _v4, _v4, st.floats(0.0, 1.0), st.booleans(), st.booleans(), st.booleans())
def test_batch_control_law_equals_the_system_controller(law, zs, zu, xmr, c_fac, use_dv, subtract, dissipative):
    """The kernel's per-period command equals the car-side SystemController's (with the
    vehicle's PassiveDamperModel) on the same true states, clipped to the ideal limits."""
    from baja_control.control.params import LawParams, MrShareParams, SystemControllerParams
    from baja_control.control.system import SystemController
    from baja_control.estimation import StateEstimate
    from baja_control.vehicle import PassiveDamperModel, control_geometry
    from baja_sim.closed_loop import ClosedLoopSettings
    from baja_sim.studies import batch_control as B
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import PassiveDamperParams, VehicleParams

    vp = VehicleParams(passive_damper=PassiveDamperParams(c_fac=c_fac))
    m = build_model(vp, plant="ideal")
    ctl = SystemControllerParams(
        law=LawParams(
            law=law,
            gain_nspm=2000.0,
            bias=0.4,
            use_damper_velocity=use_dv,
            on_damping_nspm=2500.0,
            off_damping_nspm=300.0,
        ),
        share=MrShareParams(subtract_passive=subtract, dissipative_only=dissipative),
    )
    zs, zu, xmr = (np.array(v) for v in (zs, zu, xmr))
    limits = tuple(vp.mr_damper.force_limits_n)
    cmd = SystemController(ctl, control_geometry(vp).damper_ratio, PassiveDamperModel(vp)).step(
        StateEstimate(0.0, zs, zu, zs - zu, xmr, np.zeros(4), 0.0, 0.0, 0.0)
    )
    aux = np.zeros(K.N_AUX)
    aux[K.A_BODYVZ : K.A_BODYVZ + 4], aux[K.A_WVEL : K.A_WVEL + 4], aux[K.A_SVEL : K.A_SVEL + 4] = zs, zu, xmr
    row = BatchControl.from_settings(
        ClosedLoopSettings(control=ctl, estimator="truth", damper_mode="ideal"), limits
    ).row()
    out = np.zeros(4)
    B.control_law(row, aux, m.P, m.damper_v, m.damper_f, out)
    np.testing.assert_allclose(out, np.clip(cmd.mr_force_axial_n, *limits), rtol=1e-12, atol=1e-9)
