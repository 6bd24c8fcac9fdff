"""Spring-pivot inertia (seed eq. 44-53): recovery from synthetic runs, eq. 51, bad data."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_sim.identify.inertia import (
    damping_ratio_as_printed,
    damping_ratio_from_log_decrement,
    fit_oscillation,
    identify_inertia,
    identify_run,
)
from baja_sim.identify.io import BenchTable, read_bench_csv, write_bench_csv
from baja_sim.identify.synthetic import pivot_run


@pytest.mark.parametrize("zeta", [0.0005, 0.02, 0.1])
def test_noiseless_run_recovers_inertia_and_damping(bench, rng, zeta):
    cols, meta = pivot_run(
        bench.I_PITCH_TRUE, bench.PITCH_GEOM, "pitch", 14986.0, zeta, 0.01, rng, duration_s=8.0 if zeta < 0.05 else 3.0
    )
    run = identify_run(BenchTable("mem", meta, cols), bench.PITCH_GEOM)
    assert run.inertia_axis_kgm2 == pytest.approx(bench.I_PITCH_TRUE, rel=1e-6)
    assert run.spring_stiffness_n_per_m == pytest.approx(14986.0, rel=1e-9)
    assert run.damping_ratio == pytest.approx(zeta, rel=1e-4)
    # Closed form: undamped period 2 pi sqrt(I_O / (k L^2)) (eq. 48).
    g = bench.PITCH_GEOM
    i_o = bench.I_PITCH_TRUE + g.fixture_inertia_kgm2 + g.mass_kg * g.axis_distance_m**2
    assert run.undamped_period_s == pytest.approx(2 * math.pi * math.sqrt(i_o / (14986.0 * g.lever_arm_m**2)), rel=1e-7)


def test_noisy_runs_average_within_tolerance(tmp_path, bench, rng):
    # LVDT noise 20 um on a 10 mm swing, load-cell noise 2 N: mean of 4 runs within 0.4 kg m^2 (0.45 %).
    paths = bench.write_pitch_runs(tmp_path, rng, n=4, deflection_noise_m=2e-5, force_noise_n=2.0)
    res = identify_inertia([read_bench_csv(p) for p in paths])
    assert res.axis == "pitch" and len(res.runs) == 4
    assert res.inertia_kgm2 == pytest.approx(bench.I_PITCH_TRUE, abs=0.4)
    assert 0.0 < res.inertia_std_kgm2 < 0.5
    for run in res.runs:
        assert run.damping_ratio == pytest.approx(0.02, abs=0.001)
        assert run.fit_r2 > 0.99


def test_angular_rate_trace_with_stated_stiffness(bench, rng):
    # The IMU rate is a damped sinusoid with the same period and decrement as the deflection.
    cols, meta = pivot_run(bench.I_PITCH_TRUE, bench.PITCH_GEOM, "pitch", 15000.0, 0.03, 0.01, rng)
    t, x = cols["time_s"], cols["deflection_m"]
    rate = np.gradient(x / bench.PITCH_GEOM.lever_arm_m, t)
    meta = dict(meta, spring_stiffness_n_per_m=15000.0)
    run = identify_run(BenchTable("mem", meta, {"time_s": t, "angular_rate_radps": rate}), bench.PITCH_GEOM)
    assert run.inertia_axis_kgm2 == pytest.approx(bench.I_PITCH_TRUE, abs=0.1)


def test_fit_window_cuts_off_the_push(bench, rng):
    cols, meta = pivot_run(bench.I_PITCH_TRUE, bench.PITCH_GEOM, "pitch", 14986.0, 0.02, 0.01, rng)
    y = cols["deflection_m"].copy()
    y[cols["time_s"] < 0.8] = 0.02  # operator holding the body before release
    cols = dict(cols, deflection_m=y, spring_force_n=200.0 + 14986.0 * y)
    with pytest.raises(DataError):
        identify_run(BenchTable("mem", meta, cols), bench.PITCH_GEOM)
    run = identify_run(BenchTable("mem", dict(meta, fit_start_s=0.8), cols), bench.PITCH_GEOM)
    assert run.inertia_axis_kgm2 == pytest.approx(bench.I_PITCH_TRUE, rel=1e-4)


def test_eq51_standard_form_inverts_the_decrement_and_printed_form_does_not():
    for zeta in (0.0006, 0.02, 0.2):
        delta = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)  # decrement of a viscous oscillator
        assert damping_ratio_from_log_decrement(delta) == pytest.approx(zeta, rel=1e-12)
        assert damping_ratio_as_printed(delta) != pytest.approx(zeta, rel=0.05)


def test_non_monotonic_time_is_an_error(tmp_path, bench, rng):
    cols, meta = pivot_run(bench.I_PITCH_TRUE, bench.PITCH_GEOM, "pitch", 14986.0, 0.02, 0.01, rng)
    cols["time_s"][100] = cols["time_s"][98]
    path = write_bench_csv(tmp_path / "run.csv", cols, meta, "pitch")
    with pytest.raises(DataError, match="not strictly increasing"):
        identify_inertia([read_bench_csv(path)])


def test_noise_only_trace_is_no_clear_oscillation(bench, rng):
    t = np.arange(0.0, 5.0, 0.002)
    meta = {"axis": "pitch", "spring_stiffness_n_per_m": 15000.0}
    table = BenchTable("noise", meta, {"time_s": t, "deflection_m": rng.normal(0.0, 1e-3, t.size)})
    with pytest.raises(DataError, match="no clear oscillation"):
        identify_run(table, bench.PITCH_GEOM)


def test_too_few_cycles_is_an_error():
    t = np.arange(0.0, 1.2, 0.002)  # 2.4 periods of 0.5 s
    with pytest.raises(DataError, match="full cycle"):
        fit_oscillation(t, np.cos(2 * math.pi * 2.0 * t), "short")


def test_growing_amplitude_is_an_error():
    t = np.arange(0.0, 4.0, 0.002)
    with pytest.raises(DataError, match="amplitude grows"):
        fit_oscillation(t, np.exp(0.3 * t) * np.cos(2 * math.pi * 2.0 * t), "growing")


def test_nan_trace_is_an_error(bench):
    t = np.arange(0.0, 4.0, 0.002)
    y = np.cos(2 * math.pi * 2.0 * t)
    y[50] = np.nan
    with pytest.raises(DataError, match="NaN"):
        fit_oscillation(t, y, "nan")


def test_runs_of_different_axes_are_rejected(tmp_path, bench, rng):
    a = pivot_run(bench.I_PITCH_TRUE, bench.PITCH_GEOM, "pitch", 14986.0, 0.02, 0.01, rng)
    b = pivot_run(bench.I_PITCH_TRUE, bench.PITCH_GEOM, "roll", 14986.0, 0.02, 0.01, rng)
    tabs = [BenchTable("a", a[1], a[0]), BenchTable("b", b[1], b[0])]
    with pytest.raises(DataError, match="expected runs of one axis"):
        identify_inertia(tabs)
