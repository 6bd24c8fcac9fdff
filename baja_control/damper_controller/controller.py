"""Damper controller: axial MR force demand -> safe coil current per corner.

Per period and corner (seed Ch. 5.2.3, Ch. 3.1 ratings):

1. watchdog: stale, non-finite or out-of-range input -> fail-safe current;
2. a zero demand (|F| <= zero_demand_n) -> 0 A (the damper is switched off);
3. otherwise the inverse model (eq. 21 of the polynomial, Table 3-14) gives
   the current, clamped to [0, I_max]; clamping is reported as saturation;
4. the current is limited by the supply (V / R: the model's R(T), and the measured R of
   a coil whose resistance the driver board reports) and by the I^2t budget
   (:mod:`baja_control.damper_controller.thermal`, advanced on the limited current);
   limiting is reported.

Pure step-wise object: ``step(sample[, measured coil resistances, supply voltage])
-> DamperCommand``; time comes in with the sample (no clock read), so a ROS node can
wrap it without adding logic.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from baja_control.damper_controller.kernel import accumulate, limit_currents
from baja_control.damper_controller.params import DamperControllerParams
from baja_control.damper_controller.thermal import CoilBudget
from baja_control.damper_controller.watchdog import InputWatchdog, WatchdogEvent
from baja_control.errors import ConfigError, DataError
from baja_control.vehicle import MrDamperLimits


class InverseModel(Protocol):
    """What the damper controller needs of a damper model (helper API of
    ``baja_control.damper``: the polynomial model of Table 3-14).

    Arrays of shape (4,) or broadcastable; SI units; force positive in tension,
    velocity positive in extension; ``selector`` picks the parameter set (the
    sign of the piston acceleration for Table 3-14).
    """

    def current_for_force(self, force_n: np.ndarray, velocity_mps: np.ndarray, selector: np.ndarray) -> np.ndarray:
        """Eq. 21: current [A] for the force, clamped to [0, I_max]."""
        ...

    def force(self, velocity_mps: np.ndarray, current_a: np.ndarray, selector: np.ndarray) -> np.ndarray:
        """Eq. 20: force [N] at the current [A]."""
        ...


@dataclass(frozen=True)
class DamperDemand:
    """Input of one period (all arrays (4,), order [FL, FR, RL, RR])."""

    time_s: float  # now [s]
    stamp_s: float  # when the demand was computed [s]
    force_n: np.ndarray  # axial MR force demand, tension positive [N]
    velocity_mps: np.ndarray  # damper stroke velocity (estimated), extension positive [m/s]
    selector: np.ndarray  # inverse-model selector, e.g. damper acceleration [m/s^2]


@dataclass(frozen=True)
class DamperCommand:
    """Output of one period (arrays (4,))."""

    time_s: float
    current_a: np.ndarray  # commanded coil current [A]
    requested_current_a: np.ndarray  # from the inverse, before the rating/supply limits [A]
    expected_force_n: np.ndarray  # model force at the commanded current [N]
    saturated: np.ndarray  # bool: the inverse hit 0 A or I_max for a nonzero demand
    thermal_limited: np.ndarray  # bool: reduced by the I^2t budget
    supply_limited: np.ndarray  # bool: reduced by V / R (model R(T) or measured R)
    fail_safe: np.ndarray  # bool: watchdog fault, fail-safe current applied
    coil_temperature_c: np.ndarray  # modelled coil temperature [degC]
    events: tuple[WatchdogEvent, ...]
    current_limit_a: np.ndarray  # current allowed now: min(I_max, V / R, I^2t budget) [A]


class DamperController:
    """Four-corner demand-to-current controller; ``step`` once per period."""

    def __init__(
        self, params: DamperControllerParams, model: InverseModel, n: int = 4, rating: MrDamperLimits | None = None
    ) -> None:
        self.params = params
        self.rating = rating if rating is not None else MrDamperLimits()
        if params.watchdog.handling_current_a > self.rating.max_current_a:
            raise ConfigError(
                f"key 'watchdog.handling_current_a': value {params.watchdog.handling_current_a!r} exceeds "
                f"the damper's mr_damper.max_current_a = {self.rating.max_current_a!r} [A]"
            )
        self.model = model
        self.n = n
        self.budget = CoilBudget(self.rating, params.period_s, n)
        self.watchdog = InputWatchdog(params.watchdog, n)
        wd = params.watchdog
        self._fail_safe_a = 0.0 if wd.fail_safe_mode == "soft" else wd.handling_current_a
        self._not_measured = np.full(n, np.nan)  # no coil measured: the model's R(T) alone
        self.reset()

    def reset(self) -> None:
        self.budget.reset()
        self.watchdog.reset()
        self.steps = 0
        self.saturated_steps = np.zeros(self.n, dtype=np.int64)
        self.limited_steps = np.zeros(self.n, dtype=np.int64)
        self.current_sum_a = np.zeros(self.n)

    def step(
        self,
        sample: DamperDemand,
        coil_resistance_ohm: npt.NDArray[np.float64] | None = None,
        supply_voltage_v: float = 0.0,
    ) -> DamperCommand:
        """One period. ``coil_resistance_ohm``: each coil's measured resistance [ohm] (shape
        (n,), NaN where not measured; None: none measured), driven from ``supply_voltage_v``
        [V] (0: the rated supply): a measured coil's current is also limited to V / R."""
        p = self.params
        if coil_resistance_ohm is None:
            r_measured = self._not_measured
        else:
            r_measured = _vector(coil_resistance_ohm, self.n, "coil_resistance_ohm", "DamperController.step")
        force = _vector(sample.force_n, self.n, "force_n")
        vel = _vector(sample.velocity_mps, self.n, "velocity_mps")
        sel = _vector(sample.selector, self.n, "selector")
        fault, events = self.watchdog.check(sample.time_s, sample.stamp_s, force, vel, sel)

        any_fault = bool(fault.any())
        if any_fault:  # evaluate the model on clean numbers; faulty corners are overridden below
            force, vel, sel = (np.where(fault, 0.0, x) for x in (force, vel, sel))
        both = getattr(self.model, "current_and_force", None)  # optional: one evaluation for both
        if both is not None:
            i_inv, f_inv = both(force, vel, sel)
        else:
            i_inv, f_inv = self.model.current_for_force(force, vel, sel), None
        i_inv = np.asarray(i_inv, dtype=float)
        n = self.n
        current, requested, temperature, limit = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
        saturated, thermal_limited, supply_limited = (np.empty(n, dtype=np.bool_) for _ in range(3))
        c = self.rating
        b = self.budget
        changed = limit_currents(
            force,
            i_inv,
            fault,
            self._fail_safe_a,
            p.watchdog.zero_demand_n,
            c.max_current_a,
            b.mean_square_a2,
            b.alpha,
            c.continuous_current_a**2,
            c.coil_resistance_cold_ohm,
            c.coil_resistance_hot_ohm,
            c.supply_voltage_v,
            c.ambient_temperature_c,
            c.hot_temperature_c,
            r_measured,
            float(supply_voltage_v) if supply_voltage_v > 0.0 else float(c.supply_voltage_v),
            current,
            requested,
            saturated,
            thermal_limited,
            supply_limited,
            temperature,
            limit,
        )
        if f_inv is not None and not changed:
            expected = np.asarray(f_inv, dtype=float)  # no clamp or limit changed the inverse's current
        else:
            expected = np.asarray(self.model.force(vel, current, sel), dtype=float)
        if any_fault:
            expected = np.where(fault, 0.0, expected)
        self.steps += 1
        accumulate(
            saturated,
            thermal_limited,
            supply_limited,
            current,
            self.saturated_steps,
            self.limited_steps,
            self.current_sum_a,
        )
        return DamperCommand(
            time_s=float(sample.time_s),
            current_a=current,
            requested_current_a=requested,
            expected_force_n=expected,
            saturated=saturated,
            thermal_limited=thermal_limited,
            supply_limited=supply_limited,
            fail_safe=fault,
            coil_temperature_c=temperature,
            events=tuple(events),
            current_limit_a=limit,
        )

    @property
    def mean_current_a(self) -> np.ndarray:
        return self.current_sum_a / max(self.steps, 1)

    @property
    def saturation_pct(self) -> np.ndarray:
        return 100.0 * self.saturated_steps / max(self.steps, 1)


def _vector(value: np.ndarray, n: int, name: str, owner: str = "DamperDemand") -> np.ndarray:
    if type(value) is np.ndarray and value.shape == (n,) and value.dtype == np.float64:
        return value
    arr = np.asarray(value, dtype=float)
    if arr.shape == ():
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise DataError(f"{owner}.{name}: shape {arr.shape}; expected ({n},)")
    return arr
