"""Parameter packing, static equilibrium and the ``f(t, x, u, params)`` form of the model.

:func:`build_model` turns :class:`~baja_sim.vehicle_params.VehicleParams` (+ the .tir
file) into :class:`ModelArrays`, the flat arrays the numba kernels take, and solves the
static design position: each corner carries its share of the sprung weight (front/rear
split from the CoM position; left/right symmetric), the unit compression that balances it
is found on the gas-spring curve, and the wheel hard points are placed so the CoM sits at
the seed's 0.3851 m above level ground with the body level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from baja_control.errors import ModelInputError
from baja_control.names import PLANTS, Plant
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle_params import GRAVITY_MPS2, VehicleParams


@dataclass(frozen=True)
class ModelArrays:
    """Everything the kernels need, as numpy arrays (see :mod:`baja_sim.vehicle.kernel`)."""

    P: np.ndarray  # (N_PARAM,) float parameters
    damper_v: np.ndarray  # (n,) velocity breakpoints [m/s]
    damper_f: np.ndarray  # (4, n) passive axial force per corner (unscaled table) [N]
    tyre: np.ndarray  # PAC89 coefficient array
    bw_levels: np.ndarray  # (n_levels,) [A]
    bw_table: np.ndarray  # (n_levels, 8) SI Bouc-Wen table
    static_corner_load_n: np.ndarray  # (4,) vertical tyre loads at rest [N]
    static_travel_m: np.ndarray  # (4,) s at rest (from full droop) [m]
    static_state: np.ndarray  # (N_STATE,) at rest on level ground, zero speed

    def with_damper_scale(self, scale: float) -> ModelArrays:
        P = self.P.copy()
        P[K.P_DSCALE] = scale
        return ModelArrays(
            P,
            self.damper_v,
            self.damper_f,
            self.tyre,
            self.bw_levels,
            self.bw_table,
            self.static_corner_load_n,
            self.static_travel_m,
            self.static_state,
        )


def _tyre_arrays(params: VehicleParams):
    from baja_control.params.paths import resolve_config
    from baja_sim.tyre import load_tir

    # Source tree, $BAJA_CONFIG_DIR or the installed share/baja/config (ros2 run installs).
    props = load_tir(resolve_config(params.tyre.property_file, "tyre.property_file"))
    coeffs = props.coefficient_array(large_slip_guard=params.tyre.large_slip_guard)
    return props, np.ascontiguousarray(coeffs, dtype=np.float64)


def tyre_vertical_damping(params: VehicleParams, props) -> float:
    """Vertical tyre damping [N s/m]: the property file's, or 2 zeta sqrt(k_t m_u) for the
    configured damping ratio of the wheel hop on the tyre alone (mean unsprung mass)."""
    ty = params.tyre
    if ty.vertical_damping_from == "property_file":
        return float(props.vertical_damping_nspm)
    mu = 0.5 * (params.mass.unsprung_mass_front_kg + params.mass.unsprung_mass_rear_kg)
    return 2.0 * ty.vertical_damping_ratio * math.sqrt(props.vertical_stiffness_npm * mu)


def relaxation_length_m(props, coeffs: np.ndarray, fz_n: float) -> float:
    """Lateral relaxation length [m]: cornering stiffness at ``fz_n`` (PAC89, the slope at
    zero slip angle) over the .tir's LATERAL_STIFFNESS."""
    from baja_sim.tyre.pac89 import pac89_forces

    d = 1.0e-4
    fy_p = float(np.asarray(pac89_forces(coeffs, fz_n, 0.0, d)[1]))
    fy_m = float(np.asarray(pac89_forces(coeffs, fz_n, 0.0, -d)[1]))
    return abs(fy_p - fy_m) / (2.0 * d) / props.lateral_stiffness_npm


def _bouc_wen(params: VehicleParams):
    from baja_control.damper.presets import bouc_wen_table_si

    levels, table = bouc_wen_table_si(params.mr_plant.bouc_wen_table)
    return np.ascontiguousarray(levels, dtype=np.float64), np.ascontiguousarray(table, dtype=np.float64)


