"""Numba kernel of the damper controller's per-period limits (4 corners, no allocations).

The coil model of :mod:`baja_control.damper_controller.thermal` (:func:`coil_state`, its one
definition) and the controller's docstring: zero demand -> 0 A, fault -> fail-safe current,
inverse current clamped to [0, I_max] (saturation flag), then min(supply V/R, I^2t
thermal limit), then the thermal state advanced by one period on the current commanded. The
supply limit V/R is the least of the rated supply over the model's R(T) and, on a corner whose
coil resistance is measured (the driver board's feedback), the measured supply over the
measured R. Pure numpy would cost ~60
small-array calls.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit


@njit(cache=True)
def coil_state(
    m: float, alpha: float, cont2: float, r_cold: float, r_hot: float, v_supply: float, t_amb: float, t_hot: float
) -> tuple[float, float, float]:
    """(supply limit V / R(T) [A], thermal limit [A], temperature [degC]) of a coil whose
    thermal state (exponentially weighted mean square current) is ``m`` [A^2].

    The heat fraction m / I_cont^2 (``cont2``; 1 if the rating is 0) sets the temperature
    linearly between ambient and hot and the resistance between cold and hot (capped at
    hot); the thermal limit is the current that keeps the next state at I_cont^2:
    ``sqrt(m + (I_cont^2 - m) / alpha)``, alpha = 1 - exp(-dt / tau).
    """
    heat = m / cont2 if cont2 > 0.0 else 1.0
    r = r_cold + (r_hot - r_cold) * min(heat, 1.0)
    thermal = math.sqrt(max(m + (cont2 - m) / alpha, 0.0))
    return v_supply / r, thermal, t_amb + (t_hot - t_amb) * heat


@njit(cache=True)
def coil_states(
    mean_sq: npt.NDArray[np.float64],
    alpha: float,
    cont2: float,
    r_cold: float,
    r_hot: float,
    v_supply: float,
    t_amb: float,
    t_hot: float,
    supply: npt.NDArray[np.float64],
    thermal: npt.NDArray[np.float64],
    temperature: npt.NDArray[np.float64],
) -> None:
    """:func:`coil_state` of every corner into the three output arrays."""
    for i in range(mean_sq.shape[0]):
        supply[i], thermal[i], temperature[i] = coil_state(
            mean_sq[i], alpha, cont2, r_cold, r_hot, v_supply, t_amb, t_hot
        )


@njit(cache=True)
def limit_currents(
    force: npt.NDArray[np.float64],
    i_inverse: npt.NDArray[np.float64],
    fault: npt.NDArray[np.bool_],
    fail_safe_a: float,
    zero_n: float,
    i_max: float,
    mean_sq: npt.NDArray[np.float64],
    alpha: float,
    cont2: float,
    r_cold: float,
    r_hot: float,
    v_supply: float,
    t_amb: float,
    t_hot: float,
    r_measured: npt.NDArray[np.float64],
    v_measured: float,
    current: npt.NDArray[np.float64],
    requested: npt.NDArray[np.float64],
    saturated: npt.NDArray[np.bool_],
    thermal_lim: npt.NDArray[np.bool_],
    supply_lim: npt.NDArray[np.bool_],
    temperature: npt.NDArray[np.float64],
    limit: npt.NDArray[np.float64],
) -> bool:
    """Fill the output arrays; advance ``mean_sq`` in place (on the commanded current).
    ``r_measured``: each coil's measured resistance [ohm], NaN where none is measured (the
    model's R(T) alone then); ``v_measured``: the measured supply voltage [V] it is driven
    from. ``limit``: the current each corner may carry now [A] (the least of I_max, the
    supply's V / R and the I^2t budget's). Returns True if any corner's commanded current
    differs from the inverse's (its force must be recomputed)."""
    changed = False
    for i in range(force.shape[0]):
        if fault[i]:
            req = fail_safe_a
            sat = False
        elif abs(force[i]) > zero_n:
            req = min(max(i_inverse[i], 0.0), i_max)
            sat = req <= 1e-9 or req >= i_max - 1e-9
        else:
            req = 0.0
            sat = False
        m = mean_sq[i]
        supply, thermal, temperature[i] = coil_state(m, alpha, cont2, r_cold, r_hot, v_supply, t_amb, t_hot)
        r_meas = r_measured[i]
        if r_meas > 0.0:  # False for NaN (not measured); a short (0 ohm) limits nothing
            supply = min(supply, v_measured / r_meas)
        cur = min(req, supply, thermal)
        supply_lim[i] = req > supply + 1e-12 and supply <= thermal
        thermal_lim[i] = req > thermal + 1e-12 and thermal < supply
        limit[i] = min(i_max, supply, thermal)
        mean_sq[i] = m + alpha * (cur * cur - m)
        requested[i] = req
        saturated[i] = sat
        current[i] = cur
        if cur != i_inverse[i]:
            changed = True
    return changed


@njit(cache=True)
def inputs_ok(
    force: npt.NDArray[np.float64],
    velocity: npt.NDArray[np.float64],
    selector: npt.NDArray[np.float64],
    max_force: float,
    max_velocity: float,
) -> bool:
    """True if every value is finite and within the force/velocity ranges (watchdog fast path)."""
    for i in range(force.shape[0]):
        f, v, s = force[i], velocity[i], selector[i]
        if not (math.isfinite(f) and math.isfinite(v) and math.isfinite(s)):
            return False
        if abs(f) > max_force or abs(v) > max_velocity:
            return False
    return True


@njit(cache=True)
def accumulate(
    saturated: npt.NDArray[np.bool_],
    thermal_lim: npt.NDArray[np.bool_],
    supply_lim: npt.NDArray[np.bool_],
    current: npt.NDArray[np.float64],
    sat_steps: npt.NDArray[np.int64],
    lim_steps: npt.NDArray[np.int64],
    current_sum: npt.NDArray[np.float64],
) -> None:
    """Running counters of the controller (saturation %, limiting, mean current)."""
    for i in range(current.shape[0]):
        if saturated[i]:
            sat_steps[i] += 1
        if thermal_lim[i] or supply_lim[i]:
            lim_steps[i] += 1
        current_sum[i] += current[i]
