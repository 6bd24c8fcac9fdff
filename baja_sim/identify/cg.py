"""Centre of mass from a tilt test (seed Ch. 4.2.1, eq. 43, Fig. 4-3).

The car pivots about a transverse axis R at the front and is lifted at the
rear by a vertical force F at a point L behind R and H above R (both measured
in the car's own frame, i.e. when level). Moments about R at lift angle theta
(seed eq. 43, rear up positive)::

    L F cos(theta) - H F sin(theta) - m g b cos(theta) + m g h sin(theta) = 0

At theta = 0 this gives the longitudinal CoM position b = L F0 / (m g); at
theta > 0, with that b, the height above the pivot axis

    h(theta) = H F / (m g) + (b - L F / (m g)) / tan(theta).

A force error dF moves h by about L dF / (m g tan theta), so small angles are
unreliable: h is averaged with weights tan(theta)^2 (inverse variance for a
constant force error) over the angles >= ``min_angle_deg``. The spread of the
per-angle h (half the range, as the seed's "+-15 mm") is the stated
uncertainty; the seed's h did not converge (driver moving), so convergence is
reported, not required.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from baja_control.errors import DataError
from baja_sim.identify.io import BenchTable
from baja_sim.vehicle_params import GRAVITY_MPS2

#: Angles below this are "level" readings [deg].
LEVEL_TOL_DEG = 0.05


@dataclass(frozen=True)
class TiltGeometry:
    """Tilt-rig geometry, all in the car frame when level.

    lift_arm_m: L, horizontal distance from pivot R to the lift point [m];
    lift_height_m: H, height of the lift point above the pivot axis [m];
    mass_kg: m, mass of the tilted body (sprung mass with driver) [kg];
    pivot_height_m: height of the pivot axis above the ground when level [m],
    added to h so the result is the CoM height above ground.
    """

    lift_arm_m: float
    lift_height_m: float
    mass_kg: float
    pivot_height_m: float = 0.0

    def check(self, origin: str) -> None:
        for name, value, lo in (("lift_arm_m", self.lift_arm_m, 0.0), ("mass_kg", self.mass_kg, 0.0)):
            if not np.isfinite(value) or value <= lo:
                raise DataError(f"{origin}: {name} = {value!r}; expected a finite value > {lo}")
        for name, value in (("lift_height_m", self.lift_height_m), ("pivot_height_m", self.pivot_height_m)):
            if not np.isfinite(value):
                raise DataError(f"{origin}: {name} = {value!r}; expected a finite number [m]")


@dataclass(frozen=True)
class CgResult:
    """Identified CoM. Lengths in metres; h is above ground (pivot_height_m added)."""

    source: str
    mass_kg: float
    b_m: float  # CoM behind the pivot R along the car
    h_m: float  # weighted mean height above ground
    h_uncertainty_m: float  # half the range of per-angle h (seed's +- figure)
    h_std_m: float  # sample standard deviation of per-angle h
    angles_deg: np.ndarray  # angles used for h
    h_per_angle_m: np.ndarray  # h at each of those angles
    converged: bool  # per-angle h over the upper half of angles within tolerance
    convergence_drift_m: float  # mean h of upper half of angles minus lower half
    level_force_n: float  # mean lift force at theta = 0
    pivot_height_m: float  # added to h; 0 means h is above the pivot axis, not the ground

    def summary(self) -> dict[str, object]:
        return {
            "source": self.source,
            "mass_kg": self.mass_kg,
            "cg_from_front_pivot_m": self.b_m,
            "cg_height_m": self.h_m,
            "cg_height_uncertainty_m": self.h_uncertainty_m,
            "cg_height_std_m": self.h_std_m,
            "pivot_height_m": self.pivot_height_m,
            "converged": self.converged,
            "convergence_drift_m": self.convergence_drift_m,
            "angles_deg": self.angles_deg,
            "h_per_angle_m": self.h_per_angle_m,
        }


def height_per_angle(angle_rad: np.ndarray, force_n: np.ndarray, b_m: float, geom: TiltGeometry) -> np.ndarray:
    """h above the pivot axis at each angle from eq. 43 [m]; angles must be non-zero."""
    mg = geom.mass_kg * GRAVITY_MPS2
    return geom.lift_height_m * force_n / mg + (b_m - geom.lift_arm_m * force_n / mg) / np.tan(angle_rad)


def identify_cg(
    angle_deg: np.ndarray,
    force_n: np.ndarray,
    geom: TiltGeometry,
    source: str = "<arrays>",
    min_angles: int = 3,
    min_angle_deg: float = 3.0,
    convergence_tol_m: float = 0.010,
) -> CgResult:
    """Identify b and h from tilt-test rows (angle [deg], vertical lift force [N])."""
    geom.check(source)
    angle_deg = np.asarray(angle_deg, dtype=float)
    force_n = np.asarray(force_n, dtype=float)
    if angle_deg.shape != force_n.shape or angle_deg.ndim != 1:
        raise DataError(f"{source}: angle and force columns differ in shape {angle_deg.shape} vs {force_n.shape}")
    if not (np.all(np.isfinite(angle_deg)) and np.all(np.isfinite(force_n))):
        raise DataError(f"{source}: angle_deg/force_n contain NaN or inf; expected finite numbers")
    if np.any(angle_deg < -LEVEL_TOL_DEG) or np.any(angle_deg >= 80.0):
        raise DataError(
            f"{source}: angle_deg range [{angle_deg.min()!r}, {angle_deg.max()!r}]; "
            "expected 0 <= angle < 80 deg (rear lifted, 0 = level)"
        )
    if np.any(force_n <= 0.0):
        raise DataError(f"{source}: force_n has values <= 0 (min {force_n.min()!r}); expected a lifting force > 0 N")
    level = np.abs(angle_deg) <= LEVEL_TOL_DEG
    if not np.any(level):
        raise DataError(f"{source}: no level reading (angle_deg = 0); expected one to fix b (seed eq. 43 at theta = 0)")
    used = angle_deg >= min_angle_deg
    n_angles = np.unique(np.round(angle_deg[used], 6)).size
    if n_angles < min_angles:
        raise DataError(
            f"{source}: {n_angles} distinct lift angle(s) >= {min_angle_deg} deg; "
            f"expected at least {min_angles} to estimate h and its convergence"
        )
    mg = geom.mass_kg * GRAVITY_MPS2
    f0 = float(np.mean(force_n[level]))
    b = geom.lift_arm_m * f0 / mg
    if not 0.0 < b < geom.lift_arm_m:
        raise DataError(
            f"{source}: level force {f0:.1f} N gives b = {b:.4f} m; expected 0 < b < lift_arm_m "
            f"= {geom.lift_arm_m} m (check mass_kg and the force units)"
        )
    order = np.argsort(angle_deg[used], kind="stable")
    ang = angle_deg[used][order]
    h_rel = height_per_angle(np.radians(ang), force_n[used][order], b, geom)
    h = h_rel + geom.pivot_height_m
    w = np.tan(np.radians(ang)) ** 2
    h_mean = float(np.sum(w * h) / np.sum(w))
    half = len(h) // 2
    drift = float(np.mean(h[half:]) - np.mean(h[:half])) if half else 0.0
    upper = h[half:]
    return CgResult(
        source=source,
        mass_kg=geom.mass_kg,
        b_m=b,
        h_m=h_mean,
        h_uncertainty_m=float(0.5 * (h.max() - h.min())),
        h_std_m=float(np.std(h, ddof=1)) if h.size > 1 else 0.0,
        angles_deg=ang,
        h_per_angle_m=h,
        converged=bool(upper.max() - upper.min() <= convergence_tol_m),
        convergence_drift_m=drift,
        level_force_n=f0,
        pivot_height_m=geom.pivot_height_m,
    )


def identify_cg_table(table: BenchTable, **kwargs: Any) -> CgResult:
    """Tilt test from a bench CSV (columns angle_deg, force_n; metadata see docs)."""
    geom = TiltGeometry(
        lift_arm_m=table.number("lift_arm_m"),
        lift_height_m=table.number("lift_height_m"),
        mass_kg=table.number("mass_kg"),
        pivot_height_m=table.number("pivot_height_m", 0.0),
    )
    return identify_cg(table.column("angle_deg"), table.column("force_n"), geom, source=table.path, **kwargs)
