"""Vehicle parameters of the Baja, typed and validated, with unit and source.

Numbers the seed gives cite it (section, table, equation); the ones it does
not give (wheelbase, unsprung masses, geometry, damper curves) are stated as
assumptions with their rationale. ``config/vehicle.yaml`` holds the values the
simulator uses; the defaults here equal that file.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from baja_control.errors import ConfigError
from baja_control.params import Params, group, param
from baja_control.vehicle import (  # noqa: F401
    GRAVITY_MPS2,
    GeometryParams,
    InstallationParams,
    MassParams,
    MrDamperLimits,
    PassiveDamperParams,
    SensorMountParams,
    VehicleDescription,
)


@dataclass(frozen=True)
class GasSpringParams(Params):
    """Hydro-pneumatic spring unit (seed Ch. 4.2.3.2, eq. 57-58)."""

    piston_diameter_m: float = param(0.0449, unit="m", lo=0.005, hi=0.2, source="seed eq. 57-58")
    precharge_front_pa: float = param(6.0e5, unit="Pa", lo=0.0, hi=1.0e7, source="seed Ch. 4.2.3.2 (6 bar)")
    precharge_rear_pa: float = param(5.0e5, unit="Pa", lo=0.0, hi=1.0e7, source="seed Ch. 4.2.3.2 (5 bar)")
    stroke_m: float = param(0.18, unit="m", lo=0.01, hi=1.0, source="seed Ch. 4.2.3.2: stroke limit")
    bump_stop_onset_m: float = param(
        0.16, unit="m", lo=0.0, hi=1.0, source="seed Ch. 4.2.3.2: steep rise beyond 0.16 m compression"
    )
    gas_column_rear_m: float = param(
        0.1977,
        unit="m",
        lo=0.01,
        hi=2.0,
        source="fitted to seed Ch. 4.2.3.3: rear unit 1330 N at 0.08 m compression with the "
        "791.7 N preload: L0 = 0.08 r/(r-1), r = 1330/791.7, isothermal (n = 1)",
        description="gas volume at full extension divided by the piston area",
    )
    gas_column_front_m: float = param(
        0.1977,
        unit="m",
        lo=0.01,
        hi=2.0,
        source="assumption: as the rear (the seed gives no front static curve; Fig. 4-14 is missing)",
    )
    polytropic_exponent: float = param(
        1.0,
        unit="1",
        lo=1.0,
        hi=1.67,
        source="seed Ch. 4.2.3.2: the spring curve was measured at 0.01 Hz (isothermal) and "
        "used as-is in the seed's ADAMS model; 1.4 would be the adiabatic limit",
    )
    rebound_stop_stiffness_n_per_m: float = param(
        5.0e5,
        unit="N/m",
        lo=1.0e3,
        hi=1.0e8,
        source="assumption: 'sharp rise at the rebound stop' (seed Ch. 4.2.3.2); the preload "
        "is cancelled within 2 mm of over-extension",
    )
    bump_stop_stiffness_n_per_m: float = param(
        2.0e5,
        unit="N/m",
        lo=1.0e3,
        hi=1.0e8,
        source="assumption: 'exponential increase beyond 0.16 m' (seed Ch. 4.2.3.2) modelled "
        "as k d (1 + (d/(stroke - onset))^2), d = compression beyond the onset",
    )

    def validate(self) -> None:
        if self.bump_stop_onset_m >= self.stroke_m:
            raise ConfigError(
                f"key 'bump_stop_onset_m': value {self.bump_stop_onset_m!r} must be below "
                f"stroke_m = {self.stroke_m!r}; expected 0 <= bump_stop_onset_m < stroke_m [m]"
            )
        for name in ("gas_column_front_m", "gas_column_rear_m"):
            if getattr(self, name) <= self.stroke_m:
                raise ConfigError(
                    f"key '{name}': value {getattr(self, name)!r} must exceed stroke_m = "
                    f"{self.stroke_m!r}; expected a gas column longer than the stroke [m]"
                )


@dataclass(frozen=True)
class TyreParams(Params):
    """Where the Pacejka '89 property file is and the tyre data the seed states."""

    property_file: str = param(
        "baja_razr.tir",
        unit="",
        source="seed Appendix B (Maxxis Razr PAC89), as config/baja_razr.tir",
        description="path of the ADAMS .tir file, relative to the config directory",
    )
    damping_ramp_deflection_m: float = param(
        0.004,
        unit="m",
        lo=0.0,
        hi=0.011,
        source="assumption: the .tir vertical damping (3.1 N s/mm) is ramped in over the first "
        "millimetres of deflection with a cubic step, as MSC Adams' IMPACT contact ramps "
        "its damping in up to a penetration dmax (no damping force at zero deflection, so "
        "no tensile pull-off and no force jump at touch-down); 4 mm is about half the "
        "7-11 mm static deflection. 0: full damping from the first contact",
        description="tyre deflection at which the vertical damping is fully in",
    )
    offset_fade_speed_mps: float = param(
        1.0,
        unit="m/s",
        lo=0.0,
        hi=5.0,
        source="assumption: the PAC89 fit's zero-slip offsets (Sh_x, and the camber-free parts of "
        "Sh_y, Sv_y, Sh_z, Sv_z: drum-test ply-steer, conicity and fit offsets, -39 N of Fx "
        "per tyre at the Baja load) fade out below this contact speed with a cubic step, so "
        "a car at rest feels no force; at the manoeuvres' 5.6-8.3 m/s they act in full. "
        "0: no fade",
    )
    vertical_damping_from: str = param(
        "property_file",
        unit="",
        choices=("property_file", "damping_ratio"),
        source="modelling choice: 'property_file' the .tir's VERTICAL_DAMPING (3.1 N s/mm, seed "
        "Appendix B: a damping ratio of 1.5-1.7 on the 12 kg wheel's hop, which no pneumatic "
        "tyre has); 'damping_ratio' c = 2 zeta sqrt(k_t m_u) from vertical_damping_ratio",
    )
    vertical_damping_ratio: float = param(
        0.07,
        unit="1",
        lo=0.0,
        hi=2.0,
        source="assumption within the seed's drop test (Ch. 4.2.4): the tyre dropped by a "
        "pendulum rebounds 'for several oscillations', which needs a damping ratio well "
        "below 0.2 (three rebounds above 10 % of the first: zeta < 0.18 by eq. 50-51); "
        "pneumatic tyres are lightly damped, about 0.05-0.1; 0.07 with the mean unsprung mass",
    )
    large_slip_guard: bool = param(
        False,
        unit="",
        source="modelling choice: the PAC89 fit's Fx reverses sign beyond about 110 % slip "
        "(an extrapolation artefact, baja_sim.tyre.pac89); True holds the slip input at the "
        "peak beyond it; False the fit as printed (the 20 s Belgian-block ride then moves by "
        "about 3e-4 relative, the lane change's yaw rate by +0.7 %)",
    )
    relaxation: bool = param(
        False,
        unit="",
        source="modelling choice: True lags the slip angle and slip ratio by first-order "
        "relaxation, d(slip')/dt = (V / sigma)(slip - slip'), sigma_y = cornering stiffness "
        "/ LATERAL_STIFFNESS of the .tir at the static load; sigma_x as sigma_y "
        "(the .tir gives no longitudinal stiffness: assumption); False steady-state slip",
    )
    normal_force_along_road_normal: bool = param(
        False,
        unit="",
        source="modelling choice: True puts the tyre's normal force along the normal of the "
        "rigid-disc road envelope (the direction from contact to wheel centre), False "
        "vertical; see config/vehicle.yaml for the measured effect on the Belgian block",
    )


