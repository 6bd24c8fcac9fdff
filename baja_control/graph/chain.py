"""The control chain: estimator -> system controller -> damper controller, built from the
car-side description of the vehicle (no plant model).

One builder serves the car-side nodes (system controller, damper controller, the composed
control stack) and the desk's offline closed loop (:mod:`baja_sim.closed_loop`), so a graph
run, a bag replay and ``baja ride --control ...`` compute with the same objects in the same
order. What the chain needs of the vehicle — installation ratios, CoM and wheel positions,
sensor mounts, the passive curve with its c_fac (seed eq. 59), the MR damper's ratings —
comes from :class:`baja_control.vehicle.VehicleDescription` (config/vehicle.yaml).
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.control.params import SystemControllerParams
from baja_control.control.system import SystemCommand, SystemController
from baja_control.damper_controller import DamperController, DamperControllerParams
from baja_control.damper_controller.controller import DamperCommand, InverseModel
from baja_control.errors import ConfigError
from baja_control.estimation import StateEstimate, StateEstimator, TruthEstimator
from baja_control.names import ESTIMATORS, Estimator
from baja_control.vehicle import (
    ControlGeometry,
    PassiveDamperModel,
    VehicleDescription,
    control_geometry,
)


@dataclass
class ControlChain:
    """The three cores of one car, stepped once per control period (in this order)."""

    geometry: ControlGeometry
    estimator: StateEstimator | TruthEstimator
    system: SystemController
    damper: DamperController
    passive: PassiveDamperModel

    def reset(self) -> None:
        self.estimator.reset()
        self.system.reset()
        self.damper.reset()

    def warm_up(self) -> WarmUp:
        """Run every core once on a car at rest, then reset: numba kernels are compiled (or
        loaded from their cache) now, not in the first control cycle, where a 1-3 s load
        would overflow a sensor queue. The cores' state after this equals a fresh chain's.
        Returns what the cores produced, so a node can build and serialise its first
        messages from them without stepping the cores again."""
        import numpy as np

        from baja_control.damper_controller import DamperDemand
        from baja_control.sensing import SensorFrame

        g = 9.80665
        frame = SensorFrame(
            time_s=0.0,
            body_accel_mps2=np.tile([0.0, 0.0, g], (3, 1)),
            wheel_accel_mps2=np.full(4, g),
            damper_pot_m=np.zeros(4),
            rack_pot_m=0.0,
            gyro_radps=np.zeros(3),
            imu_euler_rad=np.zeros(3),
            imu_rate_radps=np.zeros(3),
            imu_accel_mps2=np.array([0.0, 0.0, g]),
        )
        est = cmd = None
        if isinstance(self.estimator, StateEstimator):
            for _ in range(3):
                est = self.estimator.step(frame)
            cmd = self.system.step(est)
            force = cmd.mr_force_axial_n + 100.0
        else:  # no frame to estimate from: the controller's kernel is loaded on a car at rest
            z = np.zeros(4)
            self.system.step(StateEstimate(0.0, z, z, z, z, z, 0.0, 0.0, 0.0))
            force = np.full(4, 100.0)
        damper_cmd = self.damper.step(DamperDemand(0.0, 0.0, force, np.full(4, 0.1), np.zeros(4)))
        self.damper.budget.limits()  # the coil figures of the damper controller's status: a kernel of their own
        self.reset()
        return WarmUp(estimate=est, command=cmd, damper_command=damper_cmd)


@dataclass(frozen=True)
class WarmUp:
    """What :meth:`ControlChain.warm_up` computed on the car at rest (``estimate`` and
    ``command`` are None with the truth estimator, which needs the simulator's state)."""

    estimate: StateEstimate | None
    command: SystemCommand | None
    damper_command: DamperCommand


def build_chain(
    vehicle: VehicleDescription,
    control: SystemControllerParams | None = None,
    damper: DamperControllerParams | None = None,
    estimator: str = Estimator.SENSORS.value,
    inverse_model: InverseModel | None = None,
) -> ControlChain:
    """The control chain for ``vehicle``.

    The damper controller runs at the system controller's period when ``control`` is
    given (one control period for the chain), else at its own ``period_s``.

    ``estimator``: 'sensors' (Table 4-2 channels) or 'truth' (the simulator's state).
    ``inverse_model``: default the seed's Table 3-14 polynomial (eq. 21).
    """
    if estimator not in ESTIMATORS:
        raise ConfigError(f"control chain: estimator = {estimator!r}; expected one of {list(ESTIMATORS)}")
    damper = damper or DamperControllerParams()
    if control is not None:
        damper = damper.replace(period_s=control.period_s)
    control = control or SystemControllerParams()
    if inverse_model is None:
        from baja_control.damper import seed_polynomial_model

        inverse_model = seed_polynomial_model()
    geo = control_geometry(vehicle)
    period = control.period_s
    est = StateEstimator(control.estimator, geo, period) if estimator == Estimator.SENSORS else TruthEstimator(period)
    passive = PassiveDamperModel(vehicle)
    system = SystemController(control, geo.damper_ratio, passive)
    dc = DamperController(damper, inverse_model, rating=vehicle.mr_damper)
    return ControlChain(geo, est, system, dc, passive)
