"""Control laws on the 2-DOF quarter car (baja_sim.quarter_car hook): true states, ideal force.

The quarter car's own viscous damper ``cs`` is the passive part; the returned force is the
MR share of eq. 59 (demand minus ``cs * zsu``, floored at 0). No inclination (k = 1), and
the share is not restricted by the damper velocity (the hook delivers any force).
"""

from __future__ import annotations

from typing import Any

from baja_control.control.kernel import corner_command, law_row
from baja_control.control.params import LawParams
from baja_control.errors import ConfigError
from baja_control.names import FIXED_LAWS, LAW_CODES, Law


class QuarterCarController:
    """``step(sample) -> F_sa`` [N] for :func:`baja_sim.quarter_car.simulate_quarter_car`."""

    def __init__(self, law: LawParams, passive_damping_nspm: float, period_s: float = 0.01) -> None:
        if law.law == Law.DECISION:
            raise ConfigError(f"quarter car: --law decision needs lateral signals; expected {'|'.join(FIXED_LAWS)}")
        self.law = law
        self._row = law_row(
            LAW_CODES[law.law], law.gain_nspm, law.bias, law.on_damping_nspm, law.off_damping_nspm, False, False
        )
        self.cs = float(passive_damping_nspm)
        self.period_s = period_s

    def step(self, sample: dict[str, Any]) -> float:
        zs = float(sample["sprung_velocity_mps"])
        zu = float(sample["unsprung_velocity_mps"])
        zsu = float(sample["stroke_velocity_mps"])
        _demand, share = corner_command(self._row, zs, zu, zsu, zsu, self.cs * zsu, 1.0)
        return share