@dataclass(frozen=True)
class SuspensionKinematicsParams(Params):
    """Equivalent swing-arm kinematics of the double wishbones, per axle (seed Ch. 4.3: the
    ADAMS model had double wishbones front and rear; the text gives no hard points).

    Each wheel turns about its instant centre in the transverse plane; at the static
    position the roll centre sits ``roll_centre_height`` above the ground on the centre
    line and the camber changes by ``camber_gain`` per metre of wheel travel (the inverse
    swing-arm length). Both zero: the prismatic slide along body z (roll centre on the
    ground, no camber or track change). Installation ratios vary linearly with travel
    about their static values (InstallationParams) by the gradients here.
    """

    roll_centre_height_front_m: float = param(
        0.0,
        unit="m",
        lo=-0.10,
        hi=0.40,
        source="assumption (to be identified): SAE Baja double wishbones put the static roll "
        "centre 0-300 mm above the ground; 0 keeps the calibrated prismatic model",
    )
    roll_centre_height_rear_m: float = param(
        0.0, unit="m", lo=-0.10, hi=0.40, source="assumption (to be identified): as the front"
    )
    camber_gain_front_deg_per_m: float = param(
        0.0,
        unit="deg/m",
        lo=0.0,
        hi=80.0,
        source="assumption (to be identified): Baja double wishbones gain 0.2-1 deg of negative "
        "camber per 25 mm of bump (8-40 deg/m; swing arms 1.4-7 m); 0: no camber change",
    )
    camber_gain_rear_deg_per_m: float = param(
        0.0, unit="deg/m", lo=0.0, hi=80.0, source="assumption (to be identified): as the front"
    )
    unit_ratio_gradient_front_per_m: float = param(
        0.0,
        unit="1/m",
        lo=-5.0,
        hi=5.0,
        source="assumption (to be identified): change of the spring-damper unit's installation "
        "ratio per metre of wheel travel (positive: rising rate in bump); 0: constant",
    )
    unit_ratio_gradient_rear_per_m: float = param(
        0.0, unit="1/m", lo=-5.0, hi=5.0, source="assumption (to be identified): as the front"
    )
    mr_ratio_gradient_front_per_m: float = param(
        0.0,
        unit="1/m",
        lo=-5.0,
        hi=5.0,
        source="assumption (to be identified): as the unit's, for the MR damper's ratio",
    )
    mr_ratio_gradient_rear_per_m: float = param(
        0.0, unit="1/m", lo=-5.0, hi=5.0, source="assumption (to be identified): as the front"
    )
    mr_stroke_m: float = param(
        0.073,
        unit="m",
        lo=0.01,
        hi=0.5,
        source="seed Ch. 3.1: 73 mm stroke (67 mm with the recommended 6 mm safety clearance); "
        "enforced by stops in the 'hard_points' model",
    )
    mr_stop_stiffness_n_per_m: float = param(
        2.0e5,
        unit="N/m",
        lo=1.0e3,
        hi=1.0e8,
        source="assumption: the MR damper's end stops as the unit's bump stop (elastomer), "
        "k d (1 + (d / mr_stop_range_m)^2) beyond either end of the stroke",
    )
    mr_stop_range_m: float = param(
        0.01,
        unit="m",
        lo=0.001,
        hi=0.05,
        source="assumption: depth over which the MR stop's stiffness doubles (a 10 mm elastomer bumper)",
    )
    kinematics_model: str = param(
        "swing_arm",
        unit="",
        choices=("swing_arm", "hard_points"),
        source="modelling choice: 'swing_arm' the equivalent swing arms above with the constant "
        "installation ratios of 'installation' (a checked special case); 'hard_points' the "
        "double wishbones of 'hard_points_front' / 'hard_points_rear' (roll centre, camber, "
        "track, bump steer and installation ratios follow from the points over the travel; "
        "the MR damper's 73 mm stroke ends in stops)",
    )


