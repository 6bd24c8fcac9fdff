"""Spring-damper unit characterisation (seed Ch. 4.2.3): curves recovered from synthetic rig data."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_sim.identify.io import BenchTable, read_bench_csv
from baja_sim.identify.synthetic import SyntheticUnit, rig_sinusoid
from baja_sim.identify.unit import identify_unit

UNIT = SyntheticUnit()  # seed rear unit: 5 bar, 44.9 mm piston, 1330 N at half compression


@pytest.fixture(scope="module")
def rear_result(tmp_path_factory, bench):
    rng = np.random.default_rng(7)
    paths = bench.write_rig(tmp_path_factory.mktemp("rig"), rng, UNIT)
    return identify_unit([read_bench_csv(p) for p in paths], "rear", 5.0e5, 0.0449, extrapolate_to_mps=2.0)


def test_synthetic_unit_matches_seed_figures():
    # eq. 58: 791.7 N preload; Fig. 4-17 red line: about -1330 N at half compression.
    assert -float(UNIT.spring_force(0.0)) == pytest.approx(791.7, abs=0.05)
    assert float(UNIT.spring_force(-0.08)) == pytest.approx(-1330.0, abs=2.0)
    assert 2 * math.pi * 2.0 * 0.08 == pytest.approx(1.005, abs=0.001)  # seed's peak velocity


def test_spring_curve_is_recovered(rear_result):
    s = rear_result.spring
    true = UNIT.spring_force(s.displacement_m)
    # Within 0.5 % (bin averaging of a convex curve, 5 N load-cell noise).
    np.testing.assert_allclose(s.force_n, true, rtol=0.005)
    # Hysteresis half-width = damper force at the slow stroke's speed (friction + viscous).
    half = 0.5 * (s.rebound_force_n - s.compression_force_n)
    assert np.median(half) == pytest.approx(float(UNIT.damper_force(0.0035)), rel=0.15)


def test_preload_matches_p_times_a(rear_result):
    p = rear_result.preload
    assert p.expected_n == pytest.approx(791.7, abs=0.05)  # eq. 58
    assert p.ok and abs(p.relative_error) < 0.01
    assert p.effective_precharge_pa == pytest.approx(5.0e5, rel=0.01)


def test_preload_check_flags_a_wrong_precharge(tmp_path, bench):
    paths = bench.write_rig(tmp_path, np.random.default_rng(3), UNIT, freqs=(0.01, 1.0))
    res = identify_unit([read_bench_csv(p) for p in paths], "front", 6.0e5, 0.0449)
    assert not res.preload.ok
    assert res.preload.relative_error == pytest.approx(791.7 / 950.0 - 1.0, abs=0.01)


def test_damper_points_lie_on_the_true_curve(rear_result):
    d = rear_result.damper
    meas = ~d.extrapolated
    v, f = d.velocity_mps[meas], d.force_n[meas]
    true = UNIT.damper_force(v)
    # 1.5 % or 8 N, whichever is larger (spring subtraction and noise).
    assert np.all(np.abs(f - true) <= np.maximum(0.015 * np.abs(true), 8.0))
    assert np.all(np.diff(d.velocity_mps) > 0) and 0.0 in d.velocity_mps
    assert d.max_measured_speed_mps == pytest.approx(1.005, abs=0.02)


def test_friction_near_zero_velocity(rear_result):
    d = rear_result.damper
    # Slowest file peaks at 2 pi 0.01 0.08 = 5 mm/s: true force there about +-(59 + 15) N.
    assert d.friction_extension_n == pytest.approx(float(UNIT.damper_force(0.0049)), abs=8.0)
    assert d.friction_compression_n == pytest.approx(float(UNIT.damper_force(-0.0049)), abs=8.0)


def test_extrapolation_is_flagged_and_follows_the_trend(rear_result):
    d = rear_result.damper
    assert d.extrapolated.tolist() == [True] + [False] * (d.velocity_mps.size - 2) + [True]
    assert d.velocity_mps[0] == -2.0 and d.velocity_mps[-1] == 2.0
    # Above the 0.3 m/s knee the true curve is linear, so the linear extension should hit it.
    np.testing.assert_allclose(d.force_n[[0, -1]], UNIT.damper_force(np.array([-2.0, 2.0])), rtol=0.02)
    assert np.all(np.abs(d.velocity_mps[~d.extrapolated]) <= d.max_measured_speed_mps)


def test_no_extrapolation_when_off(tmp_path, bench):
    paths = bench.write_rig(tmp_path, np.random.default_rng(4), UNIT, freqs=(0.01, 0.5, 1.0))
    res = identify_unit([read_bench_csv(p) for p in paths], "rear", 5.0e5, 0.0449, extrapolate_to_mps=0.0)
    assert not res.damper.extrapolated.any()


def test_single_file_is_an_error(tmp_path, bench):
    paths = bench.write_rig(tmp_path, np.random.default_rng(5), UNIT, freqs=(0.01,))
    with pytest.raises(DataError, match="at least 2"):
        identify_unit([read_bench_csv(paths[0])], "rear", 5.0e5, 0.0449)


def test_no_stroke_is_an_error():
    t = np.arange(0.0, 10.0, 0.01)
    flat = BenchTable(
        "flat", {}, {"time_s": t, "displacement_m": np.full(t.size, -0.08), "force_n": np.full(t.size, -1330.0)}
    )
    cols, meta = rig_sinusoid(UNIT, 1.0, np.random.default_rng(0))
    with pytest.raises(DataError, match="expected a stroke"):
        identify_unit([flat, BenchTable("ok", meta, cols)], "rear", 5.0e5, 0.0449)


def test_half_stroke_is_not_enough_for_the_spring(tmp_path):
    cols, meta = rig_sinusoid(UNIT, 0.01, np.random.default_rng(0), cycles=0.45, sample_rate_hz=100.0)
    fast = rig_sinusoid(UNIT, 1.0, np.random.default_rng(1))
    with pytest.raises(DataError, match="compression and rebound"):
        identify_unit([BenchTable("half", meta, cols), BenchTable("fast", fast[1], fast[0])], "rear", 5.0e5, 0.0449)


def test_non_monotonic_time_is_an_error():
    cols, meta = rig_sinusoid(UNIT, 1.0, np.random.default_rng(0))
    cols["time_s"][10:20] = cols["time_s"][10:20][::-1]
    fast = rig_sinusoid(UNIT, 0.5, np.random.default_rng(1))
    with pytest.raises(DataError, match="not strictly increasing"):
        identify_unit([BenchTable("bad", meta, cols), BenchTable("ok", fast[1], fast[0])], "rear", 5.0e5, 0.0449)


def test_gas_column_is_recovered(rear_result):
    # Seed rear unit: 1330 N at half compression with the 791.7 N preload -> L0 = 0.1976 m.
    assert rear_result.gas.gas_column_m == pytest.approx(UNIT.gas_length_m, rel=0.005)
    assert rear_result.gas.rms_residual_n < 10.0


def test_resampled_damper_table_follows_the_curve_and_flags_extrapolation(rear_result):
    from baja_sim.identify.unit import resample_damper

    breakpoints = (-1.5, -0.5, 0.0, 0.5, 1.5)
    forces, beyond = resample_damper(rear_result.damper, breakpoints)
    assert beyond.tolist() == [True, False, False, False, True]
    np.testing.assert_allclose(forces[1::2], UNIT.damper_force(np.array([-0.5, 0.5])), rtol=0.02)
    assert forces[2] == 0.0
    with pytest.raises(DataError, match="extrapolate_to_mps"):
        resample_damper(rear_result.damper, (-3.0, 0.0, 3.0))
