"""Offline closed loop (no ROS): simulator + sensor emulation + estimator + system
controller + damper controller in one process.

The hook is called at every integration step (1 kHz) so the sensor
emulation's 20 Hz low-pass acts before sampling, as the analog anti-alias
filter does on the car; the control chain runs every control period (100 Hz,
``SystemControllerParams.period_s``) and its command takes effect
``latency_s`` later (default one control period), held in between. Damper
modes, as the seed's Ch. 5.2.3:

- ``ideal``: the plant receives the MR axial force demand and delivers it
  exactly (the seed's "ideal forces"); the damper controller still runs so the
  currents the real damper would need are reported;
- ``model``: the plant's MR damper is the current-interpolated Bouc-Wen with a
  current lag (baja_sim.vehicle plant 'bouc_wen'), the controller inverts the
  polynomial of Table 3-14 (eq. 21): the inverse-model error shows.

The same step-wise cores (StateEstimator, SystemController, DamperController)
run inside the ROS nodes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from baja_control.control.params import SystemControllerParams
from baja_control.damper_controller import DamperControllerParams, DamperDemand, InverseModel
from baja_control.errors import ConfigError
from baja_control.estimation.estimator import TruthEstimator
from baja_control.graph.chain import build_chain
from baja_control.names import DAMPER_MODES, ESTIMATORS, PLANT_OF_DAMPER, DamperMode, DecisionMode, Estimator
from baja_sim.closed_loop.plant_info import geometry_from_model
from baja_sim.sensors import SensorModel, SensorParams
from baja_sim.state import VehicleTrace
from baja_sim.vehicle_params import VehicleParams


@dataclass(frozen=True)
class ClosedLoopSettings:
    """Which parts run, and their parameters."""

    control: SystemControllerParams = field(default_factory=SystemControllerParams)
    damper: DamperControllerParams = field(default_factory=DamperControllerParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    damper_mode: str = DamperMode.IDEAL.value
    estimator: str = Estimator.SENSORS.value
    latency_s: float | None = None  # None: one control period

    def __post_init__(self) -> None:
        if self.damper_mode not in DAMPER_MODES:
            raise ConfigError(f"closed loop: damper_mode = {self.damper_mode!r}; expected one of {list(DAMPER_MODES)}")
        if self.estimator not in ESTIMATORS:
            raise ConfigError(f"closed loop: estimator = {self.estimator!r}; expected one of {list(ESTIMATORS)}")
        if self.latency_s is not None and not (self.latency_s >= 0.0):
            raise ConfigError(f"closed loop: latency_s = {self.latency_s!r}; expected >= 0 s")


@dataclass(frozen=True)
class ControlLog:
    """Per control period (leading axis = periods)."""

    time_s: np.ndarray
    current_a: np.ndarray  # (n, 4)
    mr_force_demand_n: np.ndarray  # (n, 4) axial
    demand_vertical_n: np.ndarray  # (n, 4)
    saturated: np.ndarray  # (n, 4) bool
    handling: np.ndarray  # (n,) bool
    est_body_velocity_mps: np.ndarray  # (n, 4)
    est_wheel_velocity_mps: np.ndarray
    est_damper_velocity_mps: np.ndarray
    true_body_velocity_mps: np.ndarray
    true_wheel_velocity_mps: np.ndarray
    true_damper_velocity_mps: np.ndarray


@dataclass(frozen=True)
class ClosedLoopResult:
    trace: VehicleTrace
    log: ControlLog
    mean_current_a: np.ndarray  # (4,)
    saturation_pct: np.ndarray  # (4,)
    mode_switches: int
    watchdog_events: int


class ClosedLoopController:
    """The simulator's controller hook running the whole control chain.

    ``period_s`` is the simulator's step (every state sample feeds the sensors); the
    control period and its latency are handled here. To the simulator the hook declares
    one step of latency (none if the configured latency is 0): each call returns the
    command for the next step, so the simulator knows the command of a step before it
    samples it and every sample is the trace's row (accelerations and MR forces under
    the command that acts from that instant).
    """

    def __init__(
        self, settings: ClosedLoopSettings, model, vehicle_params: VehicleParams, inverse_model: InverseModel
    ) -> None:
        self.settings = settings
        h = vehicle_params.integration.step_s
        ctl_period = settings.control.period_s
        self.substeps = int(round(ctl_period / h))
        if self.substeps < 1 or abs(self.substeps * h - ctl_period) > 1e-9:
            raise ConfigError(
                f"closed loop: control period {ctl_period} s is not a multiple of the integration step {h} s"
            )
        self.period_s = h
        latency = ctl_period if settings.latency_s is None else settings.latency_s
        self.latency_steps = int(round(latency / h))
        self._ahead = 1 if self.latency_steps >= 1 else 0  # steps between a call and its command acting
        self.latency_s = self._ahead * h
        # The sensors see the plant's true geometry; the controllers the car-side description.
        sens = settings.sensors.replace(sample_rate_hz=1.0 / ctl_period)
        self.sensors = SensorModel(sens, geometry_from_model(model, vehicle_params), input_rate_hz=1.0 / h)
        self.chain = build_chain(vehicle_params, settings.control, settings.damper, settings.estimator, inverse_model)
        self.geometry = self.chain.geometry
        self.estimator, self.system, self.damper = self.chain.estimator, self.chain.system, self.chain.damper
        self.passive = self.chain.passive
        self.force_limits_n = tuple(vehicle_params.mr_damper.force_limits_n)
        self.reset()

    def reset(self) -> None:
        self.sensors.reset()
        self.estimator.reset()
        self.system.reset()
        self.damper.reset()
        self._rows: list[tuple] = []
        self._calls = 0
        self._pending: list[tuple[int, np.ndarray]] = []
        self._output = np.zeros(4)

    def step(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        k = self._calls
        self._calls += 1
        frame = self.sensors.step(sample) if self.settings.estimator == Estimator.SENSORS else None
        if k % self.substeps == 0:
            self._pending.append((k + self.latency_steps, self._control(sample, frame)))
        while self._pending and self._pending[0][0] <= k + self._ahead:
            self._output = self._pending.pop(0)[1]
        return self._output  # the command of step k + self._ahead

    def _control(self, sample: dict[str, np.ndarray], frame) -> np.ndarray:
        if frame is not None:
            est = self.estimator.step(frame)
        else:  # no sensor model: build_chain gave the truth estimator
            assert isinstance(self.estimator, TruthEstimator)
            est = self.estimator.step(sample)
        cmd = self.system.step(est)
        t = float(np.asarray(sample["time_s"]))
        dcmd = self.damper.step(
            DamperDemand(t, t, cmd.mr_force_axial_n, est.damper_velocity_mps, est.damper_accel_mps2)
        )
        self._rows.append(
            (
                t,
                dcmd.current_a,
                cmd.mr_force_axial_n,
                cmd.demand_vertical_n,
                dcmd.saturated,
                cmd.mode == DecisionMode.HANDLING,
                est.body_vertical_velocity_mps,
                est.wheel_vertical_velocity_mps,
                est.damper_velocity_mps,
                np.asarray(sample["body_vertical_velocity_corner_mps"]).copy(),
                np.asarray(sample["wheel_vertical_velocity_mps"]).copy(),
                np.asarray(sample["damper_velocity_mps"]).copy(),
            )
        )
        if self.settings.damper_mode == DamperMode.IDEAL:
            lo, hi = self.force_limits_n
            return np.clip(cmd.mr_force_axial_n, lo, hi)
        return dcmd.current_a

    def log(self) -> ControlLog:
        cols = list(zip(*self._rows)) if self._rows else [()] * 12
        return ControlLog(*[np.asarray(c) for c in cols])


def run_closed_loop(
    scenario, vehicle_params: VehicleParams, settings: ClosedLoopSettings, inverse_model: InverseModel | None = None
) -> ClosedLoopResult:
    """Simulate ``scenario`` with the control chain in the loop."""
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model

    if inverse_model is None:
        from baja_control.damper import seed_polynomial_model

        inverse_model = seed_polynomial_model()
    plant = PLANT_OF_DAMPER[settings.damper_mode]
    model = build_model(vehicle_params, plant=plant)
    ctl = ClosedLoopController(settings, model, vehicle_params, inverse_model)
    trace = simulate(scenario, vehicle_params, controller=ctl, plant=plant, model=model)
    return ClosedLoopResult(
        trace=trace,
        log=ctl.log(),
        mean_current_a=ctl.damper.mean_current_a.copy(),
        saturation_pct=ctl.damper.saturation_pct.copy(),
        mode_switches=ctl.system.mode_switches,
        watchdog_events=ctl.damper.watchdog.counters.events,
    )


def run_passive(scenario, vehicle_params: VehicleParams, damper_mode: str = DamperMode.IDEAL.value) -> VehicleTrace:
    """No controller: the ideal plant has no MR force; the model plant runs at 0 A."""
    from baja_sim.vehicle import simulate

    return simulate(scenario, vehicle_params, controller=None, plant=PLANT_OF_DAMPER[damper_mode])
