"""Pacejka '89 tyre model (Bakker, Nyborg & Pacejka 1987; Bakker, Pacejka & Lidner 1989),
in the 14/11/18-coefficient form ADAMS/Tire calls PAC89.

Interface units are SI (N, rad, slip ratio as a fraction); inside, as PAC89
defines its coefficients: Fz in kN, slip angle alpha and camber gamma in
degrees, slip ratio kappa in percent; forces come out in N, Mz in N m.

Magic formula  MF(B, C, D, E, X) = D sin(C atan(B X - E (B X - atan(B X))))

Lateral (a0..a13), X = alpha + Sh:
    C = a0,  D = (a1 Fz + a2) Fz,  BCD = a3 sin(2 atan(Fz / a4)) (1 - a5 |gamma|),
    B = BCD / (C D),  E = a6 Fz + a7,
    Sh = a8 gamma + a9 Fz + a10,  Sv = a11 Fz gamma + a12 Fz + a13,
    Fy0 = MF(X) + Sv
Longitudinal (b0..b10), X = kappa + Sh:
    C = b0,  D = (b1 Fz + b2) Fz,  BCD = (b3 Fz^2 + b4 Fz) exp(-b5 Fz),
    B = BCD / (C D),  E = b6 Fz^2 + b7 Fz + b8,  Sh = b9 Fz + b10,  Sv = 0,
    Fx0 = MF(X)
Aligning (c0..c17), X = alpha + Sh:
    C = c0,  D = c1 Fz^2 + c2 Fz,
    BCD = (c3 Fz^2 + c4 Fz)(1 - c6 |gamma|) exp(-c5 Fz),  B = BCD / (C D),
    E = (c7 Fz^2 + c8 Fz + c9)(1 - c10 |gamma|),
    Sh = c11 gamma + c12 Fz + c13,  Sv = (c14 Fz^2 + c15 Fz) gamma + c16 Fz + c17,
    Mz0 = MF(X) + Sv
E is used as fitted (not clipped at 1). For this file Ex = 1.16 > 1 at the
Baja's 0.74 kN, so the fitted Fx curve peaks at about 11 % slip, has a second
equal maximum near 50 %, falls to about 35 % of the peak at 100 % slip and
reverses sign beyond about 110 % (wheel spin): an extrapolation artefact of
the fit that the optional large-slip guard removes.

Signs (ISO, wheel axes x forward, y left, z up): alpha > 0 -> Fy > 0 and Mz < 0;
kappa > 0 (driving) -> Fx > 0; gamma > 0 (top leaning to +y) -> camber thrust
Fy > 0. The coefficients of Appendix B already give these signs.

Combined slip (USE_MODE 3 and 4): normalised-slip method after Bakker et al.
(1987). With the shifted slips X_x = kappa + Sh_x, X_y = alpha + Sh_y and the
pure-slip peak positions x_m, y_m (where C atan(BX - E(BX - atan BX)) = pi/2):
    s_x = X_x / x_m,  s_y = X_y / y_m,  rho = hypot(s_x, s_y)
    Fx = |s_x|/rho * MF_x(sign(s_x) rho x_m)
    Fy = |s_y|/rho * MF_y(sign(s_y) rho y_m) + Sv_y
    Mz = |s_y|/rho * MF_z(alpha_eq + Sh_z) + Sv_z,  alpha_eq = sign(s_y) rho y_m - Sh_y
so the resultant force follows the pure-slip curves along the resultant
normalised slip and is shared in proportion to each direction's normalised slip
(a friction-ellipse-like, smooth law). It reduces exactly to the pure-slip
formulas when the other shifted slip is zero. The Fx * lateral-offset term
of Mz and the ADAMS start-up smoothing (USE_MODE 2/4) are not modelled.

Large-slip guard (optional, IDX_GUARD = 1): the slip input of Fx and Fy is held
at the peak (rho clamped at 1 in combined mode), so beyond the peak slip the
force stays at its peak value instead of following the fit's extrapolation.

Lift-off: Fz <= 0 gives (0, 0, 0). Rolling resistance (ROLLING_RESISTANCE f):
F_rr = -f Fz tanh(vx / v_smooth) at the contact point, i.e. a moment
My = F_rr * R_loaded about the wheel axle; see :func:`rolling_resistance_kernel`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Layout of the coefficient array built by TirProperties.coefficient_array().
IDX_A = 0  # a0..a13
IDX_B = 14  # b0..b10
IDX_C = 25  # c0..c17
IDX_COMBINED = 43  # 1.0: combined slip on
IDX_GUARD = 44  # 1.0: large-slip guard on
IDX_ROLLING_RESISTANCE = 45  # rolling resistance coefficient [1]
IDX_RADIUS = 46  # unloaded radius [m]
IDX_KZ = 47  # vertical stiffness [N/m]
IDX_CZ = 48  # vertical damping [N s/m]
# Derived (filled by TirProperties.coefficient_array): per direction x (Fx) and y (Fy) the
# peak-equation target T = tan(pi / 2C) and a start for its Newton solve, linear in E about
# the value at the reference load: u0(E) = U_REF + DUDE (E - E_REF).
IDX_PEAK_X = 49  # T, U_REF, DUDE, E_REF for Fx
IDX_PEAK_Y = 53  # the same for Fy
# Derived: per direction a table of the peak solve's root u(E) over the curvature E that
# loads 0..START_LOAD_MAX_N give (E0, dE, 1/dE, then N_START roots, then N_START slopes
# du/dE), whose cubic Hermite interpolation starts the Newton solve within about 1e-10 of
# the root, so one step ends it (the same stopping rule; the linear start took 2-4 steps).
N_START = 65
IDX_START_X = 57
IDX_START_Y = IDX_START_X + 3 + 2 * N_START
N_COEFFS = IDX_START_Y + 3 + 2 * N_START
#: Largest load the start tables cover [N]; beyond it (and outside the tables) the linear start.
START_LOAD_MAX_N = 10000.0

#: Load at which the Newton start of the peak solve is linearised [N] (a Baja corner at rest).
PEAK_START_LOAD_N = 750.0

_RAD2DEG = 180.0 / math.pi
_NO_PEAK_U = 1.0e6  # stand-in peak position when the curve has no maximum (C <= 1)


@njit(cache=True)
def _mf(b: float, c: float, d: float, e: float, x: float) -> float:
    bx = b * x
    return d * math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@njit(cache=True)
def _peak_u(c: float, e: float) -> float:
    """u = B x at the first maximum of MF: solves g(u) = (1-E) u + E atan(u) - T = 0, T = tan(pi/2C).

    Newton from u0 = T: g(T) = E (atan T - T) has the sign that makes the
    iterates monotone (g is concave for E > 0 and convex for E < 0), so it
    converges quadratically without bracketing, in 3-5 steps. For E > 1 the
    root lies left of the maximum of g at u* = 1/sqrt(E-1); if g(u*) < 0 the
    force curve has no peak above its inflection and u* is used.
    """
    if c <= 1.0:
        return _NO_PEAK_U
    target = math.tan(0.5 * math.pi / c)
    return _peak_u_from(c, e, target, target)


@njit(cache=True)
def _peak_u_from(c: float, e: float, target: float, u0: float) -> float:
    """:func:`_peak_u` with the target T given and Newton started at ``u0`` (a start near
    the root saves iterations; any u0 in (0, u*] on the increasing branch of g converges,
    and a start outside it falls back to u0 = T). Same stopping rule, so the root agrees
    with :func:`_peak_u` to rounding (the stop after a step below 1e-8 u leaves an error of
    order 1e-16 u, Newton being quadratic)."""
    if c <= 1.0:
        return _NO_PEAK_U
    if e > 1.0:
        u_star = 1.0 / math.sqrt(e - 1.0)
        if (1.0 - e) * u_star + e * math.atan(u_star) <= target:
            return u_star
        if not (0.0 < u0 < u_star):
            u0 = target
    elif not u0 > 0.0:
        u0 = target
    u = u0
    for _ in range(30):
        g = (1.0 - e) * u + e * math.atan(u) - target
        step = g / ((1.0 - e) + e / (1.0 + u * u))
        u -= step
        # quadratic convergence: after a step of 1e-8 u the error is of order 1e-16 u
        if abs(step) <= 1e-8 * u:
            break
    return u


@njit(cache=True, inline="always")
def _start_from_table(coeffs: np.ndarray, tab: int, e: float) -> float:
    """Newton start for the peak solve at curvature ``e``: the cubic Hermite interpolation of
    the root table at ``coeffs[tab:]`` (see IDX_START_X); -1.0 outside the table (or NaN)."""
    xk = (e - coeffs[tab]) * coeffs[tab + 2]
    if not (0.0 <= xk < N_START - 1):
        return -1.0
    k = int(xk)
    t = xk - k
    h = coeffs[tab + 1]
    u = tab + 3 + k
    m = u + N_START
    t1 = 1.0 - t
    return (
        (1.0 + 2.0 * t) * t1 * t1 * coeffs[u]
        + t * t1 * t1 * h * coeffs[m]
        + t * t * (3.0 - 2.0 * t) * coeffs[u + 1]
        - t * t * t1 * h * coeffs[m + 1]
    )


@njit(cache=True)
def _peak_u_fast(coeffs: np.ndarray, idx: int, tab: int, c: float, e: float) -> float:
    """:func:`_peak_u` with the derived target at ``coeffs[idx]`` and Newton started from the
    root table at ``coeffs[tab:]`` (else from the linear start at ``coeffs[idx+1:idx+4]``).
    The start only decides how many steps the solve takes; the root is the same to rounding
    (test/unit/tyre/test_peak_start.py holds it to :func:`_peak_u`)."""
    u0 = _start_from_table(coeffs, tab, e)
    if u0 <= 0.0:
        u0 = coeffs[idx + 1] + coeffs[idx + 2] * (e - coeffs[idx + 3])
    return _peak_u_from(c, e, coeffs[idx], u0)


def peak_start(c: float, e_ref: float) -> tuple[float, float, float, float]:
    """(T, U_REF, DUDE, E_REF) of the derived peak-solve entries for shape factor ``c`` and
    the curvature ``e_ref`` at the reference load (dU/dE from implicit differentiation of g)."""
    if c <= 1.0:
        return 0.0, _NO_PEAK_U, 0.0, e_ref
    target = math.tan(0.5 * math.pi / c)
    u = _peak_u(c, e_ref)
    dg_du = (1.0 - e_ref) + e_ref / (1.0 + u * u)
    dude = (u - math.atan(u)) / dg_du if dg_du > 0.0 else 0.0
    return target, u, dude, e_ref


def start_table(c: float, e_lo: float, e_hi: float) -> np.ndarray:
    """The root table of the peak solve over curvatures ``e_lo..e_hi`` (layout of IDX_START_X:
    E0, dE, 1/dE, N_START roots of :func:`_peak_u`, N_START slopes du/dE). Where the curve has
    no peak (C <= 1, or E > 1 beyond the fold) the slope is 0 (the start is then only a start)."""
    out = np.zeros(3 + 2 * N_START)
    if not (np.isfinite(e_lo) and np.isfinite(e_hi)) or c <= 1.0:
        out[2] = math.nan  # the table never answers: the linear start
        return out
    pad = 1e-6 * max(1.0, abs(e_hi - e_lo))
    e0, e1 = e_lo - pad, e_hi + pad
    de = (e1 - e0) / (N_START - 1)
    out[0], out[1], out[2] = e0, de, 1.0 / de
    target = math.tan(0.5 * math.pi / c)
    for k in range(N_START):
        e = e0 + k * de
        u = _peak_u(c, e)
        dg_du = (1.0 - e) + e / (1.0 + u * u)
        g = (1.0 - e) * u + e * math.atan(u) - target
        on_root = abs(g) <= 1e-9 * max(1.0, target) and dg_du > 1e-6
        out[3 + k] = u
        out[3 + N_START + k] = (u - math.atan(u)) / dg_du if on_root else 0.0
    return out


def curvature_range(coeffs_e: tuple[float, float, float], load_max_n: float = START_LOAD_MAX_N) -> tuple[float, float]:
    """(min, max) of E = e2 Fz^2 + e1 Fz + e0 (Fz in kN) over loads 0..``load_max_n`` [N]."""
    e2, e1, e0 = coeffs_e
    fz = np.linspace(0.0, load_max_n * 1e-3, 2001)
    e = e2 * fz * fz + e1 * fz + e0
    if e2 != 0.0:  # the vertex, if inside
        fv = -e1 / (2.0 * e2)
        if 0.0 < fv < load_max_n * 1e-3:
            e = np.append(e, e2 * fv * fv + e1 * fv + e0)
    return float(np.min(e)), float(np.max(e))


@njit(cache=True)
def pac89_kernel(
    coeffs: np.ndarray, fz_n: float, slip_ratio: float, slip_angle_rad: float, camber_rad: float
) -> tuple[float, float, float]:
    """Tyre forces (Fx [N], Fy [N], Mz [N m]) in wheel axes for one contact (see module doc)."""
    return pac89_kernel_offsets(coeffs, fz_n, slip_ratio, slip_angle_rad, camber_rad, 1.0)


@njit(cache=True)
def pac89_kernel_offsets(
    coeffs: np.ndarray,
    fz_n: float,
    slip_ratio: float,
    slip_angle_rad: float,
    camber_rad: float,
    offset_weight: float,
) -> tuple[float, float, float]:
    """:func:`pac89_kernel` with the fit's camber-free zero-slip offsets (Sh_x = b9 Fz + b10;
    in Sh_y, Sv_y, Sh_z, Sv_z the terms a9 Fz + a10, a12 Fz + a13, c12 Fz + c13, c16 Fz + c17)
    scaled by ``offset_weight`` in [0, 1]: 1 is the fit as measured (drum, at speed), 0 a tyre
    that gives no force at zero slip, zero slip angle and zero camber. Weight 1 gives the
    bits of :func:`pac89_kernel`."""
    w = offset_weight
    if not fz_n > 0.0:  # lift-off (also catches NaN)
        return 0.0, 0.0, 0.0
    # coefficients indexed in place (slicing views here would cost two reference-count
    # updates each, per call: most of the kernel's time in a vehicle run)
    A, B, C = IDX_A, IDX_B, IDX_C
    fz = fz_n * 1e-3
    alpha = slip_angle_rad * _RAD2DEG
    kappa = slip_ratio * 100.0
    gamma = camber_rad * _RAD2DEG
    agam = abs(gamma)

    cy = coeffs[A + 0]
    dy = (coeffs[A + 1] * fz + coeffs[A + 2]) * fz
    # sin(2 atan(q)) = 2 q / (1 + q^2) exactly (the numpy path keeps the formula as written:
    # the two agree to rounding, test_pac89.test_kernel_equals_numpy_path); an atan and a sin fewer
    q = fz / coeffs[A + 4]
    by = coeffs[A + 3] * (2.0 * q / (1.0 + q * q)) * (1.0 - coeffs[A + 5] * agam) / (cy * dy)
    ey = coeffs[A + 6] * fz + coeffs[A + 7]
    shy = coeffs[A + 8] * gamma + coeffs[A + 9] * fz * w + coeffs[A + 10] * w
    svy = coeffs[A + 11] * fz * gamma + coeffs[A + 12] * fz * w + coeffs[A + 13] * w

    cx = coeffs[B + 0]
    dx = (coeffs[B + 1] * fz + coeffs[B + 2]) * fz
    bx = (coeffs[B + 3] * fz * fz + coeffs[B + 4] * fz) * math.exp(-coeffs[B + 5] * fz) / (cx * dx)
    ex = coeffs[B + 6] * fz * fz + coeffs[B + 7] * fz + coeffs[B + 8]
    shx = coeffs[B + 9] * fz * w + coeffs[B + 10] * w

    cz = coeffs[C + 0]
    dz = coeffs[C + 1] * fz * fz + coeffs[C + 2] * fz
    bz = (
        (coeffs[C + 3] * fz * fz + coeffs[C + 4] * fz)
        * (1.0 - coeffs[C + 6] * agam)
        * math.exp(-coeffs[C + 5] * fz)
        / (cz * dz)
    )
    ez = (coeffs[C + 7] * fz * fz + coeffs[C + 8] * fz + coeffs[C + 9]) * (1.0 - coeffs[C + 10] * agam)
    shz = coeffs[C + 11] * gamma + coeffs[C + 12] * fz * w + coeffs[C + 13] * w
    svz = (coeffs[C + 14] * fz * fz + coeffs[C + 15] * fz) * gamma + coeffs[C + 16] * fz * w + coeffs[C + 17] * w

    xx = kappa + shx
    xy = alpha + shy
    guard = coeffs[IDX_GUARD] > 0.5
    if coeffs[IDX_COMBINED] > 0.5:
        xm = _peak_u_fast(coeffs, IDX_PEAK_X, IDX_START_X, cx, ex) / abs(bx)
        ym = _peak_u_fast(coeffs, IDX_PEAK_Y, IDX_START_Y, cy, ey) / abs(by)
        sx = xx / xm
        sy = xy / ym
        rho = math.hypot(sx, sy)
        if rho < 1e-12:
            wx = 1.0
            wy = 1.0
        else:
            wx = abs(sx) / rho
            wy = abs(sy) / rho
        r = min(rho, 1.0) if guard else rho
        xx_eq = math.copysign(r * xm, sx)
        xy_eq = math.copysign(r * ym, sy)
        fx = wx * _mf(bx, cx, dx, ex, xx_eq)
        fy = wy * _mf(by, cy, dy, ey, xy_eq) + svy
        mz = wy * _mf(bz, cz, dz, ez, xy_eq - shy + shz) + svz
        return fx, fy, mz
    if guard:
        xm = _peak_u(cx, ex) / abs(bx)
        ym = _peak_u(cy, ey) / abs(by)
        xx = min(max(xx, -xm), xm)
        xy = min(max(xy, -ym), ym)
    fx = _mf(bx, cx, dx, ex, xx)
    fy = _mf(by, cy, dy, ey, xy) + svy
    mz = _mf(bz, cz, dz, ez, alpha + shz) + svz
    return fx, fy, mz


@njit(cache=True)
def vertical_force_kernel(coeffs: np.ndarray, penetration_m: float, penetration_rate_mps: float) -> float:
    """Vertical tyre force [N] >= 0: linear spring-damper on the penetration.

    ``penetration_m`` = road (envelope) height + R - wheel-centre height, positive
    when the tyre is compressed; ``penetration_rate_mps`` its time derivative.
    Fz = kz p + cz dp/dt while p > 0, floored at 0 (the damper may not pull the
    tyre onto the road), and 0 when p <= 0 (lift-off).
    """
    if not penetration_m > 0.0:
        return 0.0
    fz = coeffs[IDX_KZ] * penetration_m + coeffs[IDX_CZ] * penetration_rate_mps
    return fz if fz > 0.0 else 0.0


@njit(cache=True)
def slip_kernel(
    vx_mps: float, vy_mps: float, spin_radps: float, radius_m: float, v_low_mps: float
) -> tuple[float, float]:
    """(slip ratio [1], slip angle [rad]) from contact-point velocity in wheel axes.

    kappa = (spin R - vx) / max(|vx|, v_low), alpha = atan2(-vy, max(|vx|, v_low));
    ``v_low_mps`` (> 0) regularises standstill. ``radius_m`` is the effective
    rolling radius.
    """
    vref = max(abs(vx_mps), v_low_mps)
    return (spin_radps * radius_m - vx_mps) / vref, math.atan2(-vy_mps, vref)


@njit(cache=True)
def rolling_resistance_kernel(coeffs: np.ndarray, fz_n: float, vx_mps: float, v_smooth_mps: float) -> float:
    """Rolling resistance force at the contact [N], opposing the rolling direction.

    F = -f Fz tanh(vx / v_smooth) for Fz > 0, else 0. Applied at the contact
    point it gives the moment My = F * R about the axle.
    """
    if not fz_n > 0.0:
        return 0.0
    return -coeffs[IDX_ROLLING_RESISTANCE] * fz_n * math.tanh(vx_mps / v_smooth_mps)


# --------------------------------------------------------------------------- numpy path


def _mf_np(b, c, d, e, x):
    bx = b * x
    return d * np.sin(c * np.arctan(bx - e * (bx - np.arctan(bx))))


def _peak_u_np(c: float, e: np.ndarray) -> np.ndarray:
    """Vectorised :func:`_peak_u` (bisection, monotone branch)."""
    e = np.asarray(e, dtype=np.float64)
    if c <= 1.0:
        return np.full(e.shape, _NO_PEAK_U)
    target = math.tan(0.5 * math.pi / c)

    def f(u):
        return (1.0 - e) * u + e * np.arctan(u)

    with np.errstate(divide="ignore", invalid="ignore"):
        u_star = np.where(e > 1.0, 1.0 / np.sqrt(np.maximum(e - 1.0, 1e-300)), np.inf)
    no_root = (e > 1.0) & (f(u_star) <= target)
    hi = np.where(e > 1.0, u_star, 4.0 * target + 10.0)
    for _ in range(60):
        short = (~no_root) & (f(hi) < target) & (hi < _NO_PEAK_U)
        if not short.any():
            break
        hi = np.where(short, hi * 2.0, hi)
    lo = np.zeros_like(hi)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        up = f(mid) > target
        hi = np.where(up, mid, hi)
        lo = np.where(up, lo, mid)
    u = 0.5 * (lo + hi)
    u = np.where(no_root, u_star, u)
    return np.where(np.isfinite(u) & (u < _NO_PEAK_U), u, _NO_PEAK_U)


def pac89_forces(coeffs: np.ndarray, fz_n, slip_ratio, slip_angle_rad, camber_rad=0.0):
    """Vectorised PAC89 (same model as :func:`pac89_kernel`), broadcasting its inputs.

    Returns (fx_n, fy_n, mz_nm) arrays of the broadcast shape.
    """
    coeffs = np.asarray(coeffs, dtype=np.float64)
    fz_n, slip_ratio, slip_angle_rad, camber_rad = np.broadcast_arrays(
        *(np.asarray(v, dtype=np.float64) for v in (fz_n, slip_ratio, slip_angle_rad, camber_rad))
    )
    a = coeffs[IDX_A : IDX_A + 14]
    b = coeffs[IDX_B : IDX_B + 11]
    c = coeffs[IDX_C : IDX_C + 18]
    loaded = fz_n > 0.0
    fz = np.where(loaded, fz_n, 1.0) * 1e-3  # dummy load where lifted off, masked below
    alpha = slip_angle_rad * _RAD2DEG
    kappa = slip_ratio * 100.0
    gamma = camber_rad * _RAD2DEG
    agam = np.abs(gamma)

    cy = a[0]
    dy = (a[1] * fz + a[2]) * fz
    by = a[3] * np.sin(2.0 * np.arctan(fz / a[4])) * (1.0 - a[5] * agam) / (cy * dy)
    ey = a[6] * fz + a[7]
    shy = a[8] * gamma + a[9] * fz + a[10]
    svy = a[11] * fz * gamma + a[12] * fz + a[13]
    cx = b[0]
    dx = (b[1] * fz + b[2]) * fz
    bx = (b[3] * fz**2 + b[4] * fz) * np.exp(-b[5] * fz) / (cx * dx)
    ex = b[6] * fz**2 + b[7] * fz + b[8]
    shx = b[9] * fz + b[10]
    cz = c[0]
    dz = c[1] * fz**2 + c[2] * fz
    bz = (c[3] * fz**2 + c[4] * fz) * (1.0 - c[6] * agam) * np.exp(-c[5] * fz) / (cz * dz)
    ez = (c[7] * fz**2 + c[8] * fz + c[9]) * (1.0 - c[10] * agam)
    shz = c[11] * gamma + c[12] * fz + c[13]
    svz = (c[14] * fz**2 + c[15] * fz) * gamma + c[16] * fz + c[17]

    xx = kappa + shx
    xy = alpha + shy
    guard = coeffs[IDX_GUARD] > 0.5
    if coeffs[IDX_COMBINED] > 0.5:
        xm = _peak_u_np(cx, ex) / np.abs(bx)
        ym = _peak_u_np(cy, ey) / np.abs(by)
        sx, sy = xx / xm, xy / ym
        rho = np.hypot(sx, sy)
        tiny = rho < 1e-12
        safe = np.where(tiny, 1.0, rho)
        wx = np.where(tiny, 1.0, np.abs(sx) / safe)
        wy = np.where(tiny, 1.0, np.abs(sy) / safe)
        r = np.minimum(rho, 1.0) if guard else rho
        xx_eq = np.copysign(r * xm, sx)
        xy_eq = np.copysign(r * ym, sy)
        fx = wx * _mf_np(bx, cx, dx, ex, xx_eq)
        fy = wy * _mf_np(by, cy, dy, ey, xy_eq) + svy
        mz = wy * _mf_np(bz, cz, dz, ez, xy_eq - shy + shz) + svz
    else:
        if guard:
            xm = _peak_u_np(cx, ex) / np.abs(bx)
            ym = _peak_u_np(cy, ey) / np.abs(by)
            xx = np.clip(xx, -xm, xm)
            xy = np.clip(xy, -ym, ym)
        fx = _mf_np(bx, cx, dx, ex, xx)
        fy = _mf_np(by, cy, dy, ey, xy) + svy
        mz = _mf_np(bz, cz, dz, ez, alpha + shz) + svz
    zero = np.zeros_like(fx)
    return np.where(loaded, fx, zero), np.where(loaded, fy, zero), np.where(loaded, mz, zero)


def peak_slips(coeffs: np.ndarray, fz_n: float) -> tuple[float, float]:
    """Pure-slip peak positions at load ``fz_n``: (slip ratio [1], slip angle [rad]),
    measured from the shifted origin (X = 0), camber zero."""
    fz = fz_n * 1e-3
    a = coeffs[IDX_A : IDX_A + 14]
    b = coeffs[IDX_B : IDX_B + 11]
    cy, dy = a[0], (a[1] * fz + a[2]) * fz
    by = a[3] * math.sin(2.0 * math.atan(fz / a[4])) / (cy * dy)
    cx, dx = b[0], (b[1] * fz + b[2]) * fz
    bx = (b[3] * fz**2 + b[4] * fz) * math.exp(-b[5] * fz) / (cx * dx)
    ex = b[6] * fz**2 + b[7] * fz + b[8]
    ey = a[6] * fz + a[7]
    return _peak_u(cx, ex) / abs(bx) / 100.0, math.radians(_peak_u(cy, ey) / abs(by))
