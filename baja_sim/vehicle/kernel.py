"""Numba kernels of the 12-DOF Baja model: derivatives, RK4 stepping, the run loop.

State vector ``x`` (``N_STATE`` = 23):

====  ===============================================================================
0-2   CoM position in odom X, Y, Z [m]
3-5   ZYX Euler angles roll, pitch, yaw [rad]
6-8   CoM velocity in base_link u, v, w [m/s]
9-11  angular velocity in base_link p, q, r [rad/s]
12-15 wheel travel s_i along body z from full droop (unit fully extended), up positive [m]
16-19 wheel travel rates [m/s]
20-21 front wheel spin FL, FR [rad/s] (rear axle spin is prescribed)
22    distance travelled (horizontal path length) [m]
23    rear axle spin [rad/s] (drive 'torque'; with the prescribed speed it is the input)
24    integral of the driver's speed error [m] (drive 'torque')
25-28 lagged slip ratios per wheel [1] (tyre relaxation on; else unused)
29-32 lagged slip angles per wheel [rad] (tyre relaxation on; else unused)
====  ===============================================================================

Input vector ``u`` (``N_INPUT`` = 6): steering rack [m] (positive left), rear axle spin
[rad/s] (with the torque drive the driver's target: target speed = u[1] x P_REFF), then per
corner either the MR axial force [N] (tension positive, plant 'ideal') or the coil current
[A] (plant 'bouc_wen'). Hysteresis states z and coil currents of the Bouc-Wen plant live
outside ``x`` (``mr`` array: z[4], current[4]) and are advanced after each step (operator
splitting; the z equation is stiff and sub-stepped by its own kernel).

Equations: Kane's method with generalised speeds [v(3), omega(3), s_dot(4)]; the
unsprung masses are point masses moving on their wheel paths in the body's y-z plane
(:func:`wheel_point`: the equivalent swing arm, or the hard-point tables P_TAB), the sprung
body is a rigid body with the seed's inertia about its CoM (principal axes = base_link).
Suspension forces act between body and wheel through the installation ratios (generalised
force = ratio x axial force; the MR damper's end stops likewise); tyre forces act at the
contact point below the wheel centre, which moves with the wheel's rotation (roll centre).
The rear axle is either prescribed (input u[1]) or driven (states 23-24: its spin under the
drive torque, the contact forces' moments and the rolling resistance, the torque reacting
on the body; the driver's PI integral). The slip relaxation states 25-32 follow
d(slip')/dt = max(|V|, floor) / sigma (slip - slip').

Tyres: normal force kt d + ct step(d) d' >= 0 (damping ramped in over the first millimetres
of deflection d, never tensile); PAC89 horizontal forces, their zero-slip offsets faded out
towards standstill. The front wheels spin freely on their axles (state 20-21, the spin about
the axle): the moment of the contact force about the wheel centre along the axle drives the
spin and is not applied to the body, and the rolling resistance is a moment on the wheel.
The rear axle spin is prescribed (the drive train reacts on the body), so there the contact
force, rolling resistance included, acts on the body at the contact point.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from baja_control.control.passive import curve_row
from baja_control.damper.kernels import bw_force, bw_z_step
from baja_sim.road.kernels import height_kernel
from baja_sim.tyre.pac89 import pac89_kernel_offsets, rolling_resistance_kernel

N_STATE = 33
N_INPUT = 6
N_AUX = 96
# states beyond the body, wheels and distance (see the module docstring)
X_RSPIN = 23  # rear axle spin [rad/s]
X_PI = 24  # the driver's speed-error integral [m]
X_KAPPA = 25  # 4 lagged slip ratios [1]
X_ALPHA = 29  # 4 lagged slip angles [rad]

# --- indices into the float parameter vector P (built by baja_sim.vehicle.model.pack)
P_MS, P_IXX, P_IYY, P_IZZ, P_G = 0, 1, 2, 3, 4
P_MU = 5  # 4 unsprung masses
P_IW = 9
P_HX = 10  # 4 hard-point x (body frame, rel. CoM)
P_HY = 14  # 4 hard-point y
P_HZ = 18  # 4 wheel-centre z at full droop (s = 0)
P_RU = 22  # 4 unit installation ratios
P_RM = 26  # 4 MR installation ratios
P_FPRE = 30  # 4 gas preloads [N]
P_L0 = 34  # 4 gas columns [m]
P_NPOLY, P_KRB, P_KBS, P_XON, P_STROKE = 38, 39, 40, 41, 42
P_R0, P_KT, P_CT = 43, 44, 45
P_ARM, P_ACK, P_RACKLIM, P_WB, P_TRACKF = 46, 47, 48, 49, 50
P_VFLOOR, P_DSCALE = 51, 52
P_SSTAT = 53  # 4 static travels
P_MRMODE = 57  # 0 ideal force, 1 Bouc-Wen current
P_TAU = 58  # coil current time constant
P_IMAX = 59
P_TYREH = 60  # 1.0: tyre horizontal forces on; 0.0: off (vertical-only checks)
P_CTRAMP = 61  # tyre deflection at which the vertical damping is fully in [m] (0: no ramp)
P_VOFF = 62  # speed below which the PAC89 zero-slip offsets fade out [m/s] (0: no fade)
P_ROADN = 63  # 1.0: tyre normal force along the road (envelope) normal; 0.0: vertical
# suspension kinematics per corner (equivalent swing arm in the body's y-z plane, see
# wheel_point); all zero: the prismatic slide along body z
P_KTH = 64  # 4 swing-arm rotation per wheel travel d(theta)/ds [rad/m], signed by side (0: no arm)
P_ICY = 68  # 4 instant centre y in base_link [m] (used where P_KTH != 0)
P_ICZ = 72  # 4 instant centre z in base_link [m]
P_SLANT = 76  # 4 lateral per vertical travel of a straight slide (used where P_KTH == 0) [1]
P_RUG = 80  # 4 unit installation-ratio gradient d(ratio)/ds [1/m] (P_RU: ratio at static)
P_RMG = 84  # 4 MR installation-ratio gradient [1/m] (P_RM: ratio at static)
# hard-point kinematics (baja_sim.vehicle.hardpoints), tabulated over the travel s per corner
P_KINTAB = 88  # 1.0: wheel path, camber, toe and installation from the tables below
P_MRSTOP = 89  # 1.0: the MR damper's stroke ends in stops
P_MRSTROKE = 90  # MR stroke [m]
P_KMRSTOP = 91  # MR stop stiffness [N/m]
P_MRSTOPR = 92  # MR stop progression depth [m]
P_MCSTAT = 93  # 4 MR compression from full extension at static [m]
P_KS0 = 97  # 4 table: first travel [m]
P_KDS = 101  # 4 table: travel step [m]
P_RCSTAT = 105  # 4 static kinematic roll-centre height above the ground [m] (information)
P_DRIVE = 109  # 0.0 prescribed rear axle speed; 1.0 torque source behind the PI speed controller
P_PMAX = 110  # drive power at the axle, engine power x efficiency [W]
P_TMAX = 111  # axle torque limit [N m]
P_IAXLE = 112  # rear axle spin inertia (wheels + reflected driveline) [kg m^2]
P_KPV = 113  # driver's proportional gain [N s/m]
P_KIV = 114  # driver's integral gain [N/m]
P_REFF = 115  # rear effective rolling radius at rest [m] (spin program -> target speed)
P_RELAX = 116  # 1.0: slip relaxation on
P_SIGX = 117  # longitudinal relaxation length [m]
P_SIGY = 118  # lateral relaxation length [m]
P_TAB = 119  # 4 x KT_N x N_KNOT table values (corner-major, then field, then knot)
N_KNOT = 65
# table fields (signed for the corner's side in base_link, see model.pack_hard_points)
KT_Y, KT_DY, KT_DDY = 0, 1, 2  # wheel-centre y [m], dy/ds [1], d2y/ds2 [1/m]
KT_TH, KT_DTH = 3, 4  # rotation about body x [rad], d/ds [rad/m]
KT_XU, KT_RU = 5, 6  # unit compression from full extension [m], ratio [1]
KT_XM, KT_RM = 7, 8  # MR compression from full extension [m], ratio [1]
KT_TOE = 9  # rotation about body z (bump steer) [rad]
KT_N = 10
N_PARAM = P_TAB + 4 * KT_N * N_KNOT

# --- aux output layout (one sample)
A_ACC = 0  # 3 body accel (kinematic, base_link)
A_ALPHA = 3  # 3 angular accel
A_WVEL = 6  # 4 wheel-centre vertical velocity (world)
A_WACC = 10  # 4 wheel-centre vertical acceleration (world)
A_STROKE = 14  # 4 MR damper stroke rel. static, extension positive
A_SVEL = 18  # 4 MR damper stroke velocity
A_FMR = 22  # 4 MR axial force
A_FPASS = 26  # 4 passive axial force
A_FSPR = 30  # 4 spring axial force
A_FZ = 34  # 4
A_FY = 38  # 4
A_FX = 42  # 4
A_CONTACT = 46  # 4 1.0 while the tyre touches the road (deflection > 0), else 0.0
A_ZROAD = 50  # 4
A_RACK = 54
A_DELTA = 55  # 4
A_SPIN = 59  # 4
A_BODYVZ = 63  # 4 world-vertical velocity of the body above each wheel
A_TRAVEL = 67  # 4 wheel travel rel. static (up positive)
A_UNIT_STROKE = 71  # 4 unit compression from full extension
A_DEFL = 75  # 4 tyre deflection [m] (> 0: touching the road)
A_DRIVE_T = 79  # rear axle drive torque [N m] (prescribed speed: what the road takes)
A_DRIVE_P = 80  # drive power at the axle, torque x axle spin [W]
A_DRIVE_F = 81  # drive torque over the rear rolling radius at rest [N]


@njit(cache=True)
def _rot(phi, theta, psi, A):
    """Body -> world rotation matrix, ZYX Euler."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    A[0, 0] = cp * ct
    A[0, 1] = cp * st * sf - sp * cf
    A[0, 2] = cp * st * cf + sp * sf
    A[1, 0] = sp * ct
    A[1, 1] = sp * st * sf + cp * cf
    A[1, 2] = sp * st * cf - cp * sf
    A[2, 0] = -st
    A[2, 1] = ct * sf
    A[2, 2] = ct * cf
    return sf, cf, ct