def build_model(params: VehicleParams, *, plant: str = "ideal") -> ModelArrays:
    """Flat kernel arrays and the static equilibrium for ``params``.

    ``plant``: 'ideal' (MR command = axial force) or 'bouc_wen' (command = current).
    """
    if plant not in PLANTS:
        raise ModelInputError(f"build_model: plant = {plant!r}; expected 'ideal' or 'bouc_wen'")
    m, sp, geo, ins = params.mass, params.spring, params.geometry, params.installation
    props, tyre = _tyre_arrays(params)
    g = GRAVITY_MPS2
    P = np.zeros(K.N_PARAM)
    P[K.P_MS] = m.sprung_mass_kg
    P[K.P_IXX], P[K.P_IYY], P[K.P_IZZ] = m.roll_inertia_kgm2, m.pitch_inertia_kgm2, m.yaw_inertia_kgm2
    P[K.P_G] = g
    mu = np.array([m.unsprung_mass_front_kg] * 2 + [m.unsprung_mass_rear_kg] * 2)
    P[K.P_MU : K.P_MU + 4] = mu
    P[K.P_IW] = m.wheel_spin_inertia_kgm2
    a = m.cg_from_front_pivot_m - geo.front_axle_from_front_pivot_m  # CoM behind front axle
    b = geo.wheelbase_m - a
    if not (0.0 < a < geo.wheelbase_m):
        raise ModelInputError(
            f"build_model: CoM is {a:.3f} m behind the front axle; expected between 0 and the "
            f"wheelbase {geo.wheelbase_m} m (check mass.cg_from_front_pivot_m, geometry.*)"
        )
    hx = np.array([a, a, -b, -b])
    hy = np.array([geo.track_front_m / 2, -geo.track_front_m / 2, geo.track_rear_m / 2, -geo.track_rear_m / 2])
    P[K.P_HX : K.P_HX + 4] = hx
    P[K.P_HY : K.P_HY + 4] = hy
    ru_f, ru_r, rm_f, rm_r = ins.ratios()
    ru = np.array([ru_f, ru_f, ru_r, ru_r])
    rm = np.array([rm_f, rm_f, rm_r, rm_r])
    P[K.P_RU : K.P_RU + 4] = ru
    P[K.P_RM : K.P_RM + 4] = rm
    area = math.pi * (sp.piston_diameter_m / 2.0) ** 2
    fpre = np.array([sp.precharge_front_pa] * 2 + [sp.precharge_rear_pa] * 2) * area
    l0 = np.array([sp.gas_column_front_m] * 2 + [sp.gas_column_rear_m] * 2)
    P[K.P_FPRE : K.P_FPRE + 4] = fpre
    P[K.P_L0 : K.P_L0 + 4] = l0
    P[K.P_NPOLY] = sp.polytropic_exponent
    P[K.P_KRB] = sp.rebound_stop_stiffness_n_per_m
    P[K.P_KBS] = sp.bump_stop_stiffness_n_per_m
    P[K.P_XON] = sp.bump_stop_onset_m
    P[K.P_STROKE] = sp.stroke_m
    P[K.P_R0] = props.unloaded_radius_m
    P[K.P_KT] = props.vertical_stiffness_npm
    P[K.P_CT] = tyre_vertical_damping(params, props)
    st = params.steering
    P[K.P_ARM], P[K.P_ACK], P[K.P_RACKLIM] = st.steering_arm_m, st.ackermann_fraction, st.rack_limit_m
    P[K.P_WB], P[K.P_TRACKF] = geo.wheelbase_m, geo.track_front_m
    P[K.P_VFLOOR] = params.integration.slip_speed_floor_mps
    pd = params.passive_damper
    P[K.P_DSCALE] = pd.curve_scale * pd.c_fac
    P[K.P_MRMODE] = 1.0 if plant == Plant.BOUC_WEN else 0.0
    P[K.P_TAU] = params.mr_plant.current_time_constant_s
    P[K.P_IMAX] = params.mr_damper.max_current_a
    P[K.P_TYREH] = 1.0
    ty = params.tyre
    P[K.P_CTRAMP] = ty.damping_ramp_deflection_m
    P[K.P_VOFF] = ty.offset_fade_speed_mps
    P[K.P_ROADN] = 1.0 if ty.normal_force_along_road_normal else 0.0

    kin = params.suspension
    P[K.P_RUG : K.P_RUG + 4] = [kin.unit_ratio_gradient_front_per_m] * 2 + [kin.unit_ratio_gradient_rear_per_m] * 2
    P[K.P_RMG : K.P_RMG + 4] = [kin.mr_ratio_gradient_front_per_m] * 2 + [kin.mr_ratio_gradient_rear_per_m] * 2
    rug = P[K.P_RUG : K.P_RUG + 4]

    ms = m.sprung_mass_kg
    w_sprung = np.array([b, b, a, a]) / geo.wheelbase_m * ms * g / 2.0
    fz_stat = w_sprung + mu * g
    defl = fz_stat / props.vertical_stiffness_npm
    centre_height = props.unloaded_radius_m - defl  # wheel centre above ground at rest
    hard_points = kin.kinematics_model == "hard_points"
    tables = pack_hard_points(P, params, centre_height) if hard_points else None
    s_stat = _static_travel(P, w_sprung, sp, ru, rug, l0, tables)
    z_static_body = centre_height - m.cg_height_m  # body-frame z of wheel centres at rest
    P[K.P_HZ : K.P_HZ + 4] = z_static_body - s_stat
    P[K.P_SSTAT : K.P_SSTAT + 4] = s_stat
    if tables is not None:
        _finish_hard_points(P, params, tables, s_stat)
    else:
        _pack_swing_arms(P, kin, hy, centre_height, z_static_body)

    dr = params.drive
    P[K.P_DRIVE] = 1.0 if dr.mode == "torque" else 0.0
    P[K.P_PMAX] = dr.engine_power_w * dr.driveline_efficiency
    P[K.P_TMAX] = dr.max_axle_torque_nm
    P[K.P_IAXLE] = dr.axle_inertia_kgm2
    P[K.P_KPV] = dr.speed_gain_n_per_mps
    P[K.P_KIV] = dr.speed_integral_gain_n_per_m
    P[K.P_REFF] = props.unloaded_radius_m - fz_stat[2] / props.vertical_stiffness_npm / 3.0
    P[K.P_RELAX] = 1.0 if params.tyre.relaxation else 0.0
    sigma = relaxation_length_m(props, tyre, float(np.mean(fz_stat)))
    P[K.P_SIGX] = sigma
    P[K.P_SIGY] = sigma

    dv = np.ascontiguousarray(pd.velocities_mps, dtype=np.float64)
    dfc = np.ascontiguousarray(np.vstack([pd.forces_front_n] * 2 + [pd.forces_rear_n] * 2), dtype=np.float64)
    levels, table = _bouc_wen(params) if plant == Plant.BOUC_WEN else (np.array([0.0]), np.zeros((1, 8)))
    x0 = np.zeros(K.N_STATE)
    x0[2] = m.cg_height_m
    x0[12:16] = s_stat
    return ModelArrays(P, dv, dfc, tyre, levels, table, fz_stat, s_stat, x0)