_HP = "assumption: Baja-class double wishbone (the seed's car, Ch. 4.1, gives no hard points)"


def _point(default: tuple[float, float, float], source: str) -> Any:
    return param(
        default,
        unit="m",
        lo=-2.0,
        hi=2.0,
        length=3,
        source=source,
        description="[x, y, z] of the left corner: x forward from the axle line, y left from the "
        "centre line, z up from level ground at the design position",
    )


@dataclass(frozen=True)
class HardPointsFrontParams(Params):
    """Hard points of the front double wishbone, left corner (right: mirrored in y); used
    when ``suspension.kinematics_model`` is 'hard_points' (see baja_sim.vehicle.hardpoints).

    The default points were laid out for a 1.35 m track (seed Ch. 4.4.2) and a 21x7-10 tyre
    (267 mm unloaded radius, seed Appendix B): ball joints inside the 10-inch rim, arms
    converging to a front-view instant centre about 1.2 m inboard (inside the track) and
    0.3 m up at the design position (roll centre about 0.17 m, camber gain about 45 deg/m);
    the unit on the upper wishbone (seed
    Ch. 4.3) at an installation ratio of about 0.58 at the design position, the MR damper
    on the lower wishbone at about 0.23 (its 73 mm stroke spans the unit's 180 mm with a
    24 mm MR droop, seed Ch. 5.3.1)."""

    lower_inner_m: tuple[float, ...] = _point((0.0, 0.2, 0.203), _HP + ": lower wishbone inner pivot axis (along x)")
    lower_outer_m: tuple[float, ...] = _point((0.0, 0.6, 0.17), _HP + ": lower ball joint")
    upper_inner_m: tuple[float, ...] = _point((0.0, 0.25, 0.33), _HP + ": upper wishbone inner pivot axis (along x)")
    upper_outer_m: tuple[float, ...] = _point((0.0, 0.58, 0.36), _HP + ": upper ball joint")
    tie_inner_m: tuple[float, ...] = _point((-0.07, 0.24, 0.2678), _HP + ": tie rod inner joint (rack centred)")
    tie_outer_m: tuple[float, ...] = _point((-0.07, 0.6, 0.25), _HP + ": tie rod outer joint on the upright")
    wheel_centre_m: tuple[float, ...] = _point(
        (0.0, 0.675, 0.257), "seed Ch. 4.4.2 (1.35 m track) and Appendix B (267 mm radius, about 10 mm deflection)"
    )
    unit_body_m: tuple[float, ...] = _point((0.0, 0.2862, 0.7547), _HP + ": spring-damper unit's frame mount")
    unit_arm_m: tuple[float, ...] = _point((0.0, 0.47, 0.3605), _HP + ": unit's wishbone mount (25 deg inclined)")
    unit_on_upper: bool = param(True, unit="", source="seed Ch. 4.3: front unit between upper wishbone and body")
    mr_body_m: tuple[float, ...] = _point((0.0, 0.2287, 0.4026), _HP + ": MR damper's frame mount")
    mr_arm_m: tuple[float, ...] = _point((0.0, 0.306, 0.1942), _HP + ": MR damper's wishbone mount (20 deg)")
    mr_on_upper: bool = param(False, unit="", source="assumption: MR damper on the lower wishbone")
    unit_extended_length_m: float = param(
        0.5,
        unit="m",
        lo=0.2,
        hi=1.5,
        source="assumption: eye-to-eye length of the unit at full extension (180 mm stroke, seed Ch. 4.2.3.2)",
    )
    mr_extended_length_m: float = param(
        0.25, unit="m", lo=0.1, hi=1.0, source="seed Ch. 3.1: the MR damper's extended length 250 mm"
    )