@njit(cache=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True, inline="always")
def wheel_point(i, si, P):
    """Kinematics of corner ``i``'s wheel centre at travel ``si`` (from full droop) [m]:
    (ry, rz, ey, ez, cy, cz, theta) with the centre at (P_HX, ry, rz) in base_link, its
    path tangent e = d rho / ds = (0, ey, ez), the path curvature (0, cy, cz) = de/ds and
    the wheel's rotation theta about body x (camber change, right-handed) [rad].

    Equivalent swing arm (double wishbones by their instant centre IC, in the y-z plane):
    the wheel turns about IC by theta = P_KTH (s - s_static), so the contact point moves
    sideways by h_IC / L per unit of travel (the roll centre) and the camber changes by
    theta. P_KTH = 0: a straight slide, lateral P_SLANT per unit of vertical travel
    (P_SLANT = 0: the prismatic slide along body z, roll centre on the ground)."""
    if P[P_KINTAB] > 0.5:
        k, w = _knot(i, si, P)
        return (
            _tab(P, i, KT_Y, k, w),
            P[P_HZ + i] + si,
            _tab(P, i, KT_DY, k, w),
            1.0,
            _tab(P, i, KT_DDY, k, w),
            0.0,
            _tab(P, i, KT_TH, k, w),
        )
    kth = P[P_KTH + i]
    ds_ = si - P[P_SSTAT + i]
    if kth == 0.0:
        slant = P[P_SLANT + i]
        return P[P_HY + i] + slant * ds_, P[P_HZ + i] + si, slant, 1.0, 0.0, 0.0, 0.0
    icy, icz = P[P_ICY + i], P[P_ICZ + i]
    rwy = P[P_HY + i] - icy
    rwz = P[P_HZ + i] + P[P_SSTAT + i] - icz
    th = kth * ds_
    c, sn = math.cos(th), math.sin(th)
    py = c * rwy - sn * rwz
    pz = sn * rwy + c * rwz
    return icy + py, icz + pz, -kth * pz, kth * py, -kth * kth * py, -kth * kth * pz, th


@njit(cache=True, inline="always")
def _knot(i, si, P):
    """(knot index, weight) of travel ``si`` in corner ``i``'s table; linear extrapolation
    beyond either end (the weight leaves [0, 1])."""
    xk = (si - P[P_KS0 + i]) / P[P_KDS + i]
    k = int(math.floor(xk))
    k = min(max(k, 0), N_KNOT - 2)
    return k, xk - k


@njit(cache=True, inline="always")
def _tab(P, i, field, k, w):
    base = P_TAB + (i * KT_N + field) * N_KNOT + k
    return P[base] * (1.0 - w) + P[base + 1] * w


@njit(cache=True, inline="always")
def swing_rate(i, si, P):
    """The wheel's rotation about body x per unit travel, d(theta)/ds [rad/m]."""
    if P[P_KINTAB] > 0.5:
        k, w = _knot(i, si, P)
        return _tab(P, i, KT_DTH, k, w)
    return P[P_KTH + i]


@njit(cache=True, inline="always")
def bump_steer(i, si, P):
    """The wheel's kinematic rotation about body z at travel ``si`` (positive left) [rad]."""
    if P[P_KINTAB] > 0.5:
        k, w = _knot(i, si, P)
        return _tab(P, i, KT_TOE, k, w)
    return 0.0


@njit(cache=True, inline="always")
def mr_stop_force(xm, P, i):
    """Axial force of the MR damper's end stops [N], compression-resisting positive (as the
    gas spring), at MR stroke ``xm`` from static (extension positive): k d (1 + (d / range)^2)
    beyond either end of the stroke, 0 inside it or with P_MRSTOP off."""
    if P[P_MRSTOP] < 0.5:
        return 0.0
    comp = P[P_MCSTAT + i] - xm
    k, r = P[P_KMRSTOP], P[P_MRSTOPR]
    if comp < 0.0:
        d = -comp
        return -k * d * (1.0 + (d / r) ** 2)
    d = comp - P[P_MRSTROKE]
    if d > 0.0:
        return k * d * (1.0 + (d / r) ** 2)
    return 0.0


