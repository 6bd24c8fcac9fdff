"""Double-wishbone kinematics from hard points: wheel path, camber, toe, roll centre and the
installation ratios of the spring-damper unit and the MR damper over the wheel travel.

Frame of the points (one axle, left corner; the right corner is its mirror in y): x forward
from the axle line, y left from the car's centre line, z up from level ground at the design
position [m]. The wishbones turn about inner pivot axes parallel to x (no anti-dive or
anti-squat), so both ball joints move in their own y-z planes; the upright is the rigid body
through the upper and lower ball joints and the tie-rod (toe-link) outer point, whose
distance to the tie-rod inner point is fixed (the rack centred: bump steer). The spindle
points along +y at the design position (no static camber or toe). The spring-damper unit and
the MR damper each run from a body mount to a mount on the upper or the lower wishbone.

:func:`solve_axle` takes the lower wishbone's angle as the independent coordinate, solves
the upper wishbone (circle intersection) and the upright (three-sphere intersection) at
each angle, and returns :class:`AxleKinematics` tabulated against the wheel centre's
vertical travel from full droop (the unit fully extended), the kernel's coordinate. Every
geometry that cannot assemble, or a wheel path the kernel cannot use, raises
:class:`HardPointError` with a one-line message naming the parameter and the limit.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from baja_control.errors import ModelInputError


class HardPointError(ModelInputError):
    """A set of hard points that cannot be built or driven (one line: parameter and limit)."""


@dataclass(frozen=True)
class AxlePoints:
    """Hard points of one axle's left corner [m] (frame: see the module docstring)."""

    name: str  # 'hard_points_front' / 'hard_points_rear': the config group, for messages
    lower_inner: tuple[float, float, float]
    lower_outer: tuple[float, float, float]
    upper_inner: tuple[float, float, float]
    upper_outer: tuple[float, float, float]
    tie_inner: tuple[float, float, float]
    tie_outer: tuple[float, float, float]
    wheel_centre: tuple[float, float, float]
    unit_body: tuple[float, float, float]
    unit_arm: tuple[float, float, float]
    unit_on_upper: bool
    mr_body: tuple[float, float, float]
    mr_arm: tuple[float, float, float]
    mr_on_upper: bool
    unit_extended_length: float  # eye to eye at full extension [m]
    unit_stroke: float  # [m]
    mr_extended_length: float
    mr_stroke: float


@dataclass(frozen=True)
class AxleKinematics:
    """Kinematics of one axle's left corner, tabulated over the wheel travel ``s`` [m] from
    full droop (unit fully extended), up positive. All arrays have the shape of ``s``.

    ``y``: wheel-centre lateral position (axle frame, outward positive for the left wheel);
    ``z``: wheel-centre height above the design ground; ``camber``: the wheel's rotation
    about +x [rad] (positive: the spindle tilts up, the wheel top leans inboard, i.e.
    negative camber for the left wheel); ``toe``: rotation about +z [rad] (positive: the
    left wheel steers left, toe-out); ``unit_compression``/``mr_compression``: shortening
    from full extension [m]; ``unit_ratio``/``mr_ratio``: their derivatives with respect to
    ``s`` (the installation ratios) [1]; ``ic_y``, ``ic_z``: the front-view instant centre
    [m] (nan where the wishbone lines are parallel); ``dy_ds``, ``d2y_ds2``, ``dcamber_ds``:
    derivatives of the path and camber (from the splines through the swept poses);
    ``contact_dy_ds``: lateral motion of a
    contact point fixed to the upright ``radius`` below the wheel centre per unit of travel
    (the track change rate) [1].
    """

    s: np.ndarray
    y: np.ndarray
    z: np.ndarray
    camber: np.ndarray
    toe: np.ndarray
    unit_compression: np.ndarray
    unit_ratio: np.ndarray
    mr_compression: np.ndarray
    mr_ratio: np.ndarray
    ic_y: np.ndarray
    ic_z: np.ndarray
    contact_dy_ds: np.ndarray
    dy_ds: np.ndarray  # d y / d s [1]
    d2y_ds2: np.ndarray  # [1/m]
    dcamber_ds: np.ndarray  # [rad/m]
    radius: float
    unit_stroke: float
    mr_stroke: float
    mr_extended_length: float

    def at(self, field: str, s: float) -> float:
        """Linear interpolation of ``field`` at travel ``s`` [m]."""
        return float(np.interp(s, self.s, getattr(self, field)))

    def roll_centre_height(self, s: float) -> float:
        """Kinematic roll-centre height above the ground [m] at travel ``s`` with the body
        level and both wheels at ``s``: the contact point moves perpendicular to its line to
        the instant centre, so that line meets the centre line (half track) x (lateral
        motion per unit of vertical travel) above the ground."""
        return self.at("y", s) * self.at("contact_dy_ds", s)


