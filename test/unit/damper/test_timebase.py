"""Time base of damper files: rounded logger stamps pass, gaps and rate changes do not."""

import json

import numpy as np
import pytest

from baja_control.damper import fitting, io
from baja_control.damper.timebase import PERIOD_TOLERANCE, regular_grid
from baja_control.errors import DataError
from baja_sim.cli.main import main
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import SYNTHETIC_LABEL, ReferenceDamper

RATE_HZ = 500.8


def _write(path, t_text, x, i, f):
    """CSV with the time column as given text (e.g. 6 significant digits) and 9 for the rest."""
    rows = [f"{tt},{a:.9g},{b:.9g},{c:.9g}" for tt, a, b, c in zip(t_text, x, i, f)]
    path.write_text(f"# {SYNTHETIC_LABEL}\n" + ",".join(io.COLUMNS) + "\n" + "\n".join(rows) + "\n")


@pytest.fixture(scope="module")
def logger_run():
    """3 s of SYNTHETIC Random #1 at 500.8 Hz starting at t = 12 s, so that 6 significant digits
    round the stamps to 0.1 ms (periods read 0.0019 or 0.0020 s)."""
    t, x, v = excitation.random_displacement("random1", 3.0)
    t_true = 12.0 + np.arange(t.size) / RATE_HZ
    x = np.interp(t_true - 12.0, t, x)
    v = np.interp(t_true - 12.0, t, v)
    rec = ReferenceDamper(seed=3).run(t_true, x, v, 1.0)
    return t_true, rec


def test_six_significant_digit_stamps_are_a_jittered_regular_grid(logger_run):
    t_true, _ = logger_run
    stamps = np.array([float(f"{s:.6g}") for s in t_true])
    periods = np.round(np.diff(stamps), 7)
    assert set(periods) == {0.0019, 0.0020}  # what the file shows
    tb = regular_grid(stamps)
    assert tb.period_s == pytest.approx(1.0 / RATE_HZ, rel=1e-5)
    assert np.max(np.abs(tb.time_s - t_true)) < 0.1e-4  # a tenth of the 0.1 ms rounding step: the fit averages it out
    assert tb.max_stamp_deviation_s <= 0.5e-4 + 1e-6


def test_rounded_file_fits_like_the_exact_one(tmp_path, logger_run, capsys):
    t_true, rec = logger_run
    rounded, exact = tmp_path / "rounded.csv", tmp_path / "exact.csv"
    _write(rounded, [f"{s:.6g}" for s in t_true], rec.displacement_m, rec.current_a, rec.force_n)
    _write(exact, [f"{s:.12g}" for s in t_true], rec.displacement_m, rec.current_a, rec.force_n)
    out = {}
    for name, p in (("rounded", rounded), ("exact", exact)):
        rc = main(["damper", "fit", "--model", "bingham", "--data", str(p), "--json"])
        assert rc == 0
        out[name] = json.loads(capsys.readouterr().out)
    assert out["rounded"]["time_base"]["sample_rate_hz"] == pytest.approx(RATE_HZ, rel=1e-5)
    assert out["rounded"]["time_base"]["max_stamp_deviation_s"] > 1e-5  # the stamps were rounded
    assert out["exact"]["time_base"]["max_stamp_deviation_s"] < 1e-9
    assert out["rounded"]["nrms_pct"] == pytest.approx(out["exact"]["nrms_pct"], rel=1e-4)


def _cli_error(capsys, path):
    rc = main(["damper", "fit", "--model", "bingham", "--data", str(path)])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    return err


def test_lost_sample_is_refused_naming_file_and_line(tmp_path, logger_run, capsys):
    t_true, rec = logger_run
    keep = np.ones(t_true.size, bool)
    keep[700] = False  # sample 700 lost: data row 700 (0-based) is file line 703 after the drop
    p = tmp_path / "gap.csv"
    _write(p, [f"{s:.6g}" for s in t_true[keep]], rec.displacement_m[keep], rec.current_a[keep], rec.force_n[keep])
    err = _cli_error(capsys, p)
    # file lines: 1 comment, 2 header, data row k on line k + 3; the long period ends at row 700
    assert f"{p} line 703: sample period" in err and "expected within 40.0%" in err


def test_reversed_time_is_refused_naming_file_and_line(tmp_path, logger_run, capsys):
    t_true, rec = logger_run
    t = t_true.copy()
    t[[300, 301]] = t[[301, 300]]
    p = tmp_path / "reversed.csv"
    _write(p, [f"{s:.9g}" for s in t], rec.displacement_m, rec.current_a, rec.force_n)
    err = _cli_error(capsys, p)
    assert f"{p} line 304: time_s does not increase" in err


def test_rate_change_part_way_is_refused(logger_run):
    """Periods 4 % apart pass the period test one by one; the stamps still leave any grid."""
    n = 1500
    t = np.concatenate([np.arange(n) / 500.0, (n - 1) / 500.0 + np.arange(1, n + 1) / 520.0])
    with pytest.raises(DataError, match=r"sample \d+: time stamp .* off the regular .* Hz grid"):
        regular_grid(t)


def test_tolerance_is_a_parameter_with_a_sane_range(logger_run):
    t_true, _ = logger_run
    stamps = np.array([float(f"{s:.6g}") for s in t_true])
    with pytest.raises(DataError, match=r"sample period .* expected within 4\.0%"):
        regular_grid(stamps, tolerance=0.02)  # 5 % rounding jitter is more than 2 %
    with pytest.raises(DataError, match=r"expected 0 < tolerance < 0\.5"):
        regular_grid(stamps, tolerance=0.6)
    assert PERIOD_TOLERANCE == 0.2


def test_prepare_uses_the_fitted_grid(logger_run):
    t_true, rec = logger_run
    stamps = np.array([float(f"{s:.6g}") for s in t_true])
    s = fitting.prepare(stamps, rec.displacement_m, rec.current_a, rec.force_n)
    np.testing.assert_allclose(np.diff(s.time_s), 1.0 / RATE_HZ, rtol=1e-5)
    assert s.dt_s == pytest.approx(1.0 / RATE_HZ, rel=1e-5)
    # the velocity from the grid is smooth; from the rounded stamps it would carry 5 % jitter
    v_stamps = np.gradient(rec.displacement_m, stamps)
    v_true = np.gradient(rec.displacement_m, t_true)
    assert np.std(s.velocity_mps - v_true) < 0.01 * np.std(v_stamps - v_true)


def test_coarse_rounding_at_3_khz_passes_and_a_lost_sample_still_does_not():
    """A 3004.8 Hz file with 6 significant digits from t = 10 s (the rounding step 0.1 ms is
    0.30 T): periods read 0.0003 or 0.0004 s (up to 20.2 % off T) while every stamp is within
    0.15 T of the regular grid. Such stamps are a regular grid; one lost sample is not."""
    rate = 3004.8
    t_true = 10.0 + np.arange(6000) / rate
    stamps = np.array([float(f"{s:.6g}") for s in t_true])
    dev = np.abs(np.diff(stamps) - 1.0 / rate) * rate
    assert dev.max() > PERIOD_TOLERANCE  # what defeats a period test at the stamp tolerance
    tb = regular_grid(stamps)
    assert tb.period_s == pytest.approx(1.0 / rate, rel=1e-6)
    assert np.max(np.abs(tb.time_s - t_true)) < 0.05e-4
    assert tb.max_stamp_deviation_s * rate == pytest.approx(0.15, abs=0.01)
    with pytest.raises(DataError, match=r"sample 2999: sample period .* is 1[01]\d\.\d% off"):
        regular_grid(np.delete(stamps, 2999))
