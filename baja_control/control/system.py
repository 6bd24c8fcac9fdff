"""The system controller: state estimate -> per-corner MR force demand (axial).

One period: pick the law's gain (fixed, or from the decision strategy), compute
the vertical semi-active demand F_SA,z (eq. 1-8 or eq. 60 conditions, 2-state
forms), subtract the passive damper's vertical force (eq. 59, floored at 0)
and convert to the MR damper axis. Step-wise and clock-free, so the ROS node
wraps it without adding logic.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from baja_control.control.decision import RIDE, DecisionStrategy
from baja_control.control.kernel import R_GAIN, R_LAW, R_USE_DV, corner_commands, law_row
from baja_control.control.params import SystemControllerParams
from baja_control.errors import ConfigError
from baja_control.names import LAW_CODES, Law

#: Vertical passive damper force [N] (tension +) at the vertical relative velocities [m/s].
PassiveForceFn = Callable[[np.ndarray], np.ndarray]
_PASSIVE, _SKYHOOK = float(LAW_CODES[Law.PASSIVE]), float(LAW_CODES[Law.SKYHOOK])


@dataclass(frozen=True)
class SystemCommand:
    """Output of one period (arrays (4,))."""

    time_s: float
    demand_vertical_n: np.ndarray  # F_SA,z, tension + [N]
    passive_vertical_n: np.ndarray  # F_d,z the controller assumes [N]
    mr_force_axial_n: np.ndarray  # MR damper axial demand, tension + [N]
    mode: str  # "ride" / "handling" (decision) or the fixed law name
    gain_nspm: float  # gain in use [N s/m]


class SystemController:
    """Four-corner semi-active controller; ``step(estimate)`` once per period.

    ``mr_ratio`` (4,) is the MR damper's installation ratio k (vertical force per
    axial force); ``passive_vertical_force`` gives F_d,z for eq. 59 and must model
    the vehicle's passive damper with its c_fac (None: no passive damper).
    """

    def __init__(
        self, params: SystemControllerParams, mr_ratio: np.ndarray, passive_vertical_force: PassiveForceFn | None = None
    ) -> None:
        self.params = params
        self.mr_ratio = np.asarray(mr_ratio, dtype=float)
        if self.mr_ratio.shape != (4,) or np.any(self.mr_ratio <= 0.0):
            raise ConfigError(f"SystemController: mr_ratio {self.mr_ratio!r}; expected 4 values > 0")
        self.passive_vertical_force = passive_vertical_force
        self.period_s = params.period_s
        decides = params.law.law == Law.DECISION
        self.decision = DecisionStrategy(params.decision, params.period_s) if decides else None
        lp = params.law
        self._row = law_row(
            LAW_CODES[Law.SKYHOOK] if decides else LAW_CODES[lp.law],
            lp.gain_nspm,
            lp.bias,
            lp.on_damping_nspm,
            lp.off_damping_nspm,
            lp.use_damper_velocity,
            params.share.dissipative_only,
        )

    def reset(self) -> None:
        if self.decision is not None:
            self.decision.reset()

    @property
    def mode_switches(self) -> int:
        return 0 if self.decision is None else self.decision.switch_count

    def step(self, est: Any) -> SystemCommand:
        """One period on the estimate ``est`` (a :class:`baja_control.estimation.StateEstimate`)."""
        p = self.params
        row = self._row
        gain, mode = p.law.gain_nspm, p.law.law
        if self.decision is not None:  # the mode's gain and conditions on skyhook (passive: MR off)
            d = self.decision.step(est.time_s, est.lateral_accel_mps2, est.yaw_rate_radps, est.rack_rate_mps)
            gain, mode = d.gain_nspm, d.mode
            row[R_LAW] = _PASSIVE if d.mode == RIDE and gain == 0.0 else _SKYHOOK
            row[R_GAIN] = gain
            row[R_USE_DV] = float(d.use_damper_velocity)
        zsu = est.relative_vertical_velocity_mps
        if p.share.subtract_passive and self.passive_vertical_force is not None:
            passive = np.asarray(self.passive_vertical_force(zsu), dtype=float)
        else:
            passive = np.zeros(4)
        demand, axial = np.empty(4), np.empty(4)
        corner_commands(
            row,
            est.body_vertical_velocity_mps,
            est.wheel_vertical_velocity_mps,
            zsu,
            est.damper_velocity_mps,
            passive,
            self.mr_ratio,
            demand,
            axial,
        )
        return SystemCommand(float(est.time_s), demand, passive, axial, mode, float(gain))