@njit(cache=True, inline="always")
def installation(i, si, P):
    """(unit ratio, unit compression from full extension [m], MR ratio, MR stroke from
    static, extension positive [m]) at travel ``si``: ratio(s) = ratio_static + gradient
    (s - s_static), compression = its integral from full droop."""
    if P[P_KINTAB] > 0.5:
        k, w = _knot(i, si, P)
        return (
            _tab(P, i, KT_RU, k, w),
            _tab(P, i, KT_XU, k, w),
            _tab(P, i, KT_RM, k, w),
            P[P_MCSTAT + i] - _tab(P, i, KT_XM, k, w),
        )
    ds_ = si - P[P_SSTAT + i]
    gu = P[P_RUG + i]
    gm = P[P_RMG + i]
    ru = P[P_RU + i] + gu * ds_
    rm = P[P_RM + i] + gm * ds_
    xu = P[P_RU + i] * si + gu * (0.5 * si * si - P[P_SSTAT + i] * si)
    xm = -(P[P_RM + i] * ds_ + 0.5 * gm * ds_ * ds_)
    return ru, xu, rm, xm


@njit(cache=True, inline="always")
def corner_kinematics(i, si, P):
    """Everything the derivatives read of corner ``i``'s kinematics at travel ``si`` [m], in one
    call: (ry, rz, ey, ez, cy, cz, theta) of :func:`wheel_point`, the swing rate of
    :func:`swing_rate`, the toe of :func:`bump_steer` and (ru, xu, rm, xm) of
    :func:`installation`, with the same arithmetic (the same bits; test/unit/vehicle holds
    them equal), the hard-point tables' knot and weight found once instead of four times."""
    if P[P_KINTAB] > 0.5:
        k, w = _knot(i, si, P)
        return (
            _tab(P, i, KT_Y, k, w),
            P[P_HZ + i] + si,
            _tab(P, i, KT_DY, k, w),
            1.0,
            _tab(P, i, KT_DDY, k, w),
            0.0,
            _tab(P, i, KT_TH, k, w),
            _tab(P, i, KT_DTH, k, w),
            _tab(P, i, KT_TOE, k, w),
            _tab(P, i, KT_RU, k, w),
            _tab(P, i, KT_XU, k, w),
            _tab(P, i, KT_RM, k, w),
            P[P_MCSTAT + i] - _tab(P, i, KT_XM, k, w),
        )
    ry, rz, ey, ez, cy, cz, th = wheel_point(i, si, P)
    ru, xu, rm, xm = installation(i, si, P)
    return ry, rz, ey, ez, cy, cz, th, P[P_KTH + i], 0.0, ru, xu, rm, xm


@njit(cache=True, inline="always")
def wheel_centre_velocity_body(uu, vv, ww, wrx, wry, wrz, sd, ey, ez):
    """Wheel-centre velocity in body axes [m/s]: the body's velocity at the centre (``w x rho``
    = (wrx, wry, wrz)) plus the travel rate ``sd`` along the path tangent (0, ey, ez)."""
    return uu + wrx, vv + wry + sd * ey, ww + wrz + sd * ez


@njit(cache=True, inline="always")
def body_point_vertical_velocity(i, x, P, A):
    """World-vertical velocity [m/s] of the body point above corner ``i``'s wheel at its static
    height (what the controllers call the body velocity zs at the corner)."""
    zs = P[P_HZ + i] + P[P_SSTAT + i]
    bwx, bwy, bwz = _cross(x[9], x[10], x[11], P[P_HX + i], P[P_HY + i], zs)
    return A[2, 0] * (x[6] + bwx) + A[2, 1] * (x[7] + bwy) + A[2, 2] * (x[8] + bwz)


@njit(cache=True, inline="always")
def cubic_step(x, x1):
    """0 for x <= 0, 1 for x >= x1, 3 u^2 - 2 u^3 (u = x / x1) between: the smooth ramp of
    MSC Adams' STEP function (also inside its IMPACT contact damping). x1 <= 0: 1."""
    if x1 <= 0.0 or x >= x1:
        return 1.0
    if x <= 0.0:
        return 0.0
    u = x / x1
    return u * u * (3.0 - 2.0 * u)


@njit(cache=True)
def gas_spring_force(x, fpre, l0, npoly, krb, kbs, xon, stroke):
    """Axial force of the gas spring unit [N], compression-resisting positive.

    x: unit compression from full extension [m]. Polytropic column (seed eq. 57-58 preload)
    for x >= 0, rebound stop for x < 0, progressive bump stop beyond ``xon``.
    """
    if x < 0.0:
        return fpre + krb * x
    xc = x
    lim = 0.95 * l0
    if xc < lim:
        ratio = l0 / (l0 - xc)
        f = fpre * (ratio if npoly == 1.0 else ratio**npoly)
    else:  # beyond 95 % of the column: linear continuation (never reached in use)
        f0 = fpre * (l0 / (l0 - lim)) ** npoly
        f = f0 + f0 * npoly / (l0 - lim) * (xc - lim)
    if x > xon:
        d = x - xon
        ds = stroke - xon
        f += kbs * d * (1.0 + (d / ds) ** 2)
    return f


@njit(cache=True, inline="always")
def road_at(z, side, s0, ds, s):
    """(height [m], slope dz/ds [1]) of track ``side`` of the (2, N) road ``z`` at ``s`` [m]:
    the same arithmetic as baja_sim.road.kernels.height_kernel and slope_kernel (linear
    interpolation, clamped; slope 0 outside), read in place without a row view."""
    x = (s - s0) / ds
    n = z.shape[1]
    if x <= 0.0:
        return z[side, 0], 0.0
    if x >= n - 1:
        return z[side, n - 1], 0.0
    i = int(x)
    w = x - i
    return z[side, i] * (1.0 - w) + z[side, i + 1] * w, (z[side, i + 1] - z[side, i]) / ds


@njit(cache=True)
def road_wheel_angles(rack, P):
    """(left, right) road-wheel angles [rad] for rack displacement [m], positive left.

    Mean angle = rack / steering arm; Ackermann: the inner wheel turns more, by the fraction
    P_ACK of the geometric Ackermann difference for the wheelbase and front track.
    """
    lim = P[P_RACKLIM]
    r = min(max(rack, -lim), lim)
    d = r / P[P_ARM]
    if abs(d) < 1e-9:
        return d, d
    L = P[P_WB]
    t = P[P_TRACKF]
    # geometric Ackermann about the turn centre of the mean angle
    R = L / math.tan(abs(d))
    inner = math.atan(L / (R - 0.5 * t))
    outer = math.atan(L / (R + 0.5 * t))
    k = P[P_ACK]
    di = abs(d) + k * (inner - abs(d))
    do = abs(d) + k * (outer - abs(d))
    if d > 0.0:  # left turn: left wheel is inner
        return di, do
    return -do, -di


# --- bundles: the kernel's inputs travel as three named tuples instead of 20 positional arrays
#: The vehicle's constant arrays: P (N_PARAM,), damper table dv (n,) and dfc (4, n), PAC89
#: coefficients, Bouc-Wen levels (n_levels,) and table (n_levels, 8).
Vehicle = namedtuple("Vehicle", ("P", "dv", "dfc", "tyre", "bw_levels", "bw_table"))
#: The road as the kernel takes it: (2, N) left/right or (4, N) per-corner [FL, FR, RL, RR] effective
#: heights, first station s0, step ds.
Road = namedtuple("Road", ("z", "s0", "ds"))
#: Work arrays of one derivative evaluation: rotation A (3, 3), mass matrix M (10, 10), rhs b (10,).
Work = namedtuple("Work", ("A", "M", "b"))


