"""Quarter-car equations, linear state space and fixed-step simulation (see package doc)."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from baja_control.errors import ModelInputError
from baja_control.params import Params, param
from baja_sim.vehicle_params import GRAVITY_MPS2


@dataclass(frozen=True)
class QuarterCarParams(Params):
    """Quarter-car parameters; defaults are the CLI's (a generic passenger-car corner)."""

    sprung_mass_kg: float = param(
        250.0,
        unit="kg",
        lo=1.0,
        hi=5000.0,
        source="assumption: a quarter of a generic passenger-car body (CLI default)",
    )
    unsprung_mass_kg: float = param(
        35.0, unit="kg", lo=0.1, hi=1000.0, source="assumption: a generic passenger-car corner (CLI default)"
    )
    spring_stiffness_npm: float = param(
        16000.0, unit="N/m", lo=0.0, hi=1e7, source="assumption: a generic passenger-car corner (CLI default)"
    )
    tyre_stiffness_npm: float = param(
        160000.0, unit="N/m", lo=1.0, hi=1e8, source="assumption: a generic passenger-car corner (CLI default)"
    )
    damping_nspm: float = param(
        1000.0, unit="N s/m", lo=0.0, hi=1e6, source="assumption: a generic passenger-car corner (CLI default)"
    )
    tyre_damping_nspm: float = param(
        0.0,
        unit="N s/m",
        lo=0.0,
        hi=1e6,
        source="assumption: tyre damping neglected (seed Fig. 2-2 shows c_t; 0 by default)",
    )
    step_s: float = param(0.001, unit="s", lo=1e-5, hi=0.01, source="assumption: RK4, 1 ms (wheel hop ~11 Hz)")


def _pvec(p: QuarterCarParams) -> np.ndarray:
    return np.array(
        [
            p.sprung_mass_kg,
            p.unsprung_mass_kg,
            p.spring_stiffness_npm,
            p.tyre_stiffness_npm,
            p.damping_nspm,
            p.tyre_damping_nspm,
            GRAVITY_MPS2,
        ]
    )


@njit(cache=True)
def _deriv(x, zr, vr, fsa, P, dx):
    ms, mu, ks, kt, cs, ct, g = P[0], P[1], P[2], P[3], P[4], P[5], P[6]
    fs = ks * (x[0] - x[2]) + cs * (x[1] - x[3]) + fsa  # suspension force, resists extension
    ft = kt * (zr - x[2]) + ct * (vr - x[3])
    fmin = -(ms + mu) * g  # lift-off: the absolute tyre force cannot become negative
    if ft < fmin:
        ft = fmin
    dx[0] = x[1]
    dx[1] = -fs / ms
    dx[2] = x[3]
    dx[3] = (fs + ft) / mu
    return ft


def f(t: float, x: np.ndarray, u: np.ndarray, params: QuarterCarParams) -> np.ndarray:
    """dx/dt; x = [z_s, v_s, z_u, v_u], u = [z_r, v_r, F_sa] (see package doc)."""
    dx = np.empty(4)
    _deriv(np.asarray(x, float), float(u[0]), float(u[1]), float(u[2]), _pvec(params), dx)
    return dx


def linear_system(p: QuarterCarParams):
    """(A, B, C, D) of the linear model (no lift-off). Inputs [z_r, v_r, F_sa]; outputs
    [body acceleration, suspension travel z_s - z_u, tyre deflection z_u - z_r,
    dynamic tyre load k_t (z_r - z_u) + c_t (v_r - v_u)]."""
    ms, mu, ks, kt, cs, ct = (
        p.sprung_mass_kg,
        p.unsprung_mass_kg,
        p.spring_stiffness_npm,
        p.tyre_stiffness_npm,
        p.damping_nspm,
        p.tyre_damping_nspm,
    )
    A = np.array(
        [
            [0, 1, 0, 0],
            [-ks / ms, -cs / ms, ks / ms, cs / ms],
            [0, 0, 0, 1],
            [ks / mu, cs / mu, -(ks + kt) / mu, -(cs + ct) / mu],
        ],
        float,
    )
    B = np.array([[0, 0, 0], [0, 0, -1 / ms], [0, 0, 0], [kt / mu, ct / mu, 1 / mu]], float)
    C = np.array([A[1], [1, 0, -1, 0], [0, 0, 1, 0], [0, 0, -kt, -ct]], float)
    D = np.array([B[1], [0, 0, 0], [-1, 0, 0], [kt, ct, 0]], float)
    return A, B, C, D


