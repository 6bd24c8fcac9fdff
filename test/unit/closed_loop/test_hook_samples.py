"""The samples a controller hook receives are the trace's rows, so a run recorded from its
samples (the lockstep graph's ``sim/state``) and the offline trace are one computation.

With the ideal plant the MR force and every acceleration jump when a new command acts; the
sample of a control instant must show the command acting from that instant, as the
trace's row does, with the slip relaxation states on or off.
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from baja_control.control.params import LawParams, SystemControllerParams
from baja_control.damper import seed_polynomial_model
from baja_sim.closed_loop import ClosedLoopSettings
from baja_sim.closed_loop.loop import ClosedLoopController
from baja_sim.evaluation import ride_summary
from baja_sim.maneuvers import ride
from baja_sim.state import VehicleTrace
from baja_sim.vehicle import simulate
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams

H = 1.0e-3  # the default integration step [s]
CONTROL_PERIOD_S = 0.01  # SystemControllerParams' default period [s]
SUBSTEPS = int(round(CONTROL_PERIOD_S / H))


def _vehicle(relaxation: bool) -> VehicleParams:
    vp = VehicleParams()
    assert vp.integration.step_s == H
    vp = vp.replace(tyre=vp.tyre.replace(relaxation=relaxation))
    return vp.replace(passive_damper=vp.passive_damper.replace(c_fac=0.0))


class _Recorder:
    """Passes every call on to ``inner`` and keeps the samples it was handed."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.period_s = inner.period_s
        self.latency_s = inner.latency_s
        self.samples: list[dict[str, np.ndarray]] = []

    def reset(self) -> None:
        self.inner.reset()
        self.samples = []

    def step(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        self.samples.append({k: np.array(v, copy=True) for k, v in sample.items()})
        return self.inner.step(sample)


def _trace_of(samples: list[dict[str, np.ndarray]]) -> VehicleTrace:
    return VehicleTrace(**{f.name: np.stack([s[f.name] for s in samples]) for f in fields(VehicleTrace)})


@pytest.fixture(scope="module", params=[True, False], ids=["relaxation", "steady_slip"])
def closed_loop_run(request):
    """The offline loop (emulated sensors, skyhook, ideal plant) with a recorder on its hook."""
    vp = _vehicle(request.param)
    assert vp.tyre.relaxation is request.param
    model = build_model(vp, plant="ideal")
    settings = ClosedLoopSettings(
        control=SystemControllerParams(law=LawParams(law="skyhook", gain_nspm=1200.0)),
        damper_mode="ideal",
        estimator="sensors",
    )
    ctl = _Recorder(ClosedLoopController(settings, model, vp, seed_polynomial_model()))
    trace = simulate(ride(duration_s=2.5, output_rate_hz=1.0 / H), vp, controller=ctl, plant="ideal", model=model)
    return trace, _trace_of(ctl.samples)


def test_every_sample_is_the_trace_row_of_its_step(closed_loop_run) -> None:
    trace, seen = closed_loop_run
    assert len(seen) == len(trace)
    # the commands change (else the test could not see a stale one)
    assert np.ptp(trace.mr_damper_force_n) > 100.0
    for f in fields(VehicleTrace):
        np.testing.assert_allclose(
            getattr(seen, f.name).astype(float),
            getattr(trace, f.name).astype(float),
            rtol=1e-9,
            atol=1e-9,
            err_msg=f.name,
        )


def test_the_control_instants_ride_summary_is_the_offline_one(closed_loop_run) -> None:
    """What the lockstep graph records (one sample per control instant) and the offline
    trace at those instants: the same ride figures to round-off."""
    trace, seen = closed_loop_run
    at = lambda tr: VehicleTrace(**{f.name: getattr(tr, f.name)[::SUBSTEPS] for f in fields(VehicleTrace)})  # noqa: E731
    graph, offline = ride_summary(at(seen)), ride_summary(at(trace))
    assert graph["weighted_rms_wb"] == pytest.approx(offline["weighted_rms_wb"], rel=1e-9)
    assert graph["wheel_rms"] == pytest.approx(offline["wheel_rms"], rel=1e-9)


class _Program:
    """A hook commanding a force program, sampled every control period."""

    def __init__(self, latency_s: float) -> None:
        self.period_s = CONTROL_PERIOD_S
        self.latency_s = latency_s
        self.commands: list[np.ndarray] = []
        self.samples: list[dict[str, np.ndarray]] = []

    def step(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        self.samples.append(sample)
        t = float(sample["time_s"])
        c = 400.0 * np.sin(2.0 * np.pi * 3.0 * t + np.arange(4)) + 50.0 * len(self.commands)
        self.commands.append(c)
        return c


@pytest.mark.parametrize("latency_steps", [1, 10, 13])
def test_the_sample_shows_the_command_acting_from_its_instant(latency_steps: int) -> None:
    """Ideal plant: the MR force in the sample of step k is the command in force over step k."""
    vp = _vehicle(True)
    hook = _Program(latency_steps * H)
    trace = simulate(ride(duration_s=0.3, output_rate_hz=1.0 / H), vp, controller=hook, plant="ideal")
    for j, sample in enumerate(hook.samples):
        k = j * SUBSTEPS
        # the newest command whose due step (its sample's step + latency) is <= k
        due = [i for i in range(len(hook.commands)) if i * SUBSTEPS + latency_steps <= k]
        expected = hook.commands[due[-1]] if due else np.zeros(4)
        np.testing.assert_array_equal(sample["mr_damper_force_n"], expected)
        np.testing.assert_allclose(sample["accel_body_mps2"], trace.accel_body_mps2[k], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            sample["wheel_vertical_accel_mps2"], trace.wheel_vertical_accel_mps2[k], rtol=1e-12, atol=1e-12
        )


def test_a_zero_latency_command_acts_after_the_sample_it_came_from() -> None:
    """Latency 0: the command computed from a sample cannot be in that sample; the trace's
    row of the same step has it."""
    vp = _vehicle(True)
    hook = _Program(0.0)
    trace = simulate(ride(duration_s=0.1, output_rate_hz=1.0 / H), vp, controller=hook, plant="ideal")
    for j, sample in enumerate(hook.samples):
        k = j * SUBSTEPS
        before = hook.commands[j - 1] if j else np.zeros(4)
        np.testing.assert_array_equal(sample["mr_damper_force_n"], before)
        np.testing.assert_array_equal(trace.mr_damper_force_n[k], hook.commands[j])
