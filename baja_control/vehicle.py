"""What the car side knows of the vehicle: the groups of ``config/vehicle.yaml`` that the
controllers need (CoM position, wheel positions, installation ratios, the passive damper,
the MR damper's ratings, the sensor mounts), typed and validated with unit and source,
and the control geometry derived from them.

The simulator's :class:`baja_sim.vehicle_params.VehicleParams` extends
:class:`VehicleDescription` with the plant's own groups (gas springs, tyres, steering,
the MR plant, integration), so the controllers and the plant read one file and every
quantity has one source. Numbers the seed gives cite it (section, table, equation); the
ones it does not give are stated as assumptions with their rationale.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.control.passive import vertical_forces
from baja_control.errors import ConfigError, DataError
from baja_control.params import Params, group, param

GRAVITY_MPS2 = 9.80665
#: The section of config/vehicle.yaml (a ROS parameter file of the simulator node).
VEHICLE_SECTION = "vehicle_simulator"


@dataclass(frozen=True)
class MassParams(Params):
    """Sprung and unsprung masses and the sprung-mass inertia about its CoM."""

    sprung_mass_kg: float = param(
        251.71, unit="kg", lo=50.0, hi=1000.0, source="seed Table 4-1 (includes driver and test equipment)"
    )
    cg_from_front_pivot_m: float = param(
        0.6096, unit="m", lo=0.0, hi=3.0, source="seed Table 4-1: CoM along the length from the tilt-test front pivot R"
    )
    cg_height_m: float = param(
        0.3851, unit="m", lo=0.05, hi=1.5, source="seed Table 4-1 (+-15 mm, Ch. 4.2.1), above ground"
    )
    roll_inertia_kgm2: float = param(53.75, unit="kg m^2", lo=1.0, hi=1000.0, source="seed eq. 54")
    pitch_inertia_kgm2: float = param(90.58, unit="kg m^2", lo=1.0, hi=1000.0, source="seed eq. 55")
    yaw_inertia_kgm2: float = param(69.16, unit="kg m^2", lo=1.0, hi=1000.0, source="seed eq. 56")
    unsprung_mass_front_kg: float = param(
        12.0,
        unit="kg",
        lo=1.0,
        hi=100.0,
        source="assumption: total about 300 kg (seed Ch. 4.2.4: 0.7358 kN per tyre) "
        "less the 251.71 kg sprung mass leaves about 48 kg for four corners",
    )
    unsprung_mass_rear_kg: float = param(
        12.0,
        unit="kg",
        lo=1.0,
        hi=100.0,
        source="assumption: as the front (hub-reduction gearbox offsets lighter uprights)",
    )
    wheel_spin_inertia_kgm2: float = param(
        0.35,
        unit="kg m^2",
        lo=0.01,
        hi=10.0,
        source="assumption: 21x7-10 tyre on a 10 in rim, about 6 kg at a 0.24 m radius of "
        "gyration (front wheel spin DOF; the rear axle speed is prescribed)",
    )


@dataclass(frozen=True)
class MrDamperLimits(Params):
    """LORD RD-8041-1 ratings and coil (seed Ch. 3.1): the one source of every coil and force
    limit (the damper controller's clamp and thermal budget, the plant's current clip and
    the ideal plant's force saturation all read this group)."""

    max_current_a: float = param(
        2.0, unit="A", lo=0.0, hi=5.0, source="seed Ch. 3.1: 2 A intermittent; Ch. 5.2.3 clamp [0, 2 A]"
    )
    continuous_current_a: float = param(1.0, unit="A", lo=0.0, hi=5.0, source="seed Ch. 3.1: 1 A continuous")
    coil_resistance_cold_ohm: float = param(5.0, unit="ohm", lo=0.1, hi=100.0, source="seed Ch. 3.1: 5 ohm ambient")
    coil_resistance_hot_ohm: float = param(7.0, unit="ohm", lo=0.1, hi=100.0, source="seed Ch. 3.1: 7 ohm at 71 degC")
    supply_voltage_v: float = param(12.0, unit="V", lo=0.0, hi=60.0, source="seed Ch. 3.1: 12 V DC")
    response_time_s: float = param(0.015, unit="s", lo=0.0, hi=1.0, source="seed Ch. 3.1: < 15 ms")
    ambient_temperature_c: float = param(
        25.0, unit="degC", lo=-40.0, hi=70.0, source="assumption: ambient at which 5 ohm holds"
    )
    hot_temperature_c: float = param(
        71.0, unit="degC", lo=0.0, hi=200.0, source="seed Ch. 3.1: 71 degC maximum operating temperature"
    )
    thermal_time_constant_s: float = param(
        30.0,
        unit="s",
        lo=0.1,
        hi=3600.0,
        source="assumption: coil thermal time constant of a 0.92 kg damper; with it 2 A "
        "is allowed for 0.29 tau = 8.6 s from cold before the 1 A continuous "
        "rating holds (seed gives no duty cycle for 'intermittent')",
    )
    force_limits_n: tuple[float, ...] = param(
        (-2600.0, 2300.0),
        unit="N",
        lo=-1.0e5,
        hi=1.0e5,
        length=2,
        source="seed Ch. 5.3.3.2: the damper force saturates at -2.6 kN / +2.3 kN (compression, "
        "tension); the ideal plant delivers demands clipped to it (seed Ch. 5.2.3)",
    )

    def validate(self) -> None:
        if self.continuous_current_a > self.max_current_a:
            raise ConfigError(
                f"key 'continuous_current_a': value {self.continuous_current_a!r} exceeds "
                f"max_current_a = {self.max_current_a!r}; expected continuous <= max [A]"
            )
        if self.coil_resistance_hot_ohm < self.coil_resistance_cold_ohm:
            raise ConfigError(
                f"key 'coil_resistance_hot_ohm': value {self.coil_resistance_hot_ohm!r} is below "
                f"coil_resistance_cold_ohm = {self.coil_resistance_cold_ohm!r}; expected hot >= cold [ohm]"
            )
        if self.hot_temperature_c <= self.ambient_temperature_c:
            raise ConfigError(
                f"key 'hot_temperature_c': value {self.hot_temperature_c!r} must exceed "
                f"ambient_temperature_c = {self.ambient_temperature_c!r} [degC]"
            )
        lo, hi = self.force_limits_n
        if not (lo < 0.0 < hi):
            raise ConfigError(
                f"key 'force_limits_n': value {list(self.force_limits_n)!r}; expected [compression < 0, "
                "tension > 0] [N]"
            )


@dataclass(frozen=True)
class GeometryParams(Params):
    """Wheel positions. The seed gives the track and the CoM, not the wheelbase."""

    wheelbase_m: float = param(
        1.60,
        unit="m",
        lo=0.8,
        hi=3.0,
        source="assumption: SAE Baja range 1.4-1.7 m; with the steering ratio below it "
        "reproduces the seed's 62 deg/s lane-change yaw rate (r = V delta / L at 25 km/h, "
        "20 mm rack)",
    )
    front_axle_from_front_pivot_m: float = param(
        0.0,
        unit="m",
        lo=-1.0,
        hi=1.0,
        source="assumption: the tilt-test pivot R (seed Fig. 4-3) is on the front axle line, so "
        "the CoM is 0.6096 m behind the front axle (62 % front static load; consistent "
        "with the lower rear pre-charge, 5 vs 6 bar)",
    )
    track_front_m: float = param(
        1.35, unit="m", lo=0.5, hi=2.5, source="seed Ch. 4.4.2: bumps one track width (1.35 m) apart"
    )
    track_rear_m: float = param(
        1.35, unit="m", lo=0.5, hi=2.5, source="assumption: as the front (seed gives one track width)"
    )


@dataclass(frozen=True)
class InstallationParams(Params):
    """Constant installation ratios of the inclined units (the kinematic simplification).

    Installation ratio = lever_ratio x cos(inclination): stroke rate per wheel travel rate
    and wheel force per axial force.
    """

    unit_lever_ratio_front: float = param(
        0.64,
        unit="1",
        lo=0.05,
        hi=2.0,
        source="assumption: chosen so the static unit compression is 0.055 m (30 % sag of the "
        "0.18 m stroke) under the front corner load; with 25 deg: ratio 0.580",
    )
    unit_inclination_front_deg: float = param(
        25.0,
        unit="deg",
        lo=0.0,
        hi=80.0,
        source="assumption: inclined unit between upper wishbone and body (seed Fig. 4-1, 4-26)",
    )
    unit_lever_ratio_rear: float = param(
        0.495,
        unit="1",
        lo=0.05,
        hi=2.0,
        source="assumption: as the front, static compression 0.055 m under the rear corner "
        "load; with 30 deg: ratio 0.429. Check: droop to the rebound stop is then 22 mm "
        "at the MR damper, the seed measured ~24 mm (Ch. 5.3.1, Fig. 5-14)",
    )
    unit_inclination_rear_deg: float = param(
        30.0,
        unit="deg",
        lo=0.0,
        hi=80.0,
        source="assumption: inclined unit between lower wishbone and body (seed Ch. 4.3)",
    )
    mr_lever_ratio_front: float = param(
        0.247,
        unit="1",
        lo=0.01,
        hi=2.0,
        source="assumption: MR installation ratio 0.4 x the unit's, so the 73 mm MR stroke "
        "spans the 180 mm unit stroke (seed Ch. 3.1, Ch. 4.5: ~70 mm measured at the MR "
        "damper positions vs 180 mm); with 20 deg: ratio 0.232",
    )
    mr_inclination_front_deg: float = param(
        20.0, unit="deg", lo=0.0, hi=80.0, source="assumption: MR damper inclined (seed Ch. 5.1)"
    )
    mr_lever_ratio_rear: float = param(
        0.1825,
        unit="1",
        lo=0.01,
        hi=2.0,
        source="assumption: 0.4 x the rear unit ratio, as the front; with 20 deg: ratio 0.171",
    )
    mr_inclination_rear_deg: float = param(20.0, unit="deg", lo=0.0, hi=80.0, source="assumption: as the front")

    def ratios(self) -> tuple[float, float, float, float]:
        """(unit front, unit rear, MR front, MR rear) installation ratios [1]."""
        c = math.cos
        r = math.radians
        return (
            self.unit_lever_ratio_front * c(r(self.unit_inclination_front_deg)),
            self.unit_lever_ratio_rear * c(r(self.unit_inclination_rear_deg)),
            self.mr_lever_ratio_front * c(r(self.mr_inclination_front_deg)),
            self.mr_lever_ratio_rear * c(r(self.mr_inclination_rear_deg)),
        )


#: Velocity breakpoints of the passive damper curves [m/s], extension positive.
_DAMPER_V = (-1.0, -0.5, -0.25, -0.1, -0.02, 0.0, 0.02, 0.1, 0.25, 0.5, 1.0)


@dataclass(frozen=True)
class PassiveDamperParams(Params):
    """Hydraulic damper of the spring-damper unit: axial force vs stroke velocity per axle.

    The seed's curves (Fig. 4-19) are not in the text: these are a Baja-class shape with a
    friction plateau near zero velocity (seed Ch. 4.2.3.3), rebound about twice compression,
    digressive above 0.25 m/s, linearly extrapolated beyond +-1 m/s (as the seed
    extrapolated its 1.005 m/s data). Force = curve_scale x c_fac x table.
    """

    velocities_mps: tuple[float, ...] = param(
        _DAMPER_V,
        unit="m/s",
        lo=-10.0,
        hi=10.0,
        length=len(_DAMPER_V),
        source="assumption: covers the seed's 1.005 m/s characterisation range (Ch. 4.2.3.3)",
    )
    forces_front_n: tuple[float, ...] = param(
        (-1000.0, -650.0, -420.0, -250.0, -60.0, 0.0, 60.0, 400.0, 750.0, 1250.0, 2000.0),
        unit="N",
        lo=-2.0e4,
        hi=2.0e4,
        length=len(_DAMPER_V),
        source="assumption: Baja-class curve, tension positive; +-60 N seal friction at "
        "0.02 m/s (seed Ch. 4.2.3.3 'friction around the zero velocity point')",
    )
    forces_rear_n: tuple[float, ...] = param(
        (-1000.0, -650.0, -420.0, -250.0, -60.0, 0.0, 60.0, 400.0, 750.0, 1250.0, 2000.0),
        unit="N",
        lo=-2.0e4,
        hi=2.0e4,
        length=len(_DAMPER_V),
        source="assumption: same shape as the front (the seed says they differ but gives no curve)",
    )
    curve_scale: float = param(
        1.25,
        unit="1",
        lo=0.0,
        hi=20.0,
        source="calibration: scale of the unknown curves so the passive "
        "baseline on the measured Belgian block matches the seed (see config/vehicle.yaml)",
    )
    c_fac: float = param(
        1.0,
        unit="1",
        lo=0.0,
        hi=1.0,
        source="seed Ch. 5.1: passive damping factor (0 = no passive damping, 1 = baseline)",
    )

    def validate(self) -> None:
        v = self.velocities_mps
        if any(b <= a for a, b in pairwise(v)):
            raise ConfigError(
                f"key 'velocities_mps': value {list(v)!r} is not strictly increasing; "
                "expected increasing velocities [m/s]"
            )


@dataclass(frozen=True)
class SensorMountParams(Params):
    """Accelerometer and gyro positions in base_link relative to the sprung CoM [m].

    Seed Table 4-2 / Fig. 4-27 name the places, not the coordinates (the figure is missing).
    Wheel accelerometers (Z) sit at the wheel centres.
    """

    accel_front_middle_m: tuple[float, ...] = param(
        (0.85, 0.0, 0.05),
        unit="m",
        lo=-3.0,
        hi=3.0,
        length=3,
        source="assumption: nose of the frame, 0.25 m ahead of the front axle (eDAQ in the nose, seed Ch. 4.4.1)",
    )
    accel_rear_left_m: tuple[float, ...] = param(
        (-0.80, 0.35, 0.10),
        unit="m",
        lo=-3.0,
        hi=3.0,
        length=3,
        source="assumption: rear frame, left side, just ahead of the rear axle",
    )
    accel_rear_middle_m: tuple[float, ...] = param(
        (-0.80, 0.0, 0.10),
        unit="m",
        lo=-3.0,
        hi=3.0,
        length=3,
        source="assumption: rear frame, on the centre line, just ahead of the rear axle",
    )
    gyro_m: tuple[float, ...] = param(
        (0.0, 0.0, 0.75),
        unit="m",
        lo=-3.0,
        hi=3.0,
        length=3,
        source="assumption: on the roof (seed Table 4-2); rates are the same anywhere on a rigid body",
    )
    imu_m: tuple[float, ...] = param(
        (-0.60, 0.0, 0.20), unit="m", lo=-3.0, hi=3.0, length=3, source="assumption: rear of the body (seed Table 4-2)"
    )


@dataclass(frozen=True)
class VehicleDescription(Params):
    """The vehicle as the controllers see it (see the module docstring)."""

    mass: MassParams = group(MassParams)
    mr_damper: MrDamperLimits = group(MrDamperLimits)
    geometry: GeometryParams = group(GeometryParams)
    installation: InstallationParams = group(InstallationParams)
    passive_damper: PassiveDamperParams = group(PassiveDamperParams)
    sensors: SensorMountParams = group(SensorMountParams)

    @property
    def cg_behind_front_axle_m(self) -> float:
        """Longitudinal distance a from the front axle back to the sprung CoM [m]."""
        return self.mass.cg_from_front_pivot_m - self.geometry.front_axle_from_front_pivot_m


def load_vehicle_description(
    path: str | Path, namespace: str = "", key: str = "graph.vehicle_file"
) -> VehicleDescription:
    """The controllers' part of a vehicle parameter file (section ``/vehicle_simulator``):
    ``path`` as given or a name on the configuration search path (ConfigError naming ``key``
    if absent; the plant's whole file is :func:`baja_sim.api.load_vehicle`'s).

    Groups of the plant alone (springs, tyres, ...) are skipped here; the simulator and
    ``baja config check`` read the whole file strictly. Every group read here is checked
    in full (unknown keys, types, ranges).
    """
    from baja_control.params.loader import node_section, read_yaml
    from baja_control.params.paths import resolve_config

    path = resolve_config(path, key=key)
    origin = str(path)
    section = node_section(read_yaml(path), VEHICLE_SECTION, origin, namespace)
    known = {f.name for f in dataclasses.fields(VehicleDescription)}
    ours: dict[str, Any] = {k: v for k, v in section.items() if str(k).partition(".")[0] in known}
    return VehicleDescription.from_mapping(ours, origin=f"{origin}: /{VEHICLE_SECTION}")


@dataclass(frozen=True)
class ControlGeometry:
    """Where the sensors sit on the body and the points the control acts at.

    All positions in base_link relative to the sprung-mass CoM [m] (x forward, y left,
    z up, REP-103). Corner order [FL, FR, RL, RR].
    """

    body_accel_positions_m: np.ndarray  # (3, 3): front-middle, rear-left, rear-middle
    imu_position_m: np.ndarray  # (3,)
    corner_positions_m: np.ndarray  # (4, 3): body point above each wheel centre [FL, FR, RL, RR]
    damper_ratio: np.ndarray  # (4,) MR damper stroke rate per wheel travel rate [1]

    def __post_init__(self) -> None:
        shapes = {
            "body_accel_positions_m": (3, 3),
            "imu_position_m": (3,),
            "corner_positions_m": (4, 3),
            "damper_ratio": (4,),
        }
        for name, shape in shapes.items():
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise ConfigError(f"ControlGeometry.{name}: {arr!r}; expected finite values of shape {shape}")
            object.__setattr__(self, name, arr)
        if np.any(self.damper_ratio <= 0.0):
            raise ConfigError(f"ControlGeometry.damper_ratio: {self.damper_ratio!r}; expected values > 0")
        a = self.body_accel_positions_m
        if np.linalg.matrix_rank(np.stack([a[1] - a[0], a[2] - a[0]])) < 2:
            raise ConfigError(
                "ControlGeometry.body_accel_positions_m: the three accelerometers are collinear; "
                "rigid-body kinematics needs three non-collinear points"
            )


def corner_xy_m(vehicle: VehicleDescription) -> np.ndarray:
    """(4, 2) wheel positions x, y in base_link from the CoM [m] (wheelbase, tracks, CoM)."""
    geo = vehicle.geometry
    a = vehicle.cg_behind_front_axle_m
    b = geo.wheelbase_m - a
    if not (0.0 < a < geo.wheelbase_m):
        raise ConfigError(
            f"vehicle: CoM is {a:.3f} m behind the front axle; expected between 0 and the wheelbase "
            f"{geo.wheelbase_m} m (check mass.cg_from_front_pivot_m, geometry.*)"
        )
    return np.array(
        [
            [a, geo.track_front_m / 2],
            [a, -geo.track_front_m / 2],
            [-b, geo.track_rear_m / 2],
            [-b, -geo.track_rear_m / 2],
        ]
    )


def control_geometry(vehicle: VehicleDescription) -> ControlGeometry:
    """The control geometry of ``vehicle``.

    The corner points lie in the CoM's horizontal plane (z = 0) above each wheel centre:
    the corner height enters the world-vertical velocity only through roll and pitch
    (products of small angles and rates), and the car side has no static ride height
    without the plant's spring and tyre model.
    """
    s = vehicle.sensors
    _, _, rm_f, rm_r = vehicle.installation.ratios()
    corners = np.zeros((4, 3))
    corners[:, :2] = corner_xy_m(vehicle)
    return ControlGeometry(
        body_accel_positions_m=np.array([s.accel_front_middle_m, s.accel_rear_left_m, s.accel_rear_middle_m]),
        imu_position_m=np.array(s.imu_m),
        corner_positions_m=corners,
        damper_ratio=np.array([rm_f, rm_f, rm_r, rm_r]),
    )


class PassiveDamperModel:
    """Vertical passive damper force [N] (tension +) at vertical relative velocities zsu [m/s]
    (extension +), per corner: ``F_d,z = k_u * scale * curve(k_u * zsu)`` with the unit's
    installation ratio k_u and scale = curve_scale x c_fac (seed eq. 59 needs it)."""

    def __init__(self, vehicle: VehicleDescription) -> None:
        ru_f, ru_r, _, _ = vehicle.installation.ratios()
        pd = vehicle.passive_damper
        self.ru = np.array([ru_f, ru_f, ru_r, ru_r])
        self.scale = pd.curve_scale * pd.c_fac
        self.dv = np.asarray(pd.velocities_mps, dtype=float)
        self.df = np.array([pd.forces_front_n] * 2 + [pd.forces_rear_n] * 2, dtype=float)

    def __call__(self, zsu_mps: np.ndarray) -> np.ndarray:
        zsu = np.ascontiguousarray(zsu_mps, dtype=float)
        if zsu.shape != self.ru.shape:
            raise DataError(f"PassiveDamperModel: zsu shape {zsu.shape}; expected {self.ru.shape}")
        out = np.empty(self.ru.shape[0])
        vertical_forces(zsu, self.ru, self.scale, self.dv, self.df, out)
        return out
