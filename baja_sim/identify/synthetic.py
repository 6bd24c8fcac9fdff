"""Synthetic bench data from known parameters, with noise, for testing the tools.

Each generator returns the columns and metadata of one bench CSV (write it
with :func:`baja_sim.identify.io.write_bench_csv`), produced by the same
physics the identification assumes, so a test can check the tool recovers
the parameters it was given. Defaults are seed values (Table 4-1, Appendix A,
eq. 57-58) where the seed has them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_sim.identify.cg import TiltGeometry
from baja_sim.identify.inertia import PivotGeometry
from baja_sim.vehicle_params import GRAVITY_MPS2

Columns = dict[str, np.ndarray]
Meta = dict[str, float | str]


def tilt_test(
    b_m: float,
    h_above_pivot_m: float,
    geom: TiltGeometry,
    angles_deg: np.ndarray,
    force_noise_n: float,
    rng: np.random.Generator,
    h_drift_m_per_rad: float = 0.0,
) -> tuple[Columns, Meta]:
    """Lift force at each angle by eq. 43 solved for F, plus Gaussian force noise.

    ``h_drift_m_per_rad`` lets the CoM rise with the angle (the seed's driver
    moving), to exercise the convergence report.
    """
    th = np.radians(np.asarray(angles_deg, dtype=float))
    h = h_above_pivot_m + h_drift_m_per_rad * th
    mg = geom.mass_kg * GRAVITY_MPS2
    force = mg * (b_m * np.cos(th) - h * np.sin(th)) / (geom.lift_arm_m * np.cos(th) - geom.lift_height_m * np.sin(th))
    force = force + rng.normal(0.0, force_noise_n, th.size)
    meta: Meta = {
        "test": "tilt",
        "mass_kg": geom.mass_kg,
        "lift_arm_m": geom.lift_arm_m,
        "lift_height_m": geom.lift_height_m,
        "pivot_height_m": geom.pivot_height_m,
    }
    return {"angle_deg": np.asarray(angles_deg, dtype=float), "force_n": force}, meta


def pivot_run(
    inertia_axis_kgm2: float,
    geom: PivotGeometry,
    axis: str,
    stiffness_n_per_m: float,
    damping_ratio: float,
    amplitude_m: float,
    rng: np.random.Generator,
    duration_s: float = 6.0,
    sample_rate_hz: float = 500.0,
    deflection_noise_m: float = 0.0,
    force_noise_n: float = 0.0,
    spring_preload_n: float = 200.0,
    phase_rad: float = 0.3,
) -> tuple[Columns, Meta]:
    """Free decay of the linearised pivot (eq. 46 plus viscous damping): deflection and spring force.

    I_O = I_axis + I_components + M d^2 (eq. 53 inverted); omega_n^2 = k L^2 / I_O
    (eq. 47); deflection x = L theta with theta a damped cosine.
    """
    i_pivot = inertia_axis_kgm2 + geom.fixture_inertia_kgm2 + geom.mass_kg * geom.axis_distance_m**2
    wn = math.sqrt(stiffness_n_per_m * geom.lever_arm_m**2 / i_pivot)
    wd = wn * math.sqrt(1.0 - damping_ratio**2)
    t = np.arange(0.0, duration_s, 1.0 / sample_rate_hz)
    x = amplitude_m * np.exp(-damping_ratio * wn * t) * np.cos(wd * t + phase_rad)
    force = spring_preload_n + stiffness_n_per_m * x
    x_meas = x + rng.normal(0.0, deflection_noise_m, t.size)
    f_meas = force + rng.normal(0.0, force_noise_n, t.size)
    meta: Meta = {
        "test": "pivot oscillation",
        "axis": axis,
        "mass_kg": geom.mass_kg,
        "lever_arm_m": geom.lever_arm_m,
        "axis_distance_m": geom.axis_distance_m,
        "fixture_inertia_kgm2": geom.fixture_inertia_kgm2,
    }
    return {"time_s": t, "deflection_m": x_meas, "spring_force_n": f_meas}, meta


@dataclass(frozen=True)
class SyntheticUnit:
    """A hydro-pneumatic unit with a known spring and damper (defaults: seed rear unit).

    Gas spring: polytropic, F = -P A (L0 / (L0 + x))^n for x <= 0 (x = 0 fully
    extended); gas_length_m = V0 / A = 0.1976 m with n = 1 makes the force at
    half compression (x = -0.08 m) 1330 N as the seed's Fig. 4-17 red line.
    A stiff rebound stop acts for x > 0. Damper: Coulomb-like friction
    (tanh) plus a bilinear (digressive) viscous part, different in
    extension and compression.
    """

    precharge_pa: float = 5.0e5
    piston_diameter_m: float = 0.0449
    gas_length_m: float = 0.1976
    polytropic_n: float = 1.0
    rebound_stop_n_per_m: float = 5.0e5
    friction_n: float = 60.0
    friction_speed_mps: float = 0.002
    knee_mps: float = 0.3
    c_ext_low: float = 3000.0
    c_ext_high: float = 1000.0
    c_comp_low: float = 1500.0
    c_comp_high: float = 600.0

    @property
    def piston_area_m2(self) -> float:
        return math.pi * (0.5 * self.piston_diameter_m) ** 2

    def spring_force(self, x: np.ndarray) -> np.ndarray:
        """Spring force at displacement x [N] (tension positive, so mostly negative)."""
        x = np.asarray(x, dtype=float)
        xc = np.minimum(x, 0.0)
        gas = (
            -self.precharge_pa
            * self.piston_area_m2
            * (self.gas_length_m / (self.gas_length_m + xc)) ** self.polytropic_n
        )
        return gas + self.rebound_stop_n_per_m * np.maximum(x, 0.0)

    def damper_force(self, v: np.ndarray) -> np.ndarray:
        """Damper force at velocity v [N], tension (extension) positive."""
        v = np.asarray(v, dtype=float)
        s = np.abs(v)
        ext = np.where(
            s <= self.knee_mps,
            self.c_ext_low * s,
            self.c_ext_low * self.knee_mps + self.c_ext_high * (s - self.knee_mps),
        )
        comp = np.where(
            s <= self.knee_mps,
            self.c_comp_low * s,
            self.c_comp_low * self.knee_mps + self.c_comp_high * (s - self.knee_mps),
        )
        viscous = np.where(v >= 0.0, ext, -comp)
        return self.friction_n * np.tanh(v / self.friction_speed_mps) + viscous


def rig_sinusoid(
    unit: SyntheticUnit,
    frequency_hz: float,
    rng: np.random.Generator,
    amplitude_m: float = 0.08,
    cycles: float = 1.0,
    sample_rate_hz: float = 1000.0,
    displacement_noise_m: float = 0.0,
    force_noise_n: float = 0.0,
    corner: str = "rear",
) -> tuple[Columns, Meta]:
    """Rig file: x = -a (1 - cos 2 pi f t), from full extension to 2a compression and back."""
    t = np.arange(0.0, cycles / frequency_hz, 1.0 / sample_rate_hz)
    w = 2.0 * math.pi * frequency_hz
    x = -amplitude_m * (1.0 - np.cos(w * t))
    v = -amplitude_m * w * np.sin(w * t)
    f = unit.spring_force(x) + unit.damper_force(v)
    meta: Meta = {
        "test": "spring-damper rig",
        "corner": corner,
        "frequency_hz": frequency_hz,
        "amplitude_m": amplitude_m,
    }
    return {
        "time_s": t,
        "displacement_m": x + rng.normal(0.0, displacement_noise_m, t.size),
        "force_n": f + rng.normal(0.0, force_noise_n, t.size),
    }, meta


#: The seed's rig programme (Ch. 4.2.3.3): 0.01-0.05 Hz, 0.5-1.0 Hz, 2 Hz.
SEED_FREQUENCIES_HZ = (0.01, 0.02, 0.03, 0.04, 0.05, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 2.0)


def study_pitch_runs(rng: np.random.Generator, runs: int = 9) -> list[tuple[Columns, Meta]]:
    """``runs`` pitch oscillations of the study's rig (Appendix A geometry: lever arm 1.5143 m,
    axis 0.72105 m, fixture 2.01 kg m^2, car 251.71 kg; 90.58 kg m^2 about the pivot; spring
    14986 N/m with an 80 N/m spread between runs; 20 um / 2 N noise), amplitudes 5, 7, ... mm:
    (columns, metadata) per run, as :func:`pivot_run` gives them."""
    geometry = PivotGeometry(lever_arm_m=1.5143, axis_distance_m=0.72105, fixture_inertia_kgm2=2.01, mass_kg=251.71)
    return [
        pivot_run(
            90.58,
            geometry,
            "pitch",
            14986.0 + rng.normal(0.0, 80.0),
            0.0006,
            0.005 + 0.002 * i,
            rng,
            deflection_noise_m=2e-5,
            force_noise_n=2.0,
        )
        for i in range(runs)
    ]


def write_examples(out_dir: str, seed: int = 1) -> list[str]:
    """Write a seed-like example data set for all three tools into ``out_dir``.

    Tilt test (Table 4-1 CoM, 2 N force noise, assumed rig L = 1.6 m,
    H = 0.35 m), nine pitch runs (Appendix A geometry, 20 um / 2 N noise) and
    the seed's twelve rig files for the rear unit (Ch. 4.2.3.3, 1 kHz).
    Returns the paths written.
    """
    from pathlib import Path

    from baja_sim.identify.io import write_bench_csv

    rng = np.random.default_rng(seed)
    out = Path(out_dir)
    paths = []
    tilt_geom = TiltGeometry(lift_arm_m=1.60, lift_height_m=0.35, mass_kg=251.71)
    angles = np.array([0.0, 0.0, 3.0, 6.0, 9.0, 12.0, 15.0, 18.0, 21.0, 24.0])
    cols, meta = tilt_test(0.6096, 0.3851, tilt_geom, angles, 2.0, rng)
    paths.append(write_bench_csv(out / "tilt.csv", cols, meta, "tilt test (synthetic)"))
    for i, (cols, meta) in enumerate(study_pitch_runs(rng)):
        paths.append(write_bench_csv(out / f"pitch_run{i + 1}.csv", cols, meta, "pitch oscillation (synthetic)"))
    unit = SyntheticUnit()
    for f in SEED_FREQUENCIES_HZ:
        cols, meta = rig_sinusoid(
            unit, f, rng, cycles=1.0 if f < 0.1 else 3.0, displacement_noise_m=1e-5, force_noise_n=5.0
        )
        paths.append(write_bench_csv(out / f"rear_unit_{f:g}hz.csv", cols, meta, "spring-damper rig (synthetic)"))
    return [str(p) for p in paths]


if __name__ == "__main__":
    import sys

    for written in write_examples(sys.argv[1] if len(sys.argv) > 1 else "identify_examples"):
        print(written)