@njit(cache=True)
def new_work():
    return Work(np.empty((3, 3)), np.empty((10, 10)), np.empty(10))


@njit(cache=True)
def _solve(M, b, n):
    """Gaussian elimination with partial pivoting, in place; returns b as the solution."""
    for k in range(n):
        p = k
        mx = abs(M[k, k])
        for i in range(k + 1, n):
            if abs(M[i, k]) > mx:
                mx = abs(M[i, k])
                p = i
        if p != k:
            for j in range(n):
                tmp = M[k, j]
                M[k, j] = M[p, j]
                M[p, j] = tmp
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        piv = M[k, k]
        for i in range(k + 1, n):
            f = M[i, k] / piv
            if f != 0.0:
                for j in range(k, n):
                    M[i, j] -= f * M[k, j]
                b[i] -= f * b[k]
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, n):
            s -= M[k, j] * b[j]
        b[k] = s / M[k, k]
    return b


@njit(cache=True)
def derivatives(t, x, u, P, dv, dfc, tyre, road, road_s0, road_ds, mr, bw_levels, bw_table, dx, aux, want_aux):
    """dx/dt of the 12-DOF model (writes ``dx``); fills ``aux`` if ``want_aux``.

    ``dfc`` (4, n): passive damper force table per corner; ``road`` (2, N) left/right or (4, N) per-corner
    effective (enveloped) road heights; ``mr`` (8,) Bouc-Wen z and coil currents.
    """
    eval_derivatives(
        t,
        x,
        u,
        Vehicle(P, dv, dfc, tyre, bw_levels, bw_table),
        Road(road, road_s0, road_ds),
        mr,
        dx,
        aux,
        want_aux,
        new_work(),
    )


@njit(cache=True, inline="always")
def _body_rows(x, P, A, M, b):
    """Body part of the mass matrix and the right-hand side: total mass on the v rows, the
    sprung inertia on the omega rows, gravity on all masses, the sprung body's bias terms.
    Returns omega x v and the gravity direction in the body frame."""
    uu, vv, ww = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    g = P[P_G]
    ms = P[P_MS]
    # gravity direction in body frame: A^T (0, 0, -1)
    gbx, gby, gbz = -A[2, 0], -A[2, 1], -A[2, 2]
    M[:, :] = 0.0
    b[:] = 0.0
    mtot = ms
    for i in range(4):
        mtot += P[P_MU + i]
    for k in range(3):
        M[k, k] = mtot
    M[3, 3] = P[P_IXX]
    M[4, 4] = P[P_IYY]
    M[5, 5] = P[P_IZZ]
    wvx, wvy, wvz = _cross(p, q, r, uu, vv, ww)
    b[0] = mtot * g * gbx - ms * wvx
    b[1] = mtot * g * gby - ms * wvy
    b[2] = mtot * g * gbz - ms * wvz
    # omega-row base: - omega x I omega
    Ix, Iy, Iz = P[P_IXX], P[P_IYY], P[P_IZZ]
    gx, gy, gz = _cross(p, q, r, Ix * p, Iy * q, Iz * r)
    b[3] = -gx
    b[4] = -gy
    b[5] = -gz
    return wvx, wvy, wvz, gbx, gby, gbz


@njit(cache=True, inline="always")
def _wheel_mass_rows(j, mu, rx, ry, rz, ey, ez, cy, cz, sd, p, q, r, g, wvx, wvy, wvz, gbx, gby, gbz, M, b):
    """Mass-matrix blocks and bias of the unsprung point mass ``mu`` at rho = (rx, ry, rz)
    moving along e = (0, ey, ez) with curvature (0, cy, cz) (generalised speed row/column
    ``j``; the prismatic slide is e = e_z, no curvature). Returns omega x rho."""
    # [rho]x = [[0,-rz,ry],[rz,0,-rx],[-ry,rx,0]]; M_v,omega = -m [rho]x
    M[0, 4] += mu * rz
    M[0, 5] += -mu * ry
    M[1, 3] += -mu * rz
    M[1, 5] += mu * rx
    M[2, 3] += mu * ry
    M[2, 4] += -mu * rx
    # M_omega,v = m [rho]x
    M[4, 0] += mu * rz
    M[5, 0] += -mu * ry
    M[3, 1] += -mu * rz
    M[5, 1] += mu * rx
    M[3, 2] += mu * ry
    M[4, 2] += -mu * rx
    # M_omega,omega += -m [rho]x^2 = m (|rho|^2 I - rho rho^T)
    rr = rx * rx + ry * ry + rz * rz
    M[3, 3] += mu * (rr - rx * rx)
    M[4, 4] += mu * (rr - ry * ry)
    M[5, 5] += mu * (rr - rz * rz)
    M[3, 4] += -mu * rx * ry
    M[4, 3] += -mu * rx * ry
    M[3, 5] += -mu * rx * rz
    M[5, 3] += -mu * rx * rz
    M[4, 5] += -mu * ry * rz
    M[5, 4] += -mu * ry * rz
    # wheel coupling: e and rho x e = (ry ez - rz ey, -rx ez, rx ey)
    M[1, j] = mu * ey
    M[j, 1] = mu * ey
    M[2, j] = mu * ez
    M[j, 2] = mu * ez
    M[3, j] = mu * (ry * ez - rz * ey)
    M[j, 3] = mu * (ry * ez - rz * ey)
    M[4, j] = -mu * rx * ez
    M[j, 4] = -mu * rx * ez
    M[5, j] = mu * rx * ey
    M[j, 5] = mu * rx * ey
    M[j, j] = mu * (ey * ey + ez * ez)
    # bias acceleration of the point: w x v + w x (w x rho) + 2 w x (sd e) + sd^2 de/ds
    wrx, wry, wrz = _cross(p, q, r, rx, ry, rz)
    wwx, wwy, wwz = _cross(p, q, r, wrx, wry, wrz)
    cx_, cy_, cz_ = _cross(p, q, r, 0.0, 2.0 * sd * ey, 2.0 * sd * ez)
    bx_ = wvx + wwx + cx_
    by_ = wvy + wwy + cy_ + sd * sd * cy
    bz_ = wvz + wwz + cz_ + sd * sd * cz
    b[0] -= mu * bx_
    b[1] -= mu * by_
    b[2] -= mu * bz_
    tx, ty, tz = _cross(rx, ry, rz, mu * (g * gbx - bx_), mu * (g * gby - by_), mu * (g * gbz - bz_))
    b[3] += tx
    b[4] += ty
    b[5] += tz
    b[j] += mu * (ey * (g * gby - by_) + ez * (g * gbz - bz_))
    return wrx, wry, wrz