@njit(cache=True)
def _integrate(x, k0, n, h, zr, vr, fsa, P, out):
    """RK4 from absolute step k0 for n steps; road inputs linearly interpolated at half steps
    from the step-grid arrays zr, vr; out[k] = [zs, vs, zu, vu, a_s, ft] before step k."""
    dx1 = np.empty(4)
    dx2 = np.empty(4)
    dx3 = np.empty(4)
    dx4 = np.empty(4)
    xt = np.empty(4)
    for j in range(n):
        k = k0 + j
        z0, z1 = zr[k], zr[min(k + 1, zr.shape[0] - 1)]
        v0, v1 = vr[k], vr[min(k + 1, vr.shape[0] - 1)]
        ft = _deriv(x, z0, v0, fsa, P, dx1)
        out[k, 0] = x[0]
        out[k, 1] = x[1]
        out[k, 2] = x[2]
        out[k, 3] = x[3]
        out[k, 4] = dx1[1]
        out[k, 5] = ft
        for i in range(4):
            xt[i] = x[i] + 0.5 * h * dx1[i]
        _deriv(xt, 0.5 * (z0 + z1), 0.5 * (v0 + v1), fsa, P, dx2)
        for i in range(4):
            xt[i] = x[i] + 0.5 * h * dx2[i]
        _deriv(xt, 0.5 * (z0 + z1), 0.5 * (v0 + v1), fsa, P, dx3)
        for i in range(4):
            xt[i] = x[i] + h * dx3[i]
        _deriv(xt, z1, v1, fsa, P, dx4)
        for i in range(4):
            x[i] += h / 6.0 * (dx1[i] + 2 * dx2[i] + 2 * dx3[i] + dx4[i])


@dataclass(frozen=True)
class QuarterCarResult:
    """Time series of one run (arrays of N samples, step grid)."""

    time_s: np.ndarray
    sprung_displacement_m: np.ndarray
    sprung_velocity_mps: np.ndarray
    unsprung_displacement_m: np.ndarray
    unsprung_velocity_mps: np.ndarray
    body_accel_mps2: np.ndarray
    road_height_m: np.ndarray
    dynamic_tyre_load_n: np.ndarray  # tyre force minus static load [N]
    force_command_n: np.ndarray

    @property
    def suspension_travel_m(self) -> np.ndarray:
        return self.sprung_displacement_m - self.unsprung_displacement_m

    @property
    def tyre_deflection_m(self) -> np.ndarray:
        return self.unsprung_displacement_m - self.road_height_m


