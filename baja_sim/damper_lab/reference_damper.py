"""The SYNTHETIC laboratory reference damper used to "measure" with the Table 3-1 program.

The seed's measurements are not available, so this documented stand-in produces data with the
properties Ch. 3.1 reports:

- force: the current-interpolated Bouc-Wen model of Table 3-7 (column order resolved in
  presets), SI, integrated with the RK4 sub-stepping kernel at the true (analytic) velocity;
- coil: the rig sets the supply voltage for the nominal current with the coil cold,
  V = min(12 V, I_nom R_cold); the coil resistance rises linearly from 5 ohm at 25 degC to
  7 ohm at 71 degC (seed Ch. 3.1), so the current sags as the damper heats; L dI/dt = V - R I
  with L = 25 mH (tau = 5 ms at 5 ohm; ASSUMPTION consistent with the < 15 ms response);
- heat: lumped capacity 420 J/K (0.92 kg of steel, seed Ch. 3.1), loss 1 K/W to the fan-cooled
  air (ASSUMPTION), heated by the coil (I^2 R) and by the mechanical dissipation |F v|;
- sensors: 500 Hz sampling, load cell noise N(0, 5 N) (ASSUMPTION for a 1 t load cell),
  current sensor noise N(0, 2 mA), LVDT displacement exact. Velocity is NOT recorded (the
  seed differentiated the displacement; so do our fits).

Not modelled: the viscosity drop of a hot damper (Ch. 3.1 reports it; only the current sag is).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from baja_control.damper import kernels
from baja_control.damper.presets import bouc_wen_table_si
from baja_control.params import Params, param

SYNTHETIC_LABEL = (
    "SYNTHETIC data from the baja reference damper model (Bouc-Wen, seed Table 3-7, "
    "heating coil 5->7 ohm at 12 V, load-cell noise); NOT a measurement"
)


@dataclass(frozen=True)
class ReferenceDamperParams(Params):
    supply_v: float = param(12.0, unit="V", lo=0.0, source="seed Ch. 3.1 (12 V DC)")
    r_cold_ohm: float = param(5.0, unit="ohm", lo=0.1, source="seed Ch. 3.1 (5 ohm ambient)")
    r_hot_ohm: float = param(7.0, unit="ohm", lo=0.1, source="seed Ch. 3.1 (7 ohm at 71 degC)")
    t_ambient_c: float = param(25.0, unit="degC", source="assumption: laboratory ambient")
    t_hot_c: float = param(71.0, unit="degC", source="seed Ch. 3.1 (max operating temperature)")
    inductance_h: float = param(
        0.025, unit="H", lo=0.0, source="assumption: tau = L/R = 5 ms (< 15 ms response, Ch. 3.1)"
    )
    heat_capacity_j_per_k: float = param(
        420.0, unit="J/K", lo=1.0, source="assumption: 0.92 kg (Ch. 3.1) x 460 J/(kg K)"
    )
    thermal_resistance_k_per_w: float = param(1.0, unit="K/W", lo=0.01, source="assumption: fan-cooled (Ch. 3.1)")
    load_cell_noise_n: float = param(5.0, unit="N", lo=0.0, source="assumption: 1 t load cell")
    current_noise_a: float = param(0.002, unit="A", lo=0.0, source="assumption")
    sample_rate_hz: float = param(500.0, unit="Hz", lo=1.0, source="seed Ch. 3.1")


@dataclass(frozen=True)
class LabRecord:
    """One synthetic test run (arrays of N samples)."""

    time_s: np.ndarray
    displacement_m: np.ndarray
    current_a: np.ndarray  # measured (sagging, noisy)
    force_n: np.ndarray  # measured (noisy)
    true_force_n: np.ndarray
    temperature_c: np.ndarray
    nominal_current_a: float
    label: str = SYNTHETIC_LABEL


class ReferenceDamper:
    """Stateful synthetic damper: the coil temperature carries over from run to run."""

    def __init__(
        self,
        params: ReferenceDamperParams | None = None,
        seed: int = 1,
        table: str = "table_3_7",
        temperature_c: float | None = None,
    ) -> None:
        self.params = params or ReferenceDamperParams()
        self.levels, self.table = bouc_wen_table_si(table)
        self.rng = np.random.default_rng(seed)
        self.temperature_c = self.params.t_ambient_c if temperature_c is None else float(temperature_c)

    def resistance(self, temperature_c: npt.ArrayLike) -> np.ndarray:
        p = self.params
        frac = (np.asarray(temperature_c) - p.t_ambient_c) / (p.t_hot_c - p.t_ambient_c)
        return p.r_cold_ohm + (p.r_hot_ohm - p.r_cold_ohm) * frac

    def rest(self, duration_s: float) -> None:
        """Cool down (no current, no motion) for ``duration_s``."""
        p = self.params
        tau = p.heat_capacity_j_per_k * p.thermal_resistance_k_per_w
        self.temperature_c = p.t_ambient_c + (self.temperature_c - p.t_ambient_c) * np.exp(-duration_s / tau)

    def run(
        self,
        time_s: npt.ArrayLike,
        displacement_m: npt.ArrayLike,
        velocity_mps: npt.ArrayLike,
        nominal_current_a: float,
    ) -> LabRecord:
        """Drive with x(t), v(t) (true, analytic) at a nominal current; returns the record."""
        p = self.params
        t = np.asarray(time_s, float)
        x = np.asarray(displacement_m, float)
        v = np.asarray(velocity_mps, float)
        dt = float(t[1] - t[0])
        volt = min(p.supply_v, nominal_current_a * p.r_cold_ohm)
        n = t.size
        cur = np.empty(n)
        force = np.empty(n)
        temp = np.empty(n)
        r0 = float(self.resistance(self.temperature_c))
        i_now = volt / r0  # the supply was on before logging started
        z = 0.0
        T = self.temperature_c
        for k in range(n):
            r = float(self.resistance(T))
            cur[k], temp[k] = i_now, T
            force[k] = kernels.bw_force(x[k], v[k], z, i_now, self.levels, self.table)
            z = kernels.bw_z_step(v[k], z, i_now, dt, self.levels, self.table)
            if p.inductance_h > 0:
                a = np.exp(-r * dt / p.inductance_h)
                i_now = volt / r + (i_now - volt / r) * a
            else:
                i_now = volt / r
            heat = i_now * i_now * r + abs(force[k] * v[k])
            T += dt * (heat - (T - p.t_ambient_c) / p.thermal_resistance_k_per_w) / p.heat_capacity_j_per_k
        self.temperature_c = T
        meas_f = force + self.rng.normal(0.0, p.load_cell_noise_n, n)
        meas_i = cur + self.rng.normal(0.0, p.current_noise_a, n)
        return LabRecord(t, x.copy(), meas_i, meas_f, force, temp, float(nominal_current_a))
