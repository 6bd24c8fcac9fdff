"""Recursive identification on a linear-in-parameters regressor (seed Ch. 2.6.3.3, 3.2.6).

``phi`` (N, m) rows are regressor vectors (e.g. :func:`bls_regressor`), ``force_n`` (N,) the
measured force. Each returns (F_hat (N,), theta (m,) at the end). F_hat_t = phi_t . theta_{t-1}
is the prediction before the update (eq. 29).

- :func:`lms`                - eq. 28: theta_t = theta_{t-1} + g phi_t (F_t - F_hat_t)
- :func:`lms_calculated`     - eq. 42: the measured force replaced by the previous prediction,
                               theta_t = theta_{t-1} + g phi_t (F_hat_{t-1} - F_hat_t)
- :func:`projection`         - eq. 30: gain g / (rho + phi.phi), 0 < g < 2, rho > 0
- :func:`rls`                - eq. 31-33 with forgetting factor lam (0 < lam <= 1), P_0 = p0 I
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numba import njit

from baja_control.damper.kernels import FloatArray
from baja_control.errors import ModelInputError


def _check(phi: npt.ArrayLike, theta0: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    phi_a = np.ascontiguousarray(phi, dtype=np.float64)
    th = np.ascontiguousarray(theta0, dtype=np.float64).copy()
    if phi_a.ndim != 2 or th.shape != (phi_a.shape[1],):
        raise ModelInputError(f"phi shape {phi_a.shape} and theta0 shape {th.shape}; expected (N, m) and (m,)")
    return phi_a, th


def _check_force(force: npt.ArrayLike, phi: FloatArray) -> FloatArray:
    force_a = np.ascontiguousarray(force, dtype=np.float64)
    if force_a.shape != (phi.shape[0],):
        raise ModelInputError(f"force_n shape {force_a.shape}; expected ({phi.shape[0]},)")
    return force_a


@njit(cache=True)
def _lms(phi: FloatArray, f: FloatArray, th: FloatArray, g: float) -> tuple[FloatArray, FloatArray]:
    n = phi.shape[0]
    out = np.empty(n)
    for t in range(n):
        p = phi[t]
        fh = p @ th
        out[t] = fh
        th = th + g * p * (f[t] - fh)
    return out, th


@njit(cache=True)
def _lms_calc(phi: FloatArray, th: FloatArray, g: float) -> tuple[FloatArray, FloatArray]:
    n = phi.shape[0]
    out = np.empty(n)
    prev = phi[0] @ th
    for t in range(n):
        p = phi[t]
        fh = p @ th
        out[t] = fh
        th = th + g * p * (prev - fh)
        prev = fh
    return out, th


@njit(cache=True)
def _proj(phi: FloatArray, f: FloatArray, th: FloatArray, g: float, rho: float) -> tuple[FloatArray, FloatArray]:
    n = phi.shape[0]
    out = np.empty(n)
    for t in range(n):
        p = phi[t]
        fh = p @ th
        out[t] = fh
        th = th + g * p / (rho + p @ p) * (f[t] - fh)
    return out, th


@njit(cache=True)
def _rls(
    phi: FloatArray, f: FloatArray, th: FloatArray, lam: float, P: FloatArray, trace_max: float
) -> tuple[FloatArray, FloatArray]:
    n = phi.shape[0]
    out = np.empty(n)
    for t in range(n):
        p = phi[t]
        fh = p @ th
        out[t] = fh
        Pp = P @ p
        K = Pp / (lam + p @ Pp)
        th = th + K * (f[t] - fh)
        P = (P - np.outer(K, Pp)) / lam
        tr = np.trace(P)
        if tr > trace_max:  # anti-windup: directions the data do not excite would grow as 1/lam^t
            P = P * (trace_max / tr)
    return out, th


def lms(
    phi: npt.ArrayLike, force_n: npt.ArrayLike, theta0: npt.ArrayLike, gamma: float = 0.2
) -> tuple[FloatArray, FloatArray]:
    if not 0.0 < gamma <= 1.0:
        raise ModelInputError(f"lms: gamma {gamma}; expected 0 < gamma <= 1 (eq. 28)")
    phi_a, th = _check(phi, theta0)
    f = _check_force(force_n, phi_a)
    return _lms(phi_a, f, th, float(gamma))


def lms_calculated(phi: npt.ArrayLike, theta0: npt.ArrayLike, gamma: float = 0.02) -> tuple[FloatArray, FloatArray]:
    if not 0.0 < gamma <= 1.0:
        raise ModelInputError(f"lms_calculated: gamma {gamma}; expected 0 < gamma <= 1")
    phi_a, th = _check(phi, theta0)
    return _lms_calc(phi_a, th, float(gamma))


def projection(
    phi: npt.ArrayLike, force_n: npt.ArrayLike, theta0: npt.ArrayLike, gamma: float = 1.0, rho: float = 1e-3
) -> tuple[FloatArray, FloatArray]:
    if not (0.0 < gamma < 2.0 and rho > 0.0):
        raise ModelInputError(f"projection: gamma {gamma}, rho {rho}; expected 0 < gamma < 2, rho > 0 (eq. 30)")
    phi_a, th = _check(phi, theta0)
    f = _check_force(force_n, phi_a)
    return _proj(phi_a, f, th, float(gamma), float(rho))


def rls(
    phi: npt.ArrayLike, force_n: npt.ArrayLike, theta0: npt.ArrayLike, lam: float = 0.999, p0: float = 1e6
) -> tuple[FloatArray, FloatArray]:
    """RLS (eq. 31-33) with P_0 = p0 I. With lam < 1, P is rescaled whenever its trace exceeds
    that of P_0 (covariance windup guard, not in the seed: the eq. 37 regressor has nearly
    collinear v_t, v_t-1, v_t-2, and without the guard P grows until the estimate diverges)."""
    if not (0.0 < lam <= 1.0 and p0 > 0.0):
        raise ModelInputError(f"rls: lam {lam}, p0 {p0}; expected 0 < lam <= 1, p0 > 0 (eq. 32-33)")
    phi_a, th = _check(phi, theta0)
    f = _check_force(force_n, phi_a)
    m = phi_a.shape[1]
    return _rls(phi_a, f, th, float(lam), np.eye(m) * float(p0), float(p0) * m)