def simulate_quarter_car(
    p: QuarterCarParams,
    road_height_m: np.ndarray,
    road_ds_m: float,
    speed_mps: float,
    duration_s: float,
    controller: Any = None,
) -> QuarterCarResult:
    """Drive over a road track (heights every ``road_ds_m`` from s = 0) at constant speed.

    The road height at time t is the track at s = v t (linear interpolation); its velocity
    is the local slope times v. Starts at rest relative to the road at static equilibrium.
    """
    if not (speed_mps > 0 and duration_s > 0):
        raise ModelInputError(
            f"simulate_quarter_car: speed {speed_mps!r} m/s, duration {duration_s!r} s; expected both > 0"
        )
    z = np.asarray(road_height_m, float)
    h = p.step_s
    n = int(round(duration_s / h))
    t = np.arange(n + 1) * h
    s = speed_mps * t
    sg = np.arange(z.size) * road_ds_m
    if s[-1] > sg[-1]:
        raise ModelInputError(f"simulate_quarter_car: road is {sg[-1]:.1f} m long; the run needs {s[-1]:.1f} m")
    zr = np.interp(s, sg, z)
    slope = np.gradient(z, road_ds_m)
    vr = np.interp(s, sg, slope) * speed_mps
    P = _pvec(p)
    x = np.array([zr[0], 0.0, zr[0], 0.0])
    out = np.zeros((n + 1, 6))
    fcmd = np.zeros(n + 1)
    if controller is None:
        _integrate(x, 0, n + 1, h, zr, vr, 0.0, P, out)
    else:
        period = float(controller.period_s)
        latency = float(getattr(controller, "latency_s", period))
        n_p = max(1, int(round(period / h)))
        n_l = int(round(latency / h))
        if hasattr(controller, "reset"):
            controller.reset()
        pend: deque = deque()
        cmd = 0.0
        k = 0
        nxt_s = 0
        while k <= n:
            if k == nxt_s:
                sample = {
                    "time_s": k * h,
                    "sprung_velocity_mps": x[1],
                    "unsprung_velocity_mps": x[3],
                    "stroke_m": x[0] - x[2],
                    "stroke_velocity_mps": x[1] - x[3],
                }
                pend.append((k + n_l, float(np.asarray(controller.step(sample)).reshape(-1)[0])))
                nxt_s += n_p
            while pend and pend[0][0] <= k:
                cmd = pend.popleft()[1]
            nxt = min(nxt_s, pend[0][0] if pend else n + 1, n + 1)
            _integrate(x, k, nxt - k, h, zr, vr, cmd, P, out)
            fcmd[k:nxt] = cmd
            k = nxt
    return QuarterCarResult(t, out[:, 0], out[:, 1], out[:, 2], out[:, 3], out[:, 4], zr, out[:, 5], fcmd)


def baja_corner(vehicle, axle: str = "rear") -> QuarterCarParams:
    """The Baja's front or rear corner as a linear quarter car (at the static design point).

    m_s = static sprung corner load / g; m_u, k_t, c_t from the vehicle and its .tir;
    k_s = ratio^2 dF/dx of the gas spring at the static compression (wheel rate); c_s =
    ratio^2 x the passive curve's secant slope over +-0.25 m/s x curve_scale x c_fac.
    """
    from baja_control.control.passive import curve_row
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import build_model

    if axle not in ("front", "rear"):
        raise ModelInputError(f"baja_corner: axle = {axle!r}; expected 'front' or 'rear'")
    m = build_model(vehicle)
    i = 0 if axle == "front" else 2
    P = m.P
    ru = P[K.P_RU + i]
    x = ru * m.static_travel_m[i]
    args = (P[K.P_FPRE + i], P[K.P_L0 + i], P[K.P_NPOLY], P[K.P_KRB], P[K.P_KBS], P[K.P_XON], P[K.P_STROKE])
    dfdx = (K.gas_spring_force(x + 1e-5, *args) - K.gas_spring_force(x - 1e-5, *args)) / 2e-5
    slope = (curve_row(0.25, m.damper_v, m.damper_f, i) - curve_row(-0.25, m.damper_v, m.damper_f, i)) / 0.5
    mu = float(P[K.P_MU + i])
    return QuarterCarParams(
        sprung_mass_kg=float(m.static_corner_load_n[i] / GRAVITY_MPS2 - mu),
        unsprung_mass_kg=mu,
        spring_stiffness_npm=float(ru * ru * dfdx),
        tyre_stiffness_npm=float(P[K.P_KT]),
        damping_nspm=float(ru * ru * slope * P[K.P_DSCALE]),
        tyre_damping_nspm=float(P[K.P_CT]),
    )