def _static_travel(P, w_sprung, sp, ru, rug, l0, tables) -> np.ndarray:
    """Travel from full droop at rest per corner [m]: the unit's wheel force balances the
    sprung corner load (level body); with the swing-arm model the ratio at static is ru
    (its gradient integrates to x_u(s) = ru s - g s^2 / 2 there), with hard points the
    kernel's own tables give ratio and compression."""
    s_stat = np.empty(4)
    for i in range(4):
        if tables is not None:

            def resid(s: float, i: int = i) -> float:
                r, xu, _, _ = K.installation(i, s, P)
                return r * K.gas_spring_force(
                    xu, P[K.P_FPRE + i], P[K.P_L0 + i], P[K.P_NPOLY], P[K.P_KRB], P[K.P_KBS], P[K.P_XON], P[K.P_STROKE]
                ) - float(w_sprung[i])

            lo, hi = float(tables[i].s[0]), float(tables[i].s[-1])
        else:

            def resid(s: float, i: int = i) -> float:
                return (
                    ru[i]
                    * K.gas_spring_force(
                        ru[i] * s - 0.5 * rug[i] * s * s,
                        P[K.P_FPRE + i],
                        l0[i],
                        sp.polytropic_exponent,
                        sp.rebound_stop_stiffness_n_per_m,
                        sp.bump_stop_stiffness_n_per_m,
                        sp.bump_stop_onset_m,
                        sp.stroke_m,
                    )
                    - w_sprung[i]
                )

            lo, hi = -0.05 / ru[i], 0.9 * l0[i] / ru[i]
        if resid(lo) > 0 or resid(hi) < 0:
            axle = "front" if i < 2 else "rear"
            raise ModelInputError(
                f"build_model: no static position for corner {i} ({axle}): the spring's wheel force "
                f"never equals the {w_sprung[i]:.0f} N corner load over the travel; check "
                f"spring.precharge_{axle}_pa, spring.gas_column_{axle}_m and the {axle} installation"
            )
        s_stat[i] = brentq(resid, lo, hi, xtol=1e-12)
    return s_stat