@dataclass(frozen=True)
class HardPointsRearParams(HardPointsFrontParams):
    """Hard points of the rear double wishbone, left corner: the front's wishbones and toe
    link (no steering at the rear), the unit on the LOWER wishbone (seed Ch. 4.3) at about
    0.43 (the rear's lower 5 bar pre-charge at 30 % sag), the MR damper at about 0.17."""

    unit_body_m: tuple[float, ...] = _point((0.0, 0.1995, 0.5618), _HP + ": spring-damper unit's frame mount")
    unit_arm_m: tuple[float, ...] = _point((0.0, 0.417, 0.1851), _HP + ": unit's wishbone mount (30 deg inclined)")
    unit_on_upper: bool = param(False, unit="", source="seed Ch. 4.3: rear unit between lower wishbone and body")
    mr_body_m: tuple[float, ...] = _point((0.0, 0.2007, 0.4054), _HP + ": MR damper's frame mount")
    mr_arm_m: tuple[float, ...] = _point((0.0, 0.278, 0.1966), _HP + ": MR damper's wishbone mount (20 deg)")


@dataclass(frozen=True)
class DriveParams(Params):
    """The rear axle's drive (seed Ch. 4.1: 7.5 kW engine, CVT, hub-reduction gearbox, no
    differential): the seed's prescribed axle speed, or a torque source limited by power
    and torque behind a driver's PI speed controller."""

    mode: str = param(
        "prescribed_speed",
        unit="",
        choices=("prescribed_speed", "torque"),
        source="modelling choice: 'prescribed_speed' the seed's ADAMS input (rear wheel speed, "
        "Ch. 4.3; unlimited torque); 'torque' the engine through CVT and gearbox as a torque "
        "source, min(max_axle_torque, eta P / omega), commanded by the PI speed controller",
    )
    engine_power_w: float = param(7500.0, unit="W", lo=100.0, hi=1.0e5, source="seed Ch. 4.1: 7.5 kW engine")
    driveline_efficiency: float = param(
        0.85,
        unit="1",
        lo=0.1,
        hi=1.0,
        source="assumption: rubber-belt CVT about 0.85-0.9 and a gear reduction about 0.97",
    )
    max_axle_torque_nm: float = param(
        440.0,
        unit="N m",
        lo=1.0,
        hi=1.0e4,
        source="assumption: 10 hp Baja engine about 19 N m peak x CVT low ratio about 3.9 x hub "
        "reduction about 7 x efficiency 0.85 (about 1.7 kN at the tyres, traction-limited)",
    )
    axle_inertia_kgm2: float = param(
        1.7,
        unit="kg m^2",
        lo=0.01,
        hi=50.0,
        source="assumption: both rear wheels (2 x mass.wheel_spin_inertia_kgm2 = 0.7) plus about 1.0 "
        "of engine, CVT and gears reflected at the axle at cruise ratios",
    )
    speed_gain_n_per_mps: float = param(
        600.0,
        unit="N s/m",
        lo=0.0,
        hi=1.0e5,
        source="assumption: the driver's proportional gain, drive force per speed error (300 kg "
        "x 2 1/s: a 0.5 s speed response, a human throttle foot's bandwidth)",
    )
    speed_integral_gain_n_per_m: float = param(
        300.0,
        unit="N/m",
        lo=0.0,
        hi=1.0e5,
        source="assumption: the driver's integral gain (reset time 2 s), holds the rolling resistance",
    )


