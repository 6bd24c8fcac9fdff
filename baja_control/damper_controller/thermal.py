"""Coil thermal / I^2t budget and the supply limit of the RD-8041-1 driver.

Model (assumption, the seed gives only the ratings): the coil temperature rise
is a first-order low-pass of the dissipated I^2, so the state ``m`` [A^2] is an
exponentially weighted mean square of the current with time constant tau,

    m[k+1] = m[k] + alpha * (I[k]^2 - m[k]),   alpha = 1 - exp(-dt / tau),

and the coil reaches its maximum operating temperature (71 degC, 7 ohm) when
m equals the continuous rating squared (1 A). The budget keeps m <= I_cont^2:
from cold the intermittent 2 A is allowed until the budget is used, after
which the current is held at what keeps m at I_cont^2 (1 A), so the weighted
RMS never exceeds the continuous rating. Temperature and resistance follow m
linearly between ambient (5 ohm) and hot (7 ohm); the driver can push at most
V / R through the coil, so a hot coil reaches only 12 V / 7 ohm = 1.71 A.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from baja_control.damper_controller.kernel import coil_states
from baja_control.vehicle import MrDamperLimits


class CoilBudget:
    """Per-corner thermal state (the mean square ``m`` [A^2] and the period's ``alpha``); the
    damper controller's kernel (:func:`baja_control.damper_controller.kernel.limit_currents`)
    limits the current and advances ``m`` once per period, with
    :func:`baja_control.damper_controller.kernel.coil_state`."""

    def __init__(self, params: MrDamperLimits, period_s: float, n: int = 4) -> None:
        self.params = params
        self.period_s = period_s
        self.alpha = 1.0 - math.exp(-period_s / params.thermal_time_constant_s)
        self.n = n
        self.reset()

    def reset(self, mean_square_a2: float = 0.0) -> None:
        self.mean_square_a2 = np.full(self.n, float(mean_square_a2))

    def limits(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(supply limit [A], thermal limit [A], temperature [degC]) per corner, now."""
        p = self.params
        supply, thermal, temperature = np.empty(self.n), np.empty(self.n), np.empty(self.n)
        coil_states(
            self.mean_square_a2,
            self.alpha,
            p.continuous_current_a**2,
            p.coil_resistance_cold_ohm,
            p.coil_resistance_hot_ohm,
            p.supply_voltage_v,
            p.ambient_temperature_c,
            p.hot_temperature_c,
            supply,
            thermal,
            temperature,
        )
        return supply, thermal, temperature

    @property
    def temperature_c(self) -> npt.NDArray[np.float64]:
        """Modelled coil temperature [degC]."""
        return self.limits()[2]

    def supply_limit_a(self) -> npt.NDArray[np.float64]:
        """Highest current the supply can drive through the coil now [A]."""
        return self.limits()[0]

    def thermal_limit_a(self) -> npt.NDArray[np.float64]:
        """Highest current that keeps m[k+1] <= I_cont^2 [A]."""
        return self.limits()[1]