def _rot_yz(y: float, z: float, cy: float, cz: float, phi: float) -> tuple[float, float]:
    c, s = math.cos(phi), math.sin(phi)
    dy, dz = y - cy, z - cz
    return cy + c * dy - s * dz, cz + s * dy + c * dz


def _circle_intersection(c0, r0, c1, r1, near) -> tuple[float, float] | None:
    """The intersection of circles (c0, r0), (c1, r1) in the y-z plane nearest ``near``."""
    dy, dz = c1[0] - c0[0], c1[1] - c0[1]
    d = math.hypot(dy, dz)
    if d == 0.0 or d > r0 + r1 or d < abs(r0 - r1):
        return None
    a = (r0 * r0 - r1 * r1 + d * d) / (2.0 * d)
    h = math.sqrt(max(r0 * r0 - a * a, 0.0))
    my, mz = c0[0] + a * dy / d, c0[1] + a * dz / d
    p1 = (my - h * dz / d, mz + h * dy / d)
    p2 = (my + h * dz / d, mz - h * dy / d)
    d1 = (p1[0] - near[0]) ** 2 + (p1[1] - near[1]) ** 2
    d2 = (p2[0] - near[0]) ** 2 + (p2[1] - near[1]) ** 2
    return p1 if d1 <= d2 else p2


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross costs about 0.2 ms a call: the sweep makes thousands)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _norm(a: np.ndarray) -> float:
    return math.sqrt(float(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]))


def _trilaterate(p1, p2, p3, r1, r2, r3, near) -> np.ndarray | None:
    """The point at distances r1, r2, r3 from p1, p2, p3 (3-vectors) nearest ``near``."""
    ex = p2 - p1
    d = _norm(ex)
    ex = ex / d
    i = float(ex @ (p3 - p1))
    ey = p3 - p1 - i * ex
    ny = _norm(ey)
    if ny < 1e-12:
        return None
    ey = ey / ny
    ez = _cross(ex, ey)
    j = float(ey @ (p3 - p1))
    x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d)
    y = (r1 * r1 - r3 * r3 + i * i + j * j) / (2.0 * j) - i / j * x
    z2 = r1 * r1 - x * x - y * y
    if z2 < 0.0:
        return None
    z = math.sqrt(z2)
    a = p1 + x * ex + y * ey + z * ez
    b = p1 + x * ex + y * ey - z * ez
    return a if np.sum((a - near) ** 2) <= np.sum((b - near) ** 2) else b


def _frame(u: np.ndarray, lo: np.ndarray, t: np.ndarray) -> np.ndarray:
    e1 = u - lo
    e1 = e1 / _norm(e1)
    e2 = t - lo
    e2 = e2 - (e2 @ e1) * e1
    e2 = e2 / _norm(e2)
    out = np.empty((3, 3))
    out[:, 0], out[:, 1], out[:, 2] = e1, e2, _cross(e1, e2)
    return out


def _line_intersection_yz(a0, a1, b0, b1) -> tuple[float, float]:
    """Intersection of the lines a0-a1 and b0-b1 in the y-z plane (nan, nan if parallel)."""
    ry, rz = a1[0] - a0[0], a1[1] - a0[1]
    sy, sz = b1[0] - b0[0], b1[1] - b0[1]
    den = ry * sz - rz * sy
    if abs(den) < 1e-12 * (math.hypot(ry, rz) * math.hypot(sy, sz)):
        return math.nan, math.nan
    t = ((b0[0] - a0[0]) * sz - (b0[1] - a0[1]) * sy) / den
    return a0[0] + t * ry, a0[1] + t * rz