@njit(cache=True, inline="always")
def _suspension(i, ru, xu, rm, xm, sd, u, P, dv, dfc, mr, bw_levels, bw_table):
    """Forces of corner ``i``'s spring-damper unit and MR damper at travel rate ``sd``, with
    the installation (ru, xu, rm, xm) of :func:`installation` at its travel.

    Returns (spring axial force [N], passive damper axial force [N], MR axial force [N],
    unit compression [m], MR extension rate [m/s], generalised force on s_i [N], MR
    stroke from static [m])."""
    fsp = gas_spring_force(xu, P[P_FPRE + i], P[P_L0 + i], P[P_NPOLY], P[P_KRB], P[P_KBS], P[P_XON], P[P_STROKE])
    vext_u = -ru * sd
    fpass = P[P_DSCALE] * curve_row(vext_u, dv, dfc, i)
    vext_m = -rm * sd
    if P[P_MRMODE] < 0.5:
        fmr = u[2 + i]
    else:
        fmr = bw_force(xm, vext_m, mr[i], mr[4 + i], bw_levels, bw_table)
    fstop = mr_stop_force(xm, P, i)
    return fsp, fpass, fmr, xu, vext_m, -ru * fsp + ru * fpass + rm * fmr - rm * fstop, xm


@njit(cache=True, inline="always")
def _wheel_heading(a00, a01, a10, a11, a20, a21, delta):
    """Unit heading (hx, hy) of a wheel steered by ``delta`` projected on the ground, the
    ground-plane lateral (lx, ly) = (-hy, hx) and (cos, sin) of the steer angle."""
    if delta == 0.0:  # rear wheels, and the fronts when straight: cos 0 = 1, sin 0 = 0 exactly
        cd, sdl = 1.0, 0.0
    else:
        cd, sdl = math.cos(delta), math.sin(delta)
    hx = a00 * cd + a01 * sdl
    hy = a10 * cd + a11 * sdl
    hn = math.sqrt(hx * hx + hy * hy)
    hx /= hn
    hy /= hn
    return hx, hy, -hy, hx, cd, sdl


@njit(cache=True, inline="always")
def _camber(a20, a21, a22, cd, sdl, cth, sth):
    """Camber [rad] (top leaning to +y positive) from the world z component of the wheel
    axis (left) (-sin steer, cos steer cos theta, cos steer sin theta) in base_link, theta
    the wheel's kinematic rotation about body x."""
    lwz = a20 * (-sdl) + a21 * cd * cth + a22 * cd * sth
    return -math.asin(min(max(lwz, -1.0), 1.0))


@njit(cache=True, inline="always")
def tyre_normal_force(defl, ddefl, kt, ct, ramp):
    """Normal tyre force [N] >= 0 at deflection ``defl`` [m] and its rate ``ddefl`` [m/s].

    kt defl + ct step(defl) ddefl, floored at 0 (a tyre cannot pull on the road), 0 when
    lifted off. The damping is ramped in over the first ``ramp`` metres of deflection with
    a cubic step (the treatment of MSC Adams' IMPACT contact: no damping force at zero
    penetration, so none that jumps in at touch-down or holds the tyre to the road at
    lift-off); ramp = 0 applies the full damping from the first contact."""
    if not defl > 0.0:
        return 0.0
    fz = kt * defl + ct * cubic_step(defl, ramp) * ddefl
    return fz if fz > 0.0 else 0.0


@njit(cache=True, inline="always")
def _tyre_forces(
    side,
    defl,
    ddefl,
    vlong,
    vlat,
    spin,
    a20,
    a21,
    a22,
    cd,
    sdl,
    cth,
    sth,
    kt,
    ct,
    ramp,
    r0,
    vfloor,
    voff,
    th,
    tyre,
    lag,
    kappa_l,
    alpha_l,
):
    """Tyre forces at one contact: (Fz, Fx, Fy, Mz, F_rr, kappa, alpha) [N, N m, 1, rad],
    horizontal forces scaled by P_TYREH. ``defl`` deflection [m] (> 0 in contact), ``ddefl``
    its rate [m/s]; contact-point velocities along the wheel heading and lateral [m/s];
    a20..a22 (rotation entries), cd, sdl (cos, sin of steer), cth, sth (of the kinematic
    rotation) the camber. F_rr: rolling resistance as the equivalent force at the contact
    [N] (its moment about the axle is F_rr R_loaded). kappa, alpha: the kinematic slips;
    with ``lag`` the forces take the relaxed slips ``kappa_l``, ``alpha_l`` instead."""
    fz = tyre_normal_force(defl, ddefl, kt, ct, ramp)
    fx = 0.0
    fy = 0.0
    mz = 0.0
    frr = 0.0
    d = defl if defl > 0.0 else 0.0
    reff = r0 - d / 3.0
    vref = max(abs(vlong), vfloor)
    kappa = (spin * reff - vlong) / vref
    alpha = math.atan2(-vlat, vref)
    if fz > 0.0:
        ku = kappa_l if lag else kappa
        au = alpha_l if lag else alpha
        camber = _camber(a20, a21, a22, cd, sdl, cth, sth)
        # the fit's zero-slip offsets fade out towards standstill (a car at rest feels none)
        w = cubic_step(abs(vlong), voff)
        if side == 0:
            fx, fy, mz = pac89_kernel_offsets(tyre, fz, ku, au, camber, w)
        else:  # right-hand tyre: mirrored property file (ADAMS TYRESIDE), so the
            # ply-steer/conicity offsets of left and right cancel when driving straight
            fx, fy, mz = pac89_kernel_offsets(tyre, fz, ku, -au, -camber, w)
            fy = -fy
            mz = -mz
        frr = th * rolling_resistance_kernel(tyre, fz, vlong, 0.5)
        fx *= th
        fy *= th
        mz *= th
    return fz, fx, fy, mz, frr, kappa, alpha


@njit(cache=True, inline="always")
def _apply_contact(
    j,
    A,
    rx,
    ry,
    rz,
    rload,
    fxt,
    fy,
    fz,
    mz,
    hx,
    hy,
    lx,
    ly,
    nx,
    nz,
    free_axle_x,
    free_axle_y,
    free_axle_z,
    ey,
    ez,
    kth,
    b,
):
    """Add the tyre force (world fxt h + fy l + fz n at the contact point, rload below the
    wheel centre; n = (nx, 0, nz) the normal) and the aligning moment mz about world z to
    the body and wheel rows.

    A wheel that spins freely on its axle (front wheels: body-frame axle (free_axle_x,
    free_axle_y, 0), else (0, 0)) passes the moment of the contact force about its centre
    along the axle to its own spin, not to the body: that component is left out of the
    body's moment and returned (N m) for the spin equation (Kane: the spin speed's partial
    angular velocity is the axle). On the travel row the force acts through the contact
    point's partial velocity e + kth e_x x d (the wheel turning with its swing arm)."""
    fwx = fxt * hx + fy * lx + fz * nx
    fwy = fxt * hy + fy * ly
    fwz = fz * nz
    fbx = A[0, 0] * fwx + A[1, 0] * fwy + A[2, 0] * fwz
    fby = A[0, 1] * fwx + A[1, 1] * fwy + A[2, 1] * fwz
    fbz = A[0, 2] * fwx + A[1, 2] * fwy + A[2, 2] * fwz
    mbx = A[2, 0] * mz
    mby = A[2, 1] * mz
    mbz = A[2, 2] * mz
    # contact point in body frame: rho + d, d = A^T (0, 0, -rload)
    dx_, dy_, dz_ = -A[2, 0] * rload, -A[2, 1] * rload, -A[2, 2] * rload
    rcx = rx + dx_
    rcy = ry + dy_
    rcz = rz + dz_
    b[0] += fbx
    b[1] += fby
    b[2] += fbz
    tx, ty, tz = _cross(rcx, rcy, rcz, fbx, fby, fbz)
    spin_moment = 0.0
    if free_axle_x != 0.0 or free_axle_y != 0.0:
        mdx, mdy, mdz = _cross(dx_, dy_, dz_, fbx, fby, fbz)
        spin_moment = mdx * free_axle_x + mdy * free_axle_y + mdz * free_axle_z
        tx -= spin_moment * free_axle_x
        ty -= spin_moment * free_axle_y
        tz -= spin_moment * free_axle_z
    b[3] += tx + mbx
    b[4] += ty + mby
    b[5] += tz + mbz
    # e_x x d = (0, -dz, dy)
    b[j] += fby * (ey - kth * dz_) + fbz * (ez + kth * dy_)
    return spin_moment


