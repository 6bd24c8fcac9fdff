"""Scalar numba kernels of the current-interpolated Bouc-Wen MR damper (SI), plus numpy twins.

For jitted simulators (the vehicle plant's 'model' damper) and for fitting. Equations (seed
eq. 10-11, sign convention of :mod:`baja_control.damper`)::

    F    = k x + c v + alpha z + F0                                       [N]
    dz/dt = A v - beta v |z|^n - gamma |v| sgn(z) |z|^n                   [1/s]
          (= -gamma z |v| |z|^(n-1) - beta v |z|^n + A v, eq. 11, written without |z|^(n-1))

x [m] extension positive, v [m/s], F [N] tension positive, z dimensionless.

Parameter table ``table``: float64 array (n_levels, 8), one row per current level, columns
(``TABLE_COLUMNS``)::

    0 c      [N s/m]   1 k    [N/m]   2 alpha [N]   3 A [1/m]
    4 beta   [1/m]     5 gamma [1/m]  6 n     [-]   7 F0 [N]

``levels``: float64 array (n_levels,), strictly increasing currents [A] of the rows. Each
parameter is interpolated linearly in current between neighbouring levels and held at the
end rows outside [levels[0], levels[-1]]. Build both from the seed's Table 3-7 with
``baja_control.damper.presets.bouc_wen_table_si("table_3_7")`` (returns ``(levels, table)``).

Signatures (all ``@njit(cache=True)``, scalars are float64):

- ``bw_params(current, levels, table) -> (c, k, alpha, A, beta, gamma, n, F0)``
- ``bw_zdot(v, z, current, levels, table) -> float``         dz/dt [1/s]
- ``bw_force(x, v, z, current, levels, table) -> float``     F [N]
- ``bw_z_step(v, z, current, dt, levels, table) -> float``   z after dt [s] with v, current held;
  classic RK4 with internal sub-steps sized from the local stiffness (the equation is stiff:
  |d zdot/dz| reaches ~1e4 1/s at 0.4 m/s), so any dt (e.g. the 2 ms of the seed's ADAMS
  solver) is safe.
- ``bw_simulate(x, v, current, dt, levels, table, z0) -> (force, z)``  1-D arrays of equal
  length N (samples dt apart); z[i] is the state at sample i; z advanced with bw_z_step using
  v[i], current[i] (zero-order hold).

Numpy twins (vectorised over any broadcast shape, e.g. (4,) corners): ``bw_params_np``,
``bw_zdot_np``, ``bw_force_np``, ``bw_z_step_np``, ``bw_simulate_np`` (time on axis 0).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit

#: float64 array (a table, levels or a signal).
FloatArray = npt.NDArray[np.float64]
#: The 8 interpolated Bouc-Wen columns (see TABLE_COLUMNS).
BwParams = tuple[float, float, float, float, float, float, float, float]

TABLE_COLUMNS: tuple[str, ...] = (
    "c_ns_per_m",
    "k_n_per_m",
    "alpha_n",
    "a_per_m",
    "beta_per_m",
    "gamma_per_m",
    "n",
    "f0_n",
)

#: RK4 sub-step target: dt_sub * |d zdot / dz| <= this (RK4 is stable up to ~2.78).
_RK4_LAMBDA_DT = 1.0
_MAX_SUBSTEPS = 2000


@njit(cache=True)
def _interp_index(current: float, levels: FloatArray) -> tuple[int, float]:
    n = levels.shape[0]
    if n == 1 or current <= levels[0]:
        return 0, 0.0
    if current >= levels[n - 1]:
        return n - 2, 1.0
    i = 0
    while levels[i + 1] < current:
        i += 1
    w = (current - levels[i]) / (levels[i + 1] - levels[i])
    return i, w


@njit(cache=True)
def bw_params(current: float, levels: FloatArray, table: FloatArray) -> BwParams:
    i, w = _interp_index(current, levels)
    if levels.shape[0] == 1:
        r = table[0]
        return r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]
    a = table[i]
    b = table[i + 1]
    return (
        a[0] + w * (b[0] - a[0]),
        a[1] + w * (b[1] - a[1]),
        a[2] + w * (b[2] - a[2]),
        a[3] + w * (b[3] - a[3]),
        a[4] + w * (b[4] - a[4]),
        a[5] + w * (b[5] - a[5]),
        a[6] + w * (b[6] - a[6]),
        a[7] + w * (b[7] - a[7]),
    )


@njit(cache=True)
def _zdot(v: float, z: float, A: float, beta: float, gamma: float, n: float) -> float:
    zn: float = abs(z) ** n  # float ** float is typed Any (it may be complex); z, n are real
    sz = 1.0 if z > 0.0 else (-1.0 if z < 0.0 else 0.0)
    return A * v - beta * v * zn - gamma * abs(v) * sz * zn


@njit(cache=True)
def bw_zdot(v: float, z: float, current: float, levels: FloatArray, table: FloatArray) -> float:
    _c, _k, _alpha, A, beta, gamma, n, _f0 = bw_params(current, levels, table)
    return _zdot(v, z, A, beta, gamma, n)


@njit(cache=True)
def bw_force(x: float, v: float, z: float, current: float, levels: FloatArray, table: FloatArray) -> float:
    c, k, alpha, _A, _beta, _gamma, _n, f0 = bw_params(current, levels, table)
    return k * x + c * v + alpha * z + f0


@njit(cache=True)
def _substeps(v: float, z: float, dt: float, A: float, beta: float, gamma: float, n: float) -> int:
    # Bound of |d zdot/dz| along the path: |v| n (|beta|+|gamma|) zb^(n-1), zb >= |z| and the
    # steady-state amplitude (A/(beta+gamma))^(1/n).
    s = beta + gamma
    zb = abs(z)
    if s > 0.0 and A > 0.0:
        zs = (A / s) ** (1.0 / n)
        if zs > zb:
            zb = zs
    if zb < 1.0:
        zb = 1.0
    lam = abs(v) * n * (abs(beta) + abs(gamma)) * zb ** (n - 1.0) + 1e-12
    m = int(dt * lam / _RK4_LAMBDA_DT) + 1
    if m > _MAX_SUBSTEPS:
        m = _MAX_SUBSTEPS
    return m


@njit(cache=True)
def _rk4(v: float, z: float, dt: float, A: float, beta: float, gamma: float, n: float) -> float:
    m = _substeps(v, z, dt, A, beta, gamma, n)
    h = dt / m
    for _ in range(m):
        k1 = _zdot(v, z, A, beta, gamma, n)
        k2 = _zdot(v, z + 0.5 * h * k1, A, beta, gamma, n)
        k3 = _zdot(v, z + 0.5 * h * k2, A, beta, gamma, n)
        k4 = _zdot(v, z + h * k3, A, beta, gamma, n)
        z = z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return z


@njit(cache=True)
def bw_z_step(v: float, z: float, current: float, dt: float, levels: FloatArray, table: FloatArray) -> float:
    _c, _k, _alpha, A, beta, gamma, n, _f0 = bw_params(current, levels, table)
    return _rk4(v, z, dt, A, beta, gamma, n)


@njit(cache=True)
def bw_simulate(
    x: FloatArray, v: FloatArray, current: FloatArray, dt: float, levels: FloatArray, table: FloatArray, z0: float
) -> tuple[FloatArray, FloatArray]:
    N = x.shape[0]
    force = np.empty(N)
    zs = np.empty(N)
    z = z0
    for i in range(N):
        c, k, alpha, A, beta, gamma, n, f0 = bw_params(current[i], levels, table)
        zs[i] = z
        force[i] = k * x[i] + c * v[i] + alpha * z + f0
        z = _rk4(v[i], z, dt, A, beta, gamma, n)
    return force, zs


# ---------------------------------------------------------------- numpy twins (same equations)


def bw_params_np(current: npt.ArrayLike, levels: npt.ArrayLike, table: npt.ArrayLike) -> tuple[FloatArray, ...]:
    """Interpolated parameter columns, each broadcast to ``np.shape(current)``."""
    cur = np.asarray(current, dtype=float)
    levels = np.asarray(levels, dtype=float)
    table = np.asarray(table, dtype=float)
    if levels.shape[0] == 1:
        return tuple(np.full(cur.shape, table[0, j]) for j in range(8))
    return tuple(np.interp(cur, levels, table[:, j]) for j in range(8))


def _zdot_np(
    v: FloatArray, z: FloatArray, A: FloatArray, beta: FloatArray, gamma: FloatArray, n: FloatArray
) -> FloatArray:
    zn: FloatArray = np.abs(z) ** n
    return A * v - beta * v * zn - gamma * np.abs(v) * np.sign(z) * zn


def bw_zdot_np(
    v: npt.ArrayLike, z: npt.ArrayLike, current: npt.ArrayLike, levels: npt.ArrayLike, table: npt.ArrayLike
) -> FloatArray:
    _c, _k, _al, A, beta, gamma, n, _f0 = bw_params_np(current, levels, table)
    return _zdot_np(np.asarray(v, float), np.asarray(z, float), A, beta, gamma, n)


def bw_force_np(
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    z: npt.ArrayLike,
    current: npt.ArrayLike,
    levels: npt.ArrayLike,
    table: npt.ArrayLike,
) -> FloatArray:
    c, k, alpha, _A, _b, _g, _n, f0 = bw_params_np(current, levels, table)
    return k * np.asarray(x, np.float64) + c * np.asarray(v, np.float64) + alpha * np.asarray(z, np.float64) + f0


def bw_z_step_np(
    v: npt.ArrayLike,
    z: npt.ArrayLike,
    current: npt.ArrayLike,
    dt: float,
    levels: npt.ArrayLike,
    table: npt.ArrayLike,
) -> FloatArray:
    """RK4 step of z over ``dt`` for arrays, with the same per-element sub-step count as the
    numba kernel (so both paths do the same arithmetic)."""
    _c, _k, _al, A, beta, gamma, n, _f0 = bw_params_np(current, levels, table)
    v = np.asarray(v, float)
    z = np.asarray(z, float)
    s = beta + gamma
    with np.errstate(divide="ignore", invalid="ignore"):
        zs = np.where((s > 0) & (A > 0), (A / np.where(s > 0, s, 1.0)) ** (1.0 / n), 0.0)
    zb = np.maximum(np.maximum(np.abs(z), zs), 1.0)
    lam = np.abs(v) * n * (np.abs(beta) + np.abs(gamma)) * zb ** (n - 1.0) + 1e-12
    m = np.minimum((dt * lam / _RK4_LAMBDA_DT).astype(np.int64) + 1, _MAX_SUBSTEPS)
    h = dt / m
    for step in range(int(np.max(m))):
        k1 = _zdot_np(v, z, A, beta, gamma, n)
        k2 = _zdot_np(v, z + 0.5 * h * k1, A, beta, gamma, n)
        k3 = _zdot_np(v, z + 0.5 * h * k2, A, beta, gamma, n)
        k4 = _zdot_np(v, z + h * k3, A, beta, gamma, n)
        z = np.where(step < m, z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), z)
    return z


def bw_simulate_np(
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    current: npt.ArrayLike,
    dt: float,
    levels: npt.ArrayLike,
    table: npt.ArrayLike,
    z0: npt.ArrayLike = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Numpy path of :func:`bw_simulate`; time on axis 0, trailing axes (corners) broadcast."""
    x = np.asarray(x, float)
    v = np.asarray(v, float)
    cur = np.broadcast_to(np.asarray(current, float), x.shape)
    force = np.empty_like(x)
    zs = np.empty_like(x)
    z = np.broadcast_to(np.asarray(z0, float), x.shape[1:]).copy()
    for i in range(x.shape[0]):
        zs[i] = z
        force[i] = bw_force_np(x[i], v[i], z, cur[i], levels, table)
        z = bw_z_step_np(v[i], z, cur[i], dt, levels, table)
    return force, zs