def pack_hard_points(P: np.ndarray, params: VehicleParams, centre_height: np.ndarray) -> list:
    """Solve both axles' hard points (:mod:`baja_sim.vehicle.hardpoints`) and write the
    kernel's tables into ``P`` (signed for each corner's side: the right corners mirror the
    left in y, so y, camber rotation and toe change sign). Returns the four corners'
    :class:`~baja_sim.vehicle.hardpoints.AxleKinematics` (left tables, unsigned)."""
    from baja_sim.vehicle.hardpoints import axle_points, solve_axle

    kin = params.suspension
    tables = []
    for axle, hp in (("front", params.hard_points_front), ("rear", params.hard_points_rear)):
        pts = axle_points(hp, f"hard_points_{axle}", params.spring.stroke_m, kin.mr_stroke_m)
        i0 = 0 if axle == "front" else 2
        tab = solve_axle(pts, float(centre_height[i0]), n_table=K.N_KNOT)
        tables += [tab, tab]
    P[K.P_KINTAB] = 1.0
    P[K.P_MRSTOP] = 1.0
    P[K.P_MRSTROKE] = kin.mr_stroke_m
    P[K.P_KMRSTOP] = kin.mr_stop_stiffness_n_per_m
    P[K.P_MRSTOPR] = kin.mr_stop_range_m
    P[K.P_KTH : K.P_KTH + 4] = 0.0
    P[K.P_SLANT : K.P_SLANT + 4] = 0.0
    for i, tab in enumerate(tables):
        side = 1.0 if i % 2 == 0 else -1.0
        s = tab.s
        cols = {
            K.KT_Y: side * tab.y,
            K.KT_DY: side * tab.dy_ds,
            K.KT_DDY: side * tab.d2y_ds2,
            K.KT_TH: side * tab.camber,
            K.KT_DTH: side * tab.dcamber_ds,
            K.KT_XU: tab.unit_compression,
            K.KT_RU: tab.unit_ratio,
            K.KT_XM: tab.mr_compression,
            K.KT_RM: tab.mr_ratio,
            K.KT_TOE: side * tab.toe,
        }
        for field, values in cols.items():
            base = K.P_TAB + (i * K.KT_N + field) * K.N_KNOT
            P[base : base + K.N_KNOT] = values
        P[K.P_KS0 + i] = s[0]
        P[K.P_KDS + i] = s[1] - s[0]
    return tables


def _finish_hard_points(P: np.ndarray, params: VehicleParams, tables: list, s_stat: np.ndarray) -> None:
    """Static figures of the hard-point model into ``P`` (wheel y, ratios, MR position, roll
    centre) and the checks that need the static position (one-line HardPointError)."""
    from baja_sim.vehicle.hardpoints import HardPointError

    geo = params.geometry
    for i, tab in enumerate(tables):
        axle = "front" if i < 2 else "rear"
        side = 1.0 if i % 2 == 0 else -1.0
        s = float(s_stat[i])
        y = tab.at("y", s)
        track = geo.track_front_m if i < 2 else geo.track_rear_m
        hp = params.hard_points_front if i < 2 else params.hard_points_rear
        if abs(2.0 * hp.wheel_centre_m[1] - track) > 0.005:
            raise HardPointError(
                f"hard_points_{axle}.wheel_centre_m: y = {hp.wheel_centre_m[1]!r} m gives a design track of "
                f"{2.0 * hp.wheel_centre_m[1]:.3f} m; expected geometry.track_{axle}_m = {track:.3f} m within 5 mm"
            )
        P[K.P_HY + i] = side * y
        ru, _xu, rm, _xm = K.installation(i, s, P)
        P[K.P_RU + i] = ru
        P[K.P_RM + i] = rm
        mc = tab.at("mr_compression", s)
        if not 0.0 < mc < tab.mr_stroke:
            raise HardPointError(
                f"hard_points_{axle}.mr_body_m: the MR damper is {mc * 1e3:.1f} mm compressed at rest; "
                f"expected within its stroke 0..{tab.mr_stroke * 1e3:.0f} mm (suspension.mr_stroke_m)"
            )
        P[K.P_MCSTAT + i] = mc
        P[K.P_RCSTAT + i] = tab.roll_centre_height(s)