@njit(cache=True, inline="always")
def _solve_accelerations(M, b):
    """Generalised accelerations (10,) from M acc = b. The wheel DOFs are coupled only to
    the body (M[j, k] = 0 between wheels): eliminate them (Schur complement), solve the 6x6
    body system, back-substitute the wheels. Overwrites M and b; the result lives in b."""
    for j in range(6, 10):
        mj = M[j, j]
        for r_ in range(6):
            cr = M[r_, j] / mj
            if cr != 0.0:
                for c_ in range(6):
                    M[r_, c_] -= cr * M[j, c_]
                b[r_] -= cr * b[j]
    acc = _solve(M, b, 6)
    for j in range(6, 10):
        sacc = b[j]
        for c_ in range(6):
            sacc -= M[j, c_] * acc[c_]
        acc[j] = sacc / M[j, j]
    return acc


@njit(cache=True, inline="always")
def _kinematics(x, A, sf, cf, ct_, acc, spin_fl_dot, spin_fr_dot, dx):
    """dx from the generalised accelerations and the position kinematics; sf, cf, ct_:
    sin and cos of roll, cos of pitch (as :func:`_rot` computed them)."""
    uu, vv, ww = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    dx[0] = A[0, 0] * uu + A[0, 1] * vv + A[0, 2] * ww
    dx[1] = A[1, 0] * uu + A[1, 1] * vv + A[1, 2] * ww
    dx[2] = A[2, 0] * uu + A[2, 1] * vv + A[2, 2] * ww
    tt = math.tan(x[4])
    dx[3] = p + (q * sf + r * cf) * tt
    dx[4] = q * cf - r * sf
    dx[5] = (q * sf + r * cf) / ct_
    for k in range(6):
        dx[6 + k] = acc[k]
    for i in range(4):
        dx[12 + i] = x[16 + i]
        dx[16 + i] = acc[6 + i]
    dx[20] = spin_fl_dot
    dx[21] = spin_fr_dot
    dx[22] = math.sqrt(dx[0] * dx[0] + dx[1] * dx[1])


@njit(cache=True, inline="always")
def _aux_accelerations(x, P, A, acc, wvx, wvy, wvz, aux):
    """Body and wheel-centre accelerations into ``aux`` (after the solve)."""
    p, q, r = x[9], x[10], x[11]
    aux[A_ACC] = acc[0] + wvx
    aux[A_ACC + 1] = acc[1] + wvy
    aux[A_ACC + 2] = acc[2] + wvz
    aux[A_ALPHA] = acc[3]
    aux[A_ALPHA + 1] = acc[4]
    aux[A_ALPHA + 2] = acc[5]
    for i in range(4):
        rx = P[P_HX + i]
        ry, rz, ey, ez, cy, cz, _theta = wheel_point(i, x[12 + i], P)
        sd = x[16 + i]
        ax = acc[0] + wvx
        ay = acc[1] + wvy
        az = acc[2] + wvz
        t1x, t1y, t1z = _cross(acc[3], acc[4], acc[5], rx, ry, rz)
        wrx, wry, wrz = _cross(p, q, r, rx, ry, rz)
        wwx, wwy, wwz = _cross(p, q, r, wrx, wry, wrz)
        cx_, cy_, cz_ = _cross(p, q, r, 0.0, 2.0 * sd * ey, 2.0 * sd * ez)
        ax += t1x + wwx + cx_
        ay += t1y + wwy + cy_ + acc[6 + i] * ey + sd * sd * cy
        az += t1z + wwz + cz_ + acc[6 + i] * ez + sd * sd * cz
        aux[A_WACC + i] = A[2, 0] * ax + A[2, 1] * ay + A[2, 2] * az


@njit(cache=True, inline="always")
def drive_limit(spin, P):
    """The axle torque the engine can give at axle spin ``spin`` [rad/s]: the torque limit,
    and above the corner speed the power limit eta P / spin [N m]."""
    tmax = P[P_TMAX]
    if spin > 0.0 and tmax * spin > P[P_PMAX]:
        return P[P_PMAX] / spin
    return tmax


@njit(cache=True, inline="always")
def drive_torque(x, u, P):
    """The driver's PI speed controller on the target speed u[1] x rear effective radius
    [N m]: drive force kp e + ki int(e) at the rear radius, within [0, drive_limit] (the
    centrifugal clutch passes no engine braking; the car has no brakes in these runs)."""
    err = u[1] * P[P_REFF] - x[6]
    t = (P[P_KPV] * err + P[P_KIV] * x[X_PI]) * P[P_REFF]
    lim = drive_limit(x[X_RSPIN], P)
    if t > lim:
        return lim
    if t < 0.0:
        return 0.0
    return t


@njit(cache=True, inline="always")
def _speed_error_rate(x, u, P, drive_t):
    """d/dt of the speed-error integral: the error, except while the torque is saturated
    and the error would push it further (conditional integration, no wind-up)."""
    err = u[1] * P[P_REFF] - x[6]
    if err > 0.0 and drive_t >= drive_limit(x[X_RSPIN], P) * (1.0 - 1e-9):
        return 0.0
    if err < 0.0 and drive_t <= 0.0:
        return 0.0
    return err


