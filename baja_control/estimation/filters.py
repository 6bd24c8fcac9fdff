"""The estimator's discrete filter sections, one sample at a time (numba; the estimator's
kernel :mod:`baja_control.estimation.kernel` runs them for every corner).

All are first-order sections with the pole ``lam = exp(-2 pi fc dt)``.
"""

from __future__ import annotations

import math

from numba import njit

from baja_control.errors import ConfigError


def pole(cutoff_hz: float, dt_s: float) -> float:
    """Discrete pole ``exp(-2 pi fc dt)`` of a first-order section [1]."""
    if not (cutoff_hz > 0.0 and dt_s > 0.0):
        raise ConfigError(f"filter: cutoff {cutoff_hz!r} Hz, period {dt_s!r} s; expected both > 0")
    return math.exp(-2.0 * math.pi * cutoff_hz * dt_s)


@njit(cache=True, inline="always")
def filtered_derivative(y_prev: float, x: float, x_prev: float, dt: float, alpha: float) -> float:
    """Backward difference ``(x - x_prev) / dt`` through the low-pass ``y += alpha (raw - y)``,
    ``alpha = 1 - lam`` (1: no filtering) [unit/s]. Low-frequency delay about
    ``dt/2 + dt lam/(1 - lam)`` (5 ms + 4 ms at 100 Hz and 20 Hz cut-off)."""
    return y_prev + alpha * ((x - x_prev) / dt - y_prev)


@njit(cache=True, inline="always")
def drift_free_integral(
    a: float, a_prev: float, hp_prev: float, v_prev: float, lam: float, dt: float
) -> tuple[float, float]:
    """One step of velocity from acceleration without drift: the first-order high-pass
    ``hp = lam (hp_prev + a - a_prev)`` (removes bias and gravity residue), then the leaky
    trapezoidal integrator ``v = lam v_prev + dt/2 (hp + hp_prev)``; returns (hp, v).

    Transfer function ~ ``s / (s + w)^2`` against ``1/s``: exact above about 3 fc, a
    constant input gives zero output in steady state, phase lead ``2 atan(fc / f)`` at
    frequency f. Start with ``a_prev`` = the first input, ``hp_prev = v_prev = 0``."""
    hp = lam * (hp_prev + a - a_prev)
    return hp, lam * v_prev + 0.5 * dt * (hp + hp_prev)


@njit(cache=True, inline="always")
def complementary_velocity(v_prev: float, a: float, a_prev: float, low: float, lam: float, dt: float) -> float:
    """Complementary filter: the trapezoidal integral of ``a`` above the crossover
    (``lam`` its pole), the velocity ``low`` below it [m/s]."""
    return lam * (v_prev + 0.5 * dt * (a + a_prev)) + (1.0 - lam) * low