def _pack_swing_arms(P: np.ndarray, kin, hy: np.ndarray, centre_height: np.ndarray, z_centre_body: np.ndarray) -> None:
    """Instant centres from roll-centre height h_rc and camber gain k = 1 / L per axle.

    The contact point C (below the wheel centre, at half track t/2 from the centre line)
    moves sideways h_IC / L per unit of travel, so the roll centre (where C-IC meets the
    centre line) is h_rc = h_IC (t/2) / L: the IC lies L inboard of the wheel and
    h_IC = h_rc L / (t/2) above the ground. Without camber gain (L infinite) the wheel
    slides on a straight line that moves C sideways h_rc / (t/2) per unit of travel."""
    for i in range(4):
        front = i < 2
        h_rc = kin.roll_centre_height_front_m if front else kin.roll_centre_height_rear_m
        gain = math.radians(kin.camber_gain_front_deg_per_m if front else kin.camber_gain_rear_deg_per_m)
        side = 1.0 if hy[i] > 0 else -1.0  # left +y
        half_track = abs(hy[i])
        ground = z_centre_body[i] - centre_height[i]  # body-frame z of the ground at rest
        if gain == 0.0:
            P[K.P_KTH + i] = 0.0
            P[K.P_SLANT + i] = side * h_rc / half_track
            continue
        L = 1.0 / gain
        P[K.P_KTH + i] = side * gain  # left: + rotation about x raises the wheel
        P[K.P_ICY + i] = hy[i] - side * L
        P[K.P_ICZ + i] = ground + h_rc * L / half_track


def initial_state(model: ModelArrays, speed_mps: float, ground_height_m: float = 0.0) -> np.ndarray:
    """Static equilibrium moving straight ahead at ``speed_mps`` (front wheels rolling)."""
    x0 = model.static_state.copy()
    x0[2] += ground_height_m
    x0[6] = speed_mps
    reff = model.P[K.P_R0] - model.static_corner_load_n[:2] / model.P[K.P_KT] / 3.0
    x0[20:22] = speed_mps / reff
    x0[K.X_RSPIN] = speed_mps / rear_effective_radius(model)
    if model.P[K.P_KIV] > 0.0:
        # the driver already holds the rolling resistance of all four tyres (steady speed)
        from baja_sim.tyre.pac89 import rolling_resistance_kernel

        rr = sum(-rolling_resistance_kernel(model.tyre, float(fz), speed_mps, 0.5) for fz in model.static_corner_load_n)
        x0[K.X_PI] = rr / model.P[K.P_KIV]
    return x0


def rear_effective_radius(model: ModelArrays) -> float:
    """Effective rolling radius of the rear wheels at rest [m] (speed -> axle spin)."""
    return float(model.P[K.P_R0] - model.static_corner_load_n[2] / model.P[K.P_KT] / 3.0)


class RoadArrays:
    """A road profile as the kernels take it: (2, N) left/right or (4, N) per-corner heights, s0, ds."""

    def __init__(self, z: np.ndarray, s0: float, ds: float) -> None:
        self.z = np.ascontiguousarray(z, dtype=np.float64)
        self.s0 = float(s0)
        self.ds = float(ds)

    @classmethod
    def from_profile(cls, profile) -> RoadArrays:
        return cls(profile.stacked(), profile.s0_m, profile.ds_m)

    @classmethod
    def flat(cls) -> RoadArrays:
        return cls(np.zeros((2, 2)), 0.0, 1.0e6)


def f(t: float, x: np.ndarray, u: np.ndarray, params: tuple) -> np.ndarray:
    """dx/dt of the 12-DOF model in the project's ``f(t, x, u, params)`` form.

    ``u`` = [rack m, rear axle spin rad/s, MR force x4 N] (plant 'ideal');
    ``params`` = (ModelArrays, RoadArrays). Usable with scipy's integrators.
    """
    model, road = params
    dx = np.empty(K.N_STATE)
    aux = np.empty(K.N_AUX)
    mr = np.zeros(8)
    K.derivatives(
        float(t),
        np.ascontiguousarray(x, dtype=np.float64),
        np.asarray(u, dtype=np.float64),
        model.P,
        model.damper_v,
        model.damper_f,
        model.tyre,
        road.z,
        road.s0,
        road.ds,
        mr,
        model.bw_levels,
        model.bw_table,
        dx,
        aux,
        False,
    )
    return dx


def outputs(t: float, x: np.ndarray, u: np.ndarray, params: tuple, mr: np.ndarray | None = None) -> np.ndarray:
    """The auxiliary output vector (forces, accelerations, ...) at one state, see kernel.A_*."""
    model, road = params
    dx = np.empty(K.N_STATE)
    aux = np.zeros(K.N_AUX)
    mrs = np.zeros(8) if mr is None else np.asarray(mr, dtype=np.float64)
    K.derivatives(
        float(t),
        np.ascontiguousarray(x, dtype=np.float64),
        np.asarray(u, dtype=np.float64),
        model.P,
        model.damper_v,
        model.damper_f,
        model.tyre,
        road.z,
        road.s0,
        road.ds,
        mrs,
        model.bw_levels,
        model.bw_table,
        dx,
        aux,
        True,
    )
    return aux