# ``_nrt=False`` (numba's flag for compiling without its reference-counting runtime) on the
# hot path: profiling a 20 s ride (perf) showed the atomic NRT_incref / NRT_decref of the
# arrays handed between the helpers taking 26-40 % of the kernel's time. These functions
# allocate nothing and every array they touch is owned by the caller for the whole call, so
# the counts are not needed. The allocating wrappers (derivatives, integrate) keep the runtime.
@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # _nrt is private: numba's stubs lack it
def eval_derivatives(t, x, u, veh, road, mr, dx, aux, want_aux, work):
    """dx/dt of the 12-DOF model (writes ``dx``); fills ``aux`` if ``want_aux``.

    ``veh``: :data:`Vehicle`; ``road``: :data:`Road`; ``mr`` (8,) Bouc-Wen z and coil
    currents; ``work``: :data:`Work` (see :func:`new_work`).
    """
    P = veh.P
    A, M, b = work.A, work.M, work.b
    sf, cf, ct_ = _rot(x[3], x[4], x[5], A)
    wvx, wvy, wvz, gbx, gby, gbz = _body_rows(x, P, A, M, b)
    uu, vv, ww = x[6], x[7], x[8]
    p, q, r = x[9], x[10], x[11]
    g = P[P_G]
    rack = u[0]
    d_left, d_right = road_wheel_angles(rack, P)
    r0 = P[P_R0]
    kt, ct, vfloor, th = P[P_KT], P[P_CT], P[P_VFLOOR], P[P_TYREH]
    ramp, voff, along_normal = P[P_CTRAMP], P[P_VOFF], P[P_ROADN] > 0.5
    spin_fl_dot = 0.0
    spin_fr_dot = 0.0
    torque_drive = P[P_DRIVE] > 0.5
    lag = P[P_RELAX] > 0.5
    rear_moment = 0.0
    drive_t = 0.0
    if torque_drive:
        drive_t = drive_torque(x, u, P)
    for i in range(4):
        j = 6 + i
        rx = P[P_HX + i]
        si = x[12 + i]
        sd = x[16 + i]
        ry, rz, ey, ez, cy, cz, theta, kth, toe, ru, xu, rm, xm = corner_kinematics(i, si, P)
        wrx, wry, wrz = _wheel_mass_rows(
            j, P[P_MU + i], rx, ry, rz, ey, ez, cy, cz, sd, p, q, r, g, wvx, wvy, wvz, gbx, gby, gbz, M, b
        )
        fsp, fpass, fmr, xu, vext_m, fgen, xm = _suspension(
            i, ru, xu, rm, xm, sd, u, P, veh.dv, veh.dfc, mr, veh.bw_levels, veh.bw_table
        )
        b[j] += fgen

        # ---- tyre: wheel centre and its velocity in world
        pcx = x[0] + A[0, 0] * rx + A[0, 1] * ry + A[0, 2] * rz
        pcz = x[2] + A[2, 0] * rx + A[2, 1] * ry + A[2, 2] * rz
        vcx_b, vcy_b, vcz_b = wheel_centre_velocity_body(uu, vv, ww, wrx, wry, wrz, sd, ey, ez)
        vcx = A[0, 0] * vcx_b + A[0, 1] * vcy_b + A[0, 2] * vcz_b
        vcy = A[1, 0] * vcx_b + A[1, 1] * vcy_b + A[1, 2] * vcz_b
        vcz = A[2, 0] * vcx_b + A[2, 1] * vcy_b + A[2, 2] * vcz_b
        side = i % 2  # 0 left, 1 right
        row = i % road.z.shape[0]  # the road's row under this wheel: (2, N) left/right, (4, N) per corner
        zr, slope = road_at(road.z, row, road.s0, road.ds, pcx)
        defl = r0 - (pcz - zr)
        if i == 0:
            delta = d_left
        elif i == 1:
            delta = d_right
        else:
            delta = 0.0
        delta += toe
        hx, hy, lx, ly, cd, sdl = _wheel_heading(A[0, 0], A[0, 1], A[1, 0], A[1, 1], A[2, 0], A[2, 1], delta)
        rload = r0 - defl if defl > 0.0 else r0
        # contact point velocity = centre velocity + omega_world x (0, 0, -rload)
        owx = A[0, 0] * p + A[0, 1] * q + A[0, 2] * r
        owy = A[1, 0] * p + A[1, 1] * q + A[1, 2] * r
        vpx = vcx + owy * (-rload)
        vpy = vcy - owx * (-rload)
        vlong = vpx * hx + vpy * hy
        vlat = vpx * lx + vpy * ly
        spin = x[20 + i] if i < 2 else (x[X_RSPIN] if torque_drive else u[1])
        if theta == 0.0:
            cth, sth = 1.0, 0.0
        else:
            cth, sth = math.cos(theta), math.sin(theta)
        fz, fx, fy, mz, frr, kappa, alpha = _tyre_forces(
            side,
            defl,
            -(vcz - slope * vcx),
            vlong,
            vlat,
            spin,
            A[2, 0],
            A[2, 1],
            A[2, 2],
            cd,
            sdl,
            cth,
            sth,
            kt,
            ct,
            ramp,
            r0,
            vfloor,
            voff,
            th,
            veh.tyre,
            lag,
            x[X_KAPPA + i],
            x[X_ALPHA + i],
        )
        if lag:
            vrel = max(abs(vlong), vfloor)
            dx[X_KAPPA + i] = vrel / P[P_SIGX] * (kappa - x[X_KAPPA + i])
            dx[X_ALPHA + i] = vrel / P[P_SIGY] * (alpha - x[X_ALPHA + i])
        else:
            dx[X_KAPPA + i] = 0.0
            dx[X_ALPHA + i] = 0.0
        if along_normal:  # the rigid-disc envelope's normal: (-slope, 0, 1) / |.|
            nn = math.sqrt(1.0 + slope * slope)
            nx, nz = -slope / nn, 1.0 / nn
        else:
            nx, nz = 0.0, 1.0
        if i < 2:
            # front wheel: free on its axle; rolling resistance is a moment on the wheel
            # (the load's forward offset), so it enters the spin, not the body directly
            fxt = fx
            spin_moment = _apply_contact(
                j,
                A,
                rx,
                ry,
                rz,
                rload,
                fxt,
                fy,
                fz,
                mz,
                hx,
                hy,
                lx,
                ly,
                nx,
                nz,
                -sdl,
                cd * cth,
                cd * sth,
                ey,
                ez,
                kth,
                b,
            )
            spin_dot = (spin_moment + frr * rload) / P[P_IW]
            if i == 0:
                spin_fl_dot = spin_dot
            else:
                spin_fr_dot = spin_dot
        elif torque_drive:
            # rear wheel on the driven axle: like a front wheel, the contact force's moment
            # about the axle and the rolling resistance go to the axle's spin; the drive
            # torque turns the axle and reacts on the body (engine and gearbox on the frame)
            fxt = fx
            ax_x, ax_y, ax_z = -sdl, cd * cth, cd * sth
            spin_moment = _apply_contact(
                j, A, rx, ry, rz, rload, fxt, fy, fz, mz, hx, hy, lx, ly, nx, nz, ax_x, ax_y, ax_z, ey, ez, kth, b
            )
            rear_moment += spin_moment + frr * rload
            b[3] -= drive_t * 0.5 * ax_x
            b[4] -= drive_t * 0.5 * ax_y
            b[5] -= drive_t * 0.5 * ax_z
        else:
            # rear wheel: spin prescribed, the drive train reacts on the body, so the
            # rolling resistance acts as its equivalent force at the contact point
            fxt = fx + frr
            _apply_contact(
                j, A, rx, ry, rz, rload, fxt, fy, fz, mz, hx, hy, lx, ly, nx, nz, 0.0, 0.0, 0.0, ey, ez, kth, b
            )
            drive_t += fxt * rload

        if want_aux:
            aux[A_WVEL + i] = vcz
            aux[A_STROKE + i] = xm
            aux[A_SVEL + i] = vext_m
            aux[A_FMR + i] = fmr
            aux[A_FPASS + i] = fpass
            aux[A_FSPR + i] = fsp
            aux[A_FZ + i] = fz
            aux[A_FY + i] = fy
            aux[A_FX + i] = fxt
            aux[A_CONTACT + i] = 1.0 if defl > 0.0 else 0.0
            aux[A_DEFL + i] = defl
            aux[A_ZROAD + i] = zr
            aux[A_DELTA + i] = delta
            aux[A_SPIN + i] = spin
            aux[A_TRAVEL + i] = si - P[P_SSTAT + i]
            aux[A_UNIT_STROKE + i] = xu
            aux[A_BODYVZ + i] = body_point_vertical_velocity(i, x, P, A)

    acc = _solve_accelerations(M, b)
    _kinematics(x, A, sf, cf, ct_, acc, spin_fl_dot, spin_fr_dot, dx)
    if torque_drive:
        dx[X_RSPIN] = (drive_t + rear_moment) / P[P_IAXLE]
        dx[X_PI] = _speed_error_rate(x, u, P, drive_t)
    else:
        dx[X_RSPIN] = 0.0
        dx[X_PI] = 0.0
    if want_aux:
        aux[A_DRIVE_T] = drive_t
        aux[A_DRIVE_F] = drive_t / P[P_REFF]
        aux[A_DRIVE_P] = drive_t * (x[X_RSPIN] if torque_drive else u[1])
        aux[A_RACK] = rack
        _aux_accelerations(x, P, A, acc, wvx, wvy, wvz, aux)