def _pose(pts: AxlePoints, phi: float, state: dict) -> dict | None:
    """Every moving point at lower-arm angle ``phi`` [rad] from the design position (None
    where the linkage cannot assemble). ``state`` carries the previous solution (branch)."""
    li, lo = np.array(pts.lower_inner), np.array(pts.lower_outer)
    ui, uo = np.array(pts.upper_inner), np.array(pts.upper_outer)
    lo_y, lo_z = _rot_yz(lo[1], lo[2], li[1], li[2], phi)
    lo_new = np.array([lo[0], lo_y, lo_z])
    r_up = math.hypot(uo[1] - ui[1], uo[2] - ui[2])
    r_bj = math.hypot(uo[1] - lo[1], uo[2] - lo[2])  # x of both ball joints is fixed
    up = _circle_intersection((ui[1], ui[2]), r_up, (lo_y, lo_z), r_bj, state["up"])
    if up is None:
        return None
    uo_new = np.array([uo[0], up[0], up[1]])
    ti, to = np.array(pts.tie_inner), np.array(pts.tie_outer)
    t_new = _trilaterate(
        uo_new,
        lo_new,
        ti,
        _norm(to - uo),
        _norm(to - lo),
        _norm(to - ti),
        state["tie"],
    )
    if t_new is None:
        return None
    rot = _frame(uo_new, lo_new, t_new) @ _frame(uo, lo, to).T
    w = lo_new + rot @ (np.array(pts.wheel_centre) - lo)
    spindle = rot @ np.array([0.0, 1.0, 0.0])
    phi_up = math.atan2(up[1] - ui[2], up[0] - ui[1]) - math.atan2(uo[2] - ui[2], uo[1] - ui[1])

    def mount(arm: tuple[float, float, float], on_upper: bool) -> np.ndarray:
        if on_upper:
            my, mz = _rot_yz(arm[1], arm[2], ui[1], ui[2], phi_up)
        else:
            my, mz = _rot_yz(arm[1], arm[2], li[1], li[2], phi)
        return np.array([arm[0], my, mz])

    unit_len = _norm(mount(pts.unit_arm, pts.unit_on_upper) - np.array(pts.unit_body))
    mr_len = _norm(mount(pts.mr_arm, pts.mr_on_upper) - np.array(pts.mr_body))
    ic = _line_intersection_yz((li[1], li[2]), (lo_y, lo_z), (ui[1], ui[2]), up)
    state["up"], state["tie"] = up, t_new
    return {
        "w": w,
        "camber": math.atan2(spindle[2], spindle[1]),
        "toe": math.atan2(-spindle[0], spindle[1]),
        "unit_len": unit_len,
        "mr_len": mr_len,
        "ic": ic,
        "rot": rot,
    }


def _sweep(pts: AxlePoints, phis: np.ndarray) -> list[dict | None]:
    """Poses over ``phis`` (increasing, through 0), continued outward from the design pose."""
    out: list[dict | None] = [None] * len(phis)
    i0 = int(np.argmin(np.abs(phis)))
    for rng in (range(i0, len(phis)), range(i0, -1, -1)):
        state = {"up": (pts.upper_outer[1], pts.upper_outer[2]), "tie": np.array(pts.tie_outer)}
        for k in rng:
            pose = _pose(pts, float(phis[k]), state)
            if pose is None:
                break
            out[k] = pose
    return out


