"""The batched closed loop's one-loop run gives the bits of the per-event composition of
kernel.integrate calls it replaces, and a run that keeps only some trace fields (what the
ride summary reads) gives the same values and the same ride summary as the full trace."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from baja_sim.api import ControlChoice, control_settings, load_vehicle
from baja_sim.evaluation import ride_summary
from baja_sim.maneuvers import ride, slalom
from baja_sim.state import VehicleTrace
from baja_sim.studies import batch_control as B
from baja_sim.studies.sweep import SweepSpec, _evaluate_kernel, kernel_fields
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle.runner import batch_arrays, trace_fields


def _setting(control: str, gain: float, c_fac: float, latency_s: float | None = None):
    vp = load_vehicle(c_fac=c_fac)
    st = dataclasses.replace(control_settings(ControlChoice(control, gain, estimator="truth")), latency_s=latency_s)
    return vp, st, B.BatchControl.from_settings(st, vp.mr_damper.force_limits_n)


def _event_loop_reference(sc, vp, bc, period_s: float, latency_s: float):
    """The closed loop as a chain of kernel.integrate calls between command changes, driven
    from Python (control_kinematics + control_law at each period, commands queued)."""
    m = build_model(vp, plant="ideal")
    a = batch_arrays(sc, [vp], [m])
    sub = int(round(period_s / a.h))
    lat = int(round(latency_s / a.h))
    x, mr, ctl = a.X[0], a.MR[0], bc.row()
    out_t, out_x, out_aux = a.out_t[0], a.out_x[0], a.out_aux[0]
    n = a.n_steps + 1
    pending: list[tuple[int, np.ndarray]] = []
    cmd = np.zeros(4)
    step = written = 0
    while step < n:
        if step % sub == 0:
            aux = np.zeros(K.N_AUX)
            B.control_kinematics(x, m.P, np.empty((3, 3)), aux)
            c = np.zeros(4)
            B.control_law(ctl, aux, m.P, m.damper_v, a.DFC[0], c)
            pending.append((step + lat, c))
        while pending and pending[0][0] <= step:
            cmd = pending.pop(0)[1]
        nxt = min((step // sub + 1) * sub, pending[0][0] if pending else n, n)
        written += K.integrate(
            x,
            mr,
            step * a.h,
            nxt - step,
            a.h,
            a.out_every,
            m.P,
            m.damper_v,
            a.DFC[0],
            m.tyre,
            a.road.z,
            a.road.s0,
            a.road.ds,
            m.bw_levels,
            m.bw_table,
            a.rack,
            a.spin,
            cmd,
            *a.path,
            out_t,
            out_x,
            out_aux,
            written,
        )
        step = nxt
    return VehicleTrace(**trace_fields(out_t[:written], out_x[:written], out_aux[:written]))


@pytest.mark.parametrize(
    "control,gain,c_fac,latency,test",
    [
        ("skyhook", 2500.0, 0.3, None, "ride"),
        ("hybrid", 1500.0, 0.0, 0.025, "ride"),
        ("skyhook", 6000.0, 0.5, None, "slalom"),  # the path-following driver (pure pursuit per step)
    ],
)
def test_one_loop_equals_the_event_chain_of_integrate_calls(control, gain, c_fac, latency, test):
    vp, st, bc = _setting(control, gain, c_fac, latency)
    sc = ride("belgian_block", 25.0, 1.2) if test == "ride" else dataclasses.replace(slalom(), duration_s=2.5)
    period = st.control.period_s
    ref = _event_loop_reference(sc, vp, bc, period, period if latency is None else latency)
    got = B.simulate_controlled_batch(sc, [vp], [bc], control_period_s=period, latency_s=latency)[0]
    assert np.max(np.abs(got.mr_damper_force_n)) > 100.0  # the law did act
    if test == "slalom":
        assert np.max(np.abs(got.steering_rack_m)) > 1e-3  # and the driver steered
    for f in dataclasses.fields(VehicleTrace):
        np.testing.assert_array_equal(getattr(got, f.name), getattr(ref, f.name), err_msg=f.name)


def test_trace_columns_map_the_fields_as_trace_fields_does():
    names = {f.name for f in dataclasses.fields(VehicleTrace)} - {"time_s"}
    assert set(B.TRACE_COLUMNS) == names
    rng = np.random.default_rng(5)
    t = np.arange(7.0)
    X, AUX = rng.normal(size=(1, 7, K.N_STATE)), rng.uniform(size=(1, 7, K.N_AUX))
    full = trace_fields(t, X[0], AUX[0])
    x_cols, aux_cols, where = B._columns(sorted(names))
    part = B._channel_traces(t[None], X[:, :, x_cols], AUX[:, :, aux_cols], where)[0]
    for name in names:
        np.testing.assert_array_equal(getattr(part, name), full[name], err_msg=name)
        assert getattr(part, name).shape == full[name].shape


def test_ride_fields_give_the_full_trace_values_and_summary():
    vp, _st, bc = _setting("skyhook", 2000.0, 0.5)
    vp2, _, bc2 = _setting("skyhook", 0.0, 1.0)
    sc = ride("belgian_block", 25.0, 2.0)
    full = B.simulate_controlled_batch(sc, [vp, vp2], [bc, bc2])
    part = B.simulate_controlled_batch(sc, [vp, vp2], [bc, bc2], fields=B.RIDE_SUMMARY_FIELDS)
    for f, p in zip(full, part):
        np.testing.assert_array_equal(p.time_s, f.time_s)
        for name in B.RIDE_SUMMARY_FIELDS:
            np.testing.assert_array_equal(getattr(p, name), getattr(f, name), err_msg=name)
        assert ride_summary(p) == ride_summary(f)
    assert ride_summary(part[0])["weighted_rms_wb"] != ride_summary(part[1])["weighted_rms_wb"]
    with pytest.raises(AttributeError, match="mr_damper_force_n"):
        _ = part[0].mr_damper_force_n


def test_sweep_records_equal_with_and_without_the_field_selection():
    spec = SweepSpec("ride", "groundhook", (0.0, 3000.0), (0.2,), duration_s=1.5)
    assert kernel_fields(spec, keep=False) == B.RIDE_SUMMARY_FIELDS
    assert kernel_fields(spec, keep=True) is None
    assert kernel_fields(SweepSpec("slalom", "skyhook", (0.0,), (0.2,)), keep=False) is None
    fast = _evaluate_kernel(spec, spec.points(), keep=False)
    with_traces = _evaluate_kernel(spec, spec.points(), keep=True)  # full traces
    for a, b in zip(fast, with_traces):
        b.pop("trace")
        assert a == b


def test_unknown_field_is_refused():
    from baja_control.errors import ConfigError

    with pytest.raises(ConfigError, match="'speed'"):
        B._columns(("speed",))