@dataclass(frozen=True)
class SteeringParams(Params):
    """Rack displacement to road-wheel angle (seed Ch. 4.3: rack lateral displacement input)."""

    steering_arm_m: float = param(
        0.052,
        unit="m",
        lo=0.01,
        hi=1.0,
        source="mean road-wheel angle = rack / arm; the declared default 52 mm makes the open-loop "
        "single lane change (20 mm rack sine, 1.80 s, 25 km/h) reach the stated 4 m offset "
        "(Ch. 5.3.2); config/vehicle.yaml sets the tie-rod arm of its hard points (70 mm), "
        "which identification requires with 'hard_points'; Baja arms are 50-100 mm",
    )
    ackermann_fraction: float = param(
        0.5,
        unit="1",
        lo=0.0,
        hi=1.0,
        source="assumption: partial Ackermann (0 = parallel steer, 1 = full), typical of Baja rack-and-pinion layouts",
    )
    rack_limit_m: float = param(
        0.045, unit="m", lo=0.001, hi=0.5, source="assumption: +-45 mm rack travel (about +-32 deg)"
    )


@dataclass(frozen=True)
class MrPlantParams(Params):
    """The MR damper as a plant in the simulator ('bouc_wen' plant)."""

    current_time_constant_s: float = param(
        0.005,
        unit="s",
        lo=0.0,
        hi=1.0,
        source="assumption: first-order coil-current lag; 3 tau = 15 ms = the rated response "
        "time (seed Ch. 3.1: < 15 ms)",
    )
    bouc_wen_table: str = param(
        "table_3_7",
        unit="",
        choices=("table_3_6", "table_3_7"),
        source="seed Table 3-7 (Random #1, 0-2 A, nine currents): the broad-band fit",
    )


@dataclass(frozen=True)
class IntegrationParams(Params):
    """Fixed-step integration of the 12-DOF model."""

    step_s: float = param(
        0.001,
        unit="s",
        lo=1.0e-5,
        hi=0.001,
        source="assumption: RK4 with 1 ms is within 0.1 % of 0.5 ms on the Belgian-block ride "
        "metrics and stable for the front-wheel slip dynamics at the slip speed floor "
        "(seed ADAMS used 2 ms)",
    )
    slip_speed_floor_mps: float = param(
        3.0,
        unit="m/s",
        lo=0.1,
        hi=10.0,
        source="assumption: lower bound of the speed in the slip definitions (keeps slip finite "
        "near standstill; the manoeuvres run at 20-30 km/h)",
    )


@dataclass(frozen=True)
class VehicleParams(VehicleDescription):
    """Everything the vehicle model needs: the controllers' description of the car
    (:class:`baja_control.vehicle.VehicleDescription`) plus the plant's own groups."""

    spring: GasSpringParams = group(GasSpringParams)
    tyre: TyreParams = group(TyreParams)
    suspension: SuspensionKinematicsParams = group(SuspensionKinematicsParams)
    hard_points_front: HardPointsFrontParams = group(HardPointsFrontParams)
    hard_points_rear: HardPointsRearParams = group(HardPointsRearParams)
    steering: SteeringParams = group(SteeringParams)
    drive: DriveParams = group(DriveParams)
    mr_plant: MrPlantParams = group(MrPlantParams)
    integration: IntegrationParams = group(IntegrationParams)

    @property
    def total_mass_kg(self) -> float:
        m = self.mass
        return m.sprung_mass_kg + 2.0 * (m.unsprung_mass_front_kg + m.unsprung_mass_rear_kg)