def check_points(pts: AxlePoints) -> None:
    """One-line :class:`HardPointError` for points that cannot describe a wishbone corner."""
    g = pts.name
    for key in ("lower_outer", "upper_outer", "tie_outer", "wheel_centre"):
        if getattr(pts, key)[1] <= 0.0:
            raise HardPointError(f"{g}.{key}_m: y = {getattr(pts, key)[1]!r} m; expected > 0 (left corner, y left)")
    for arm in ("lower", "upper"):
        yi, yo = getattr(pts, f"{arm}_inner")[1], getattr(pts, f"{arm}_outer")[1]
        if not yo - yi >= 0.05:
            raise HardPointError(
                f"{g}.{arm}_outer_m: y = {yo!r} m is {yo - yi:.3f} m outboard of {arm}_inner_m; expected a "
                "wishbone at least 0.05 m long in front view"
            )
    if not pts.upper_outer[2] - pts.lower_outer[2] >= 0.05:
        raise HardPointError(
            f"{g}.upper_outer_m: z = {pts.upper_outer[2]!r} m is {pts.upper_outer[2] - pts.lower_outer[2]:.3f} m "
            "above lower_outer_m; expected the upper ball joint at least 0.05 m above the lower"
        )
    for unit, ext in (("unit", pts.unit_extended_length), ("mr", pts.mr_extended_length)):
        length = float(np.linalg.norm(np.array(getattr(pts, f"{unit}_arm")) - np.array(getattr(pts, f"{unit}_body"))))
        stroke = pts.unit_stroke if unit == "unit" else pts.mr_stroke
        if not ext - stroke < length < ext:
            raise HardPointError(
                f"{g}.{unit}_body_m: mount distance {length:.4f} m at the design position; expected between "
                f"the compressed {ext - stroke:.4f} m and the extended {ext:.4f} m length "
                f"({unit}_extended_length_m, stroke)"
            )


@functools.lru_cache(maxsize=64)
def solve_axle(pts: AxlePoints, radius: float, n_table: int = 65, margin: float = 0.02) -> AxleKinematics:
    """Tabulate the corner's kinematics over travel (see :class:`AxleKinematics`).

    ``radius``: the loaded tyre radius [m] (contact point below the wheel centre); the table
    runs from ``margin`` [m] below full droop to ``margin`` beyond the unit's full stroke.
    Cached by its (frozen) arguments: a sweep over other parameters solves each geometry
    once; the returned arrays are shared, so they are read-only by convention.
    """
    check_points(pts)
    g = pts.name
    arm = pts.lower_outer[1] - pts.lower_inner[1]
    phis = np.linspace(-0.9, 0.9, 181) * min(1.0, 0.6 / max(arm, 1e-3))
    poses = _sweep(pts, phis)
    ok = np.array([p is not None for p in poses])
    i0 = int(np.argmin(np.abs(phis)))
    lo_i, hi_i = i0, i0
    while lo_i > 0 and ok[lo_i - 1]:
        lo_i -= 1
    while hi_i < len(phis) - 1 and ok[hi_i + 1]:
        hi_i += 1
    # the monotonic stretch of the wheel's height through the design pose (beyond it the
    # wishbones toggle); the travel checks below say whether it is long enough
    if not ok[i0]:
        raise HardPointError(
            f"{g}.upper_outer_m: the upper wishbone, the lower wishbone and the tie rod do not close "
            "at the design position; expected points of one assembled corner"
        )
    assembled: list[dict] = [p for p in poses[lo_i : hi_i + 1] if p is not None]
    wz_all = np.array([p["w"][2] for p in assembled])
    sign = 1.0 if wz_all[min(i0 - lo_i + 1, len(wz_all) - 1)] >= wz_all[i0 - lo_i] else -1.0
    a, b = i0 - lo_i, i0 - lo_i
    while a > 0 and sign * (wz_all[a] - wz_all[a - 1]) > 0:
        a -= 1
    while b < len(wz_all) - 1 and sign * (wz_all[b + 1] - wz_all[b]) > 0:
        b += 1
    sel = assembled[a : b + 1]
    wz = wz_all[a : b + 1]
    order = np.argsort(wz)
    sel = [sel[k] for k in order]
    wz = wz[order]
    unit_c = pts.unit_extended_length - np.array([p["unit_len"] for p in sel])
    mr_c = pts.mr_extended_length - np.array([p["mr_len"] for p in sel])
    if not np.all(np.diff(unit_c) > 0):
        raise HardPointError(
            f"{g}.unit_arm_m: the unit does not shorten monotonically as the wheel rises; expected a "
            "positive installation ratio over the travel"
        )
    if unit_c[0] > -margin or unit_c[-1] < pts.unit_stroke + margin:
        raise HardPointError(
            f"{g}.unit_extended_length_m: the linkage moves the unit only from {unit_c[0]:.4f} to "
            f"{unit_c[-1]:.4f} m compression; expected it to reach -{margin} (beyond full extension) "
            f"and {pts.unit_stroke + margin:.3f} m (beyond the stroke) before the wishbones lock"
        )
    # cubic splines of the swept poses against the wheel centre's height: smooth first and
    # second derivatives for the kernel (ratios, path tangent and curvature)
    spl = {
        "y": CubicSpline(wz, [p["w"][1] for p in sel]),
        "camber": CubicSpline(wz, [p["camber"] for p in sel]),
        "toe": CubicSpline(wz, [p["toe"] for p in sel]),
        "unit": CubicSpline(wz, unit_c),
        "mr": CubicSpline(wz, mr_c),
    }
    # the instant centre passes through infinity where the arms are parallel: linear, nan there
    icy_dense = np.array([p["ic"][0] for p in sel])
    icz_dense = np.array([p["ic"][1] for p in sel])
    # contact point fixed to the upright, radius below the wheel centre at the design pose
    contact = np.array([p["w"] + p["rot"] @ np.array([0.0, 0.0, -radius]) for p in sel])
    spl["contact"] = CubicSpline(wz, contact[:, 1])
    z_droop = _root(spl["unit"], 0.0, wz)
    z_bump = _root(spl["unit"], pts.unit_stroke, wz)
    s = np.linspace(-margin, z_bump - z_droop + margin, n_table)
    z = z_droop + s
    return AxleKinematics(
        s=s,
        y=spl["y"](z),
        z=z,
        camber=spl["camber"](z),
        toe=spl["toe"](z),
        unit_compression=spl["unit"](z),
        unit_ratio=spl["unit"](z, 1),
        mr_compression=spl["mr"](z),
        mr_ratio=spl["mr"](z, 1),
        ic_y=np.interp(z, wz, icy_dense),
        ic_z=np.interp(z, wz, icz_dense),
        contact_dy_ds=spl["contact"](z, 1),
        dy_ds=spl["y"](z, 1),
        d2y_ds2=spl["y"](z, 2),
        dcamber_ds=spl["camber"](z, 1),
        radius=radius,
        unit_stroke=pts.unit_stroke,
        mr_stroke=pts.mr_stroke,
        mr_extended_length=pts.mr_extended_length,
    )