@njit(cache=True)
def pure_pursuit_rack(x, P, path_y, path_x0, path_dx, lookahead):
    """Rack displacement [m] steering the front axle towards a look-ahead point on the path
    y(X) (pure pursuit on the rear axle, seed Ch. 4.5.2 used a path-following driver)."""
    A = np.empty((3, 3))
    _rot(x[3], x[4], x[5], A)
    psi = x[5]
    b_rear = P[P_HX + 2]  # negative: rear axle x in body frame
    xr = x[0] + A[0, 0] * b_rear
    yr = x[1] + A[1, 0] * b_rear
    # target on the path ahead of the rear axle, at X = xr + lookahead (path nearly along X)
    xt = xr + lookahead
    yt = height_kernel(path_y, path_x0, path_dx, xt)
    dxw = xt - xr
    dyw = yt - yr
    al = math.atan2(dyw, dxw) - psi
    ld = math.sqrt(dxw * dxw + dyw * dyw)
    L = P[P_WB]
    delta = math.atan(2.0 * L * math.sin(al) / ld)
    return delta * P[P_ARM]


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # _nrt is private: numba's stubs lack it
def rk4_step(t, x, u, h, veh, road, mr, k1, k2, k3, k4, xt, aux, work, want_aux=False):
    """One classic RK4 step of ``h`` (inputs held), work arrays passed in; with ``want_aux``
    the first stage (at t, x) also fills ``aux``."""
    eval_derivatives(t, x, u, veh, road, mr, k1, aux, want_aux, work)
    for k in range(N_STATE):
        xt[k] = x[k] + 0.5 * h * k1[k]
    eval_derivatives(t + 0.5 * h, xt, u, veh, road, mr, k2, aux, False, work)
    for k in range(N_STATE):
        xt[k] = x[k] + 0.5 * h * k2[k]
    eval_derivatives(t + 0.5 * h, xt, u, veh, road, mr, k3, aux, False, work)
    for k in range(N_STATE):
        xt[k] = x[k] + h * k3[k]
    eval_derivatives(t + h, xt, u, veh, road, mr, k4, aux, False, work)
    for k in range(N_STATE):
        x[k] += h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k])


@njit(cache=True)
def _advance_mr(x, mr, cmd, h, veh):
    """Bouc-Wen z and coil currents over one step (operator splitting, after the RK4 step)."""
    P = veh.P
    tau = P[P_TAU]
    a = 1.0 - math.exp(-h / tau) if tau > 0.0 else 1.0
    for i in range(4):
        rm = installation(i, x[12 + i], P)[2]
        vm = -rm * x[16 + i]
        mr[i] = bw_z_step(vm, mr[i], mr[4 + i], h, veh.bw_levels, veh.bw_table)
        icmd = min(max(cmd[i], 0.0), P[P_IMAX])
        mr[4 + i] += a * (icmd - mr[4 + i])


@njit(cache=True)
def integrate(
    x,
    mr,
    t0,
    n_steps,
    h,
    out_every,
    P,
    dv,
    dfc,
    tyre,
    road,
    road_s0,
    road_ds,
    bw_levels,
    bw_table,
    rack_prog,
    spin_prog,
    cmd,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    out_t,
    out_x,
    out_aux,
    out_start,
):
    """Advance ``x`` (in place) by ``n_steps`` RK4 steps of ``h`` from ``t0``.

    ``rack_prog``/``spin_prog``: inputs at every step start, absolute step index
    ``k0 + k`` with k0 = round(t0 / h) (so programs are indexed by time, not by call).
    ``cmd`` (4,): MR command held over the call. Samples are written to ``out_*`` at row
    ``out_start + j`` whenever the absolute step index is a multiple of ``out_every``
    (before the step). Returns the number of samples written.
    """
    veh = Vehicle(P, dv, dfc, tyre, bw_levels, bw_table)
    rd = Road(road, road_s0, road_ds)
    k1 = np.empty(N_STATE)
    k2 = np.empty(N_STATE)
    k3 = np.empty(N_STATE)
    k4 = np.empty(N_STATE)
    xt = np.empty(N_STATE)
    aux = np.zeros(N_AUX)
    u = np.empty(N_INPUT)
    work = new_work()
    k0 = int(round(t0 / h))
    nout = 0
    nmax = out_t.shape[0]
    bouc_wen = P[P_MRMODE] > 0.5
    for k in range(n_steps):
        kk = k0 + k
        t = kk * h
        kp = min(kk, rack_prog.shape[0] - 1)
        if steer_mode == 1:
            u[0] = pure_pursuit_rack(x, P, path_y, path_x0, path_dx, lookahead)
        else:
            u[0] = rack_prog[kp]
        u[1] = spin_prog[kp]
        for i in range(4):
            u[2 + i] = cmd[i]
        sample = kk % out_every == 0 and out_start + nout < nmax
        if sample:
            row = out_start + nout
            out_t[row] = t
            for m in range(N_STATE):
                out_x[row, m] = x[m]
        # the first RK4 stage is evaluated at (t, x): it also gives the output sample
        rk4_step(t, x, u, h, veh, rd, mr, k1, k2, k3, k4, xt, aux, work, sample)
        if sample:
            for m in range(N_AUX):
                out_aux[row, m] = aux[m]
            nout += 1
        if bouc_wen:
            _advance_mr(x, mr, cmd, h, veh)
    return nout


@njit(cache=True, parallel=True)
def integrate_batch(
    X,
    MR,
    n_steps,
    h,
    out_every,
    PB,
    dv,
    DFC,
    tyre,
    road,
    road_s0,
    road_ds,
    bw_levels,
    bw_table,
    rack_prog,
    spin_prog,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    out_t,
    out_x,
    out_aux,
):
    """Open-loop batch: run b advances X[b] from t = 0 with parameters PB[b] and damper
    tables DFC[b] (zero MR command). Parallel over runs."""
    nb = X.shape[0]
    for bi in prange(nb):
        cmd = np.zeros(4)
        integrate(
            X[bi],
            MR[bi],
            0.0,
            n_steps,
            h,
            out_every,
            PB[bi],
            dv,
            DFC[bi],
            tyre,
            road,
            road_s0,
            road_ds,
            bw_levels,
            bw_table,
            rack_prog,
            spin_prog,
            cmd,
            steer_mode,
            path_y,
            path_x0,
            path_dx,
            lookahead,
            out_t[bi],
            out_x[bi],
            out_aux[bi],
            0,
        )
