"""Shared synthetic bench data for the identification tests (seed-like values)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from baja_sim.identify import synthetic as syn
from baja_sim.identify.cg import TiltGeometry
from baja_sim.identify.inertia import PivotGeometry
from baja_sim.identify.io import write_bench_csv

#: Seed Table 4-1 CoM; tilt rig geometry is an assumption (the seed gives none).
B_TRUE, H_TRUE = 0.6096, 0.3851
TILT_GEOM = TiltGeometry(lift_arm_m=1.60, lift_height_m=0.35, mass_kg=251.71)
#: Pitch rig as implied by Appendix A Table A-2 (see test_appendix_a.py).
PITCH_GEOM = PivotGeometry(lever_arm_m=1.5143, axis_distance_m=0.72105, fixture_inertia_kgm2=2.01, mass_kg=251.71)
I_PITCH_TRUE = 90.58
RIG_FREQS_HZ = (0.01, 0.02, 0.05, 0.5, 0.8, 1.0, 2.0)


def write_tilt(
    path: Path, rng: np.random.Generator, noise_n: float = 2.0, drift: float = 0.0, angles: np.ndarray | None = None
) -> Path:
    if angles is None:
        angles = np.array([0.0, 0.0, 4.0, 8.0, 12.0, 16.0, 20.0, 24.0])
    cols, meta = syn.tilt_test(B_TRUE, H_TRUE, TILT_GEOM, angles, noise_n, rng, drift)
    return write_bench_csv(path, cols, meta, "tilt test")


def write_pitch_runs(dirpath: Path, rng: np.random.Generator, n: int = 4, **kw: float) -> list[Path]:
    paths = []
    for i in range(n):
        k = 14986.0 + rng.normal(0.0, 80.0)
        cols, meta = syn.pivot_run(I_PITCH_TRUE, PITCH_GEOM, "pitch", k, 0.02, 0.01 * (1 + 0.2 * i), rng, **kw)
        paths.append(write_bench_csv(dirpath / f"pitch_{i}.csv", cols, meta, "pitch run"))
    return paths


def write_rig(
    dirpath: Path,
    rng: np.random.Generator,
    unit: syn.SyntheticUnit,
    freqs: tuple[float, ...] = RIG_FREQS_HZ,
    corner: str = "rear",
) -> list[Path]:
    paths = []
    for f in freqs:
        slow = f < 0.1
        cols, meta = syn.rig_sinusoid(
            unit,
            f,
            rng,
            cycles=1.0 if slow else 2.0,
            sample_rate_hz=100.0 if slow else 1000.0,
            displacement_noise_m=1e-5,
            force_noise_n=5.0,
            corner=corner,
        )
        paths.append(write_bench_csv(dirpath / f"rig_{f:g}hz.csv", cols, meta, "spring-damper rig"))
    return paths


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20260613)


@pytest.fixture(scope="session")
def bench():
    """The constants and writers above, for tests (importlib mode cannot import conftest)."""
    from types import SimpleNamespace

    return SimpleNamespace(
        B_TRUE=B_TRUE,
        H_TRUE=H_TRUE,
        TILT_GEOM=TILT_GEOM,
        PITCH_GEOM=PITCH_GEOM,
        I_PITCH_TRUE=I_PITCH_TRUE,
        RIG_FREQS_HZ=RIG_FREQS_HZ,
        write_tilt=write_tilt,
        write_pitch_runs=write_pitch_runs,
        write_rig=write_rig,
    )