def _root(spline, value: float, z: np.ndarray) -> float:
    """The height where the monotonic ``spline`` equals ``value`` (within the swept ``z``)."""
    return float(brentq(lambda h: float(spline(h)) - value, float(z[0]), float(z[-1]), xtol=1e-12))


def axle_points(hp, name: str, unit_stroke: float, mr_stroke: float) -> AxlePoints:
    """:class:`AxlePoints` from a ``hard_points_front`` / ``hard_points_rear`` parameter group."""

    def t(v) -> tuple[float, float, float]:
        return (float(v[0]), float(v[1]), float(v[2]))

    return AxlePoints(
        name=name,
        lower_inner=t(hp.lower_inner_m),
        lower_outer=t(hp.lower_outer_m),
        upper_inner=t(hp.upper_inner_m),
        upper_outer=t(hp.upper_outer_m),
        tie_inner=t(hp.tie_inner_m),
        tie_outer=t(hp.tie_outer_m),
        wheel_centre=t(hp.wheel_centre_m),
        unit_body=t(hp.unit_body_m),
        unit_arm=t(hp.unit_arm_m),
        unit_on_upper=bool(hp.unit_on_upper),
        mr_body=t(hp.mr_body_m),
        mr_arm=t(hp.mr_arm_m),
        mr_on_upper=bool(hp.mr_on_upper),
        unit_extended_length=float(hp.unit_extended_length_m),
        unit_stroke=float(unit_stroke),
        mr_extended_length=float(hp.mr_extended_length_m),
        mr_stroke=float(mr_stroke),
    )
