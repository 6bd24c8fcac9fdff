"""Comfort values against closed forms, and `baja comfort`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from baja_sim.cli.main import main
from baja_sim.metrics import (
    comfort_summary,
    crest_factor,
    rms,
    running_rms,
    vdv,
    weighted_rms,
    weighting_gain,
)

FS = 500.0
T = np.arange(0.0, 60.0, 1.0 / FS)


def test_rms_closed_form():
    assert rms(np.full(10, -3.0)) == pytest.approx(3.0)
    assert rms(np.sin(2 * np.pi * 5 * T)) == pytest.approx(1 / math.sqrt(2), rel=1e-6)


def test_sine_values_closed_form():
    f0, amp = 5.0, 2.0
    x = amp * np.sin(2 * np.pi * f0 * T)
    g = float(weighting_gain("Wb", f0)) * amp
    assert weighted_rms(x, "Wb", FS) == pytest.approx(g / math.sqrt(2), rel=0.005)
    # VDV^4 = integral (g sin)^4 dt = g^4 T 3/8
    assert vdv(x, "Wb", FS) == pytest.approx((g**4 * 60.0 * 3 / 8) ** 0.25, rel=0.005)
    # crest factor: fade the sine in over 2 s so the weighting's start-up overshoot is absent;
    # then peak = g and RMS^2 = g^2/2 (58 + 2 * 3/8) / 60
    fade = np.where(T < 2.0, 0.5 - 0.5 * np.cos(np.pi * T / 2.0), 1.0)
    expected = math.sqrt(2) / math.sqrt((58.0 + 0.75) / 60.0)
    assert crest_factor(x * fade, "Wb", FS) == pytest.approx(expected, rel=0.005)


def test_vdv_scales_with_fourth_root_of_duration_and_rms_does_not():
    rng = np.random.default_rng(3)
    x = rng.standard_normal(int(120 * FS))
    half = x[: x.size // 2]
    assert vdv(x, "Wk", FS) / vdv(half, "Wk", FS) == pytest.approx(2**0.25, rel=0.03)
    assert weighted_rms(x, "Wk", FS) == pytest.approx(weighted_rms(half, "Wk", FS), rel=0.03)


def test_crest_factor_sees_a_shock():
    x = 0.5 * np.sin(2 * np.pi * 5 * T)
    x[15000] += 50.0
    assert crest_factor(x, "Wk", FS) > 9.0
    s = comfort_summary(x, "Wk", FS)
    assert s.mtvv > s.weighted_rms  # the 1 s running RMS peaks at the shock


def test_running_rms_of_steady_sine():
    y = np.sin(2 * np.pi * 5 * T)
    r = running_rms(y, FS, 1.0)
    assert r[-1] == pytest.approx(1 / math.sqrt(2), rel=0.01)
    assert r[int(0.5 * FS)] < r[-1]


def test_summary_fields():
    x = np.sin(2 * np.pi * 3 * T)
    s = comfort_summary(x, "Wd", FS)
    assert s.weighting == "Wd" and s.fs_hz == FS and s.duration_s == pytest.approx(60.0)
    assert s.unweighted_rms == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert s.weighted_rms == pytest.approx(weighted_rms(x, "Wd", FS))


def _write_csv(path, t, a, header="time_s,accel_ms2"):
    with open(path, "w") as f:
        f.write(header + "\n")
        for ti, ai in zip(t, a):
            f.write(f"{ti:.6f},{ai:.8f}\n")


def test_cli_json_matches_library(tmp_path, capsys):
    rng = np.random.default_rng(7)
    t = np.cumsum(rng.uniform(0.008, 0.012, 3000))  # non-uniform 100 Hz-ish stamps
    a = np.sin(2 * np.pi * 4 * t) + 0.2 * rng.standard_normal(t.size)
    f = tmp_path / "rec.csv"
    _write_csv(f, t, a)
    assert main(["comfort", str(f), "--weighting", "Wk", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    t_r, a_r = np.loadtxt(f, delimiter=",", skiprows=1, unpack=True)
    ref = comfort_summary(a_r, "Wk", time_s=t_r)
    assert data["weighted_rms"] == pytest.approx(ref.weighted_rms)
    assert data["vdv"] == pytest.approx(ref.vdv)
    assert data["crest_factor"] == pytest.approx(ref.crest_factor)
    assert data["uniform_time_stamps"] is False
    assert data["sample_rate_hz"] == pytest.approx(ref.fs_hz) and "fs_hz" not in data
    assert 0.5 < data["weighted_rms"] < 1.0


@pytest.mark.parametrize(
    "content,match",
    [
        ("time,acc\n0,1\n", "header"),
        ("time_s,accel_ms2\n0,1\n0.01,x\n0.02,1\n0.03,1\n0.04,1\n", ":3:"),
        ("time_s,accel_ms2\n0,1\n0.01,1\n", "at least 4"),
        ("time_s,accel_ms2\n0,1\n0.01,1\n0.01,1\n0.03,1\n0.04,1\n", "increase"),
        ("time_s,accel_ms2\n0,1,2\n", "columns"),
        ("", "empty"),
    ],
)
def test_cli_bad_csv_is_a_clear_error(tmp_path, capsys, content, match):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    assert main(["comfort", str(f), "--weighting", "Wb"]) == 2
    err = capsys.readouterr().err
    assert "bad.csv" in err and match in err
