"""Tilt-test CoM (seed eq. 43): closed-form recovery, noisy recovery, bad data."""

from __future__ import annotations

import re

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_sim.identify.cg import TiltGeometry, identify_cg, identify_cg_table
from baja_sim.identify.io import read_bench_csv
from baja_sim.identify.synthetic import tilt_test
from baja_sim.vehicle_params import GRAVITY_MPS2

#: Seed Table 4-1 CoM; the tilt rig geometry is an assumption (the seed gives none).
B_TRUE, H_TRUE = 0.6096, 0.3851
TILT_GEOM = TiltGeometry(lift_arm_m=1.60, lift_height_m=0.35, mass_kg=251.71)


def test_noiseless_tilt_recovers_b_and_h_exactly(rng):
    cols, _ = tilt_test(B_TRUE, H_TRUE, TILT_GEOM, np.array([0.0, 5.0, 10.0, 15.0, 20.0]), 0.0, rng)
    res = identify_cg(cols["angle_deg"], cols["force_n"], TILT_GEOM)
    assert res.b_m == pytest.approx(B_TRUE, abs=1e-12)
    assert res.h_m == pytest.approx(H_TRUE, abs=1e-12)
    np.testing.assert_allclose(res.h_per_angle_m, H_TRUE, atol=1e-12)
    assert res.converged and res.h_uncertainty_m < 1e-12


def test_level_reading_gives_b_by_moment_balance(rng):
    # Independent statement of eq. 43 at theta = 0: L F0 = m g b.
    f0 = 950.0
    res = identify_cg(np.array([0.0, 5.0, 10.0, 15.0]), np.array([f0, 900.0, 850.0, 800.0]), TILT_GEOM)
    assert res.b_m == pytest.approx(TILT_GEOM.lift_arm_m * f0 / (TILT_GEOM.mass_kg * GRAVITY_MPS2))


def test_noisy_tilt_recovers_com_within_tolerance(tmp_path, rng, bench):
    # 2 N force noise (about 0.2 % of the lift force): b within 3 mm, h within 12 mm over 20 trials.
    errs_b, errs_h = [], []
    for i in range(20):
        res = identify_cg_table(read_bench_csv(bench.write_tilt(tmp_path / f"t{i}.csv", rng)))
        errs_b.append(res.b_m - B_TRUE)
        errs_h.append(res.h_m - H_TRUE)
        assert res.h_uncertainty_m > 0.0
    assert np.max(np.abs(errs_b)) < 0.003
    assert np.max(np.abs(errs_h)) < 0.012
    assert abs(np.mean(errs_h)) < 0.004  # no bias


def test_driver_moving_is_reported_as_not_converged(tmp_path, rng, bench):
    # CoM rises 0.1 m per rad of tilt (6 mm per 3.4 deg), as the seed suspects of the driver.
    res = identify_cg_table(read_bench_csv(bench.write_tilt(tmp_path / "t.csv", rng, noise_n=0.0, drift=0.1)))
    assert not res.converged
    assert res.convergence_drift_m > 0.01
    assert res.h_uncertainty_m > 0.015


def test_pivot_height_is_added():
    geom = TiltGeometry(TILT_GEOM.lift_arm_m, TILT_GEOM.lift_height_m, TILT_GEOM.mass_kg, pivot_height_m=0.25)
    cols, _ = tilt_test(B_TRUE, H_TRUE, TILT_GEOM, np.array([0.0, 6.0, 12.0, 18.0]), 0.0, np.random.default_rng(0))
    res = identify_cg(cols["angle_deg"], cols["force_n"], geom)
    assert res.h_m == pytest.approx(H_TRUE + 0.25, abs=1e-12)


def test_too_few_angles_is_a_clear_error():
    with pytest.raises(DataError, match="distinct lift angle"):
        identify_cg(np.array([0.0, 5.0, 10.0]), np.array([950.0, 900.0, 850.0]), TILT_GEOM)


def test_small_angles_do_not_count():
    with pytest.raises(DataError, match=re.escape(">= 3.0 deg")):
        identify_cg(np.array([0.0, 1.0, 2.0, 10.0, 15.0]), np.full(5, 900.0), TILT_GEOM)


def test_missing_level_reading_is_an_error():
    with pytest.raises(DataError, match="no level reading"):
        identify_cg(np.array([5.0, 10.0, 15.0, 20.0]), np.full(4, 900.0), TILT_GEOM)


def test_nan_in_csv_is_an_error(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text(
        "# mass_kg: 251.71\n# lift_arm_m: 1.6\n# lift_height_m: 0.35\nangle_deg,force_n\n0,950\n5,nan\n10,850\n15,800\n"
    )
    with pytest.raises(DataError, match=r"bad.csv:6: column 'force_n' value 'nan' is not finite"):
        read_bench_csv(path)


def test_implausible_level_force_is_an_error():
    # Force in kgf instead of N: b far too small is fine, but negative/zero force is not.
    with pytest.raises(DataError, match="lifting force > 0"):
        identify_cg(np.array([0.0, 5.0, 10.0, 15.0]), np.array([950.0, 0.0, 850.0, 800.0]), TILT_GEOM)
    with pytest.raises(DataError, match="expected 0 < b < lift_arm_m"):
        identify_cg(np.array([0.0, 5.0, 10.0, 15.0]), np.array([9500.0, 900.0, 850.0, 800.0]), TILT_GEOM)
