"""Durations, rates and grids bounded by memory; OSError as one line naming the path; file modes;
numbers in messages with significant digits."""

from __future__ import annotations

import errno
import os
import resource
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_sim import api
from baja_sim.budget import BUDGET_ENV, budget_bytes, human_bytes, require_fits
from baja_sim.cli.main import main

ROOT = Path(__file__).resolve().parents[3]
SAMPLE_CSV = ROOT / "bags" / "samples" / "synthetic_bump.csv"
SAMPLE_BAG = ROOT / "bags" / "samples" / "synthetic_bump"
CHANNELS = ROOT / "config" / "channels" / "seed_edaq.yaml"


def one_line_error(capsys, argv: list[str]) -> str:
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# ----------------------------------------------------------------------------- memory bounds


@pytest.mark.parametrize(
    ("argv", "unit"),
    [
        (["ride", "--duration-s", "1e9"], "PB"),
        (["quarter-car", "--duration-s", "1e9"], "PB"),
        (["ride", "--duration-s", "3e4"], "GB"),
    ],
)
def test_a_duration_beyond_the_memory_budget_is_refused_before_allocating(capsys, monkeypatch, argv, unit):
    monkeypatch.delenv(BUDGET_ENV, raising=False)
    line = one_line_error(capsys, argv)
    assert "duration_s" in line and f" {unit} of memory" in line and "expected duration_s <=" in line


def test_the_longest_duration_quoted_is_the_one_that_fits(monkeypatch):
    """The bound is consistent: the figure the refusal quotes passes, 1 % more does not."""
    monkeypatch.setenv(BUDGET_ENV, str(200_000_000))
    car = api.load_vehicle()
    per_s = api.ride_bytes_per_s(25.0 / 3.6, car.integration.step_s)
    # the trace alone: time, 23 states, 96 auxiliary outputs as float64 at 1 kHz
    assert per_s >= 1000.0 * 8 * (1 + 23 + 96)
    longest = 200_000_000 / per_s
    assert api.ride_memory(api.RideSpec(duration_s=0.999 * longest), car) <= 200_000_000
    with pytest.raises(ConfigError, match=r"expected duration_s <= "):
        api.ride_memory(api.RideSpec(duration_s=1.01 * longest), car)
    with pytest.raises(ConfigError, match="duration_s"):
        api.run_ride(api.RideSpec(duration_s=1.01 * longest), car)  # the API refuses as the command does


def test_the_budget_is_a_fraction_of_physical_memory(monkeypatch):
    monkeypatch.delenv(BUDGET_ENV, raising=False)
    budget, origin = budget_bytes()
    phys = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    assert budget == int(phys * 0.5) and "50%" in origin
    monkeypatch.setenv(BUDGET_ENV, "-3")
    with pytest.raises(ConfigError, match=BUDGET_ENV):
        budget_bytes()


def test_figures_in_the_refusal_are_short():
    assert human_bytes(2.53e12) == "2.5 TB" and human_bytes(4e8) == "0.4 GB" and human_bytes(55e6) == "55 MB"
    with pytest.raises(ConfigError) as info:
        require_fits("x", "rate", 1e300, "Hz", 1e10)
    assert len(str(info.value)) < 200 and "1e+300 Hz" in str(info.value)


def test_a_sweep_grid_beyond_the_budget_is_refused(monkeypatch):
    monkeypatch.setenv(BUDGET_ENV, str(10_000_000))
    spec = api.SweepSpec("ride", "skyhook", gains=tuple(float(g) for g in range(2000)), c_facs=(0.0, 0.5, 1.0))
    with pytest.raises(ConfigError, match=r"sweep: grid = 6000 points needs 48 MB"):
        api.run_sweep(spec)


def test_a_step_of_1e_300_is_quoted_with_significant_digits(capsys, tmp_path):
    line = one_line_error(
        capsys,
        [
            "sweep",
            "--scenario",
            "ride",
            "--law",
            "skyhook",
            "--gains-nspm",
            "0:1:1e-300",
            "--c-fac",
            "0.2",
            "--out",
            str(tmp_path),
        ],
    )
    assert "gives 1e+300 values" in line and len(line) < 200


def _record(path: Path, t: np.ndarray) -> Path:
    a = np.sin(2 * np.pi * 2.0 * t)
    path.write_text("time_s,accel_ms2\n" + "".join(f"{float(ti)!r},{float(ai)!r}\n" for ti, ai in zip(t, a)))
    return path


def test_comfort_refuses_nanosecond_stamps_that_would_need_a_huge_grid(capsys, tmp_path):
    t = np.r_[np.arange(30) * 1e-9, 30.0]  # median period 1 ns, 30 s long: 3e10 samples on the grid
    line = one_line_error(capsys, ["comfort", str(_record(tmp_path / "ns.csv", t))])
    assert "ns.csv:32" in line and "median" in line


def test_comfort_refuses_a_rate_whose_fft_grid_exceeds_the_budget(capsys, tmp_path):
    t = np.arange(10) * 1e-300  # regular, but 1e300 Hz: the weighting's settling time alone is 1e300 samples
    line = one_line_error(capsys, ["comfort", str(_record(tmp_path / "tiny.csv", t))])
    assert "sample rate = 1e+300 Hz" in line and "expected sample rate <=" in line


def test_comfort_refuses_40_percent_jitter_and_takes_20(capsys, tmp_path):
    rng = np.random.default_rng(3)
    wild = np.cumsum(0.01 * (1.0 + rng.uniform(-0.4, 0.4, 3000)))
    line = one_line_error(capsys, ["comfort", str(_record(tmp_path / "wild.csv", wild))])
    assert "off the record's median" in line and "expected within 25 %" in line
    calm = np.cumsum(0.01 * (1.0 + rng.uniform(-0.2, 0.2, 3000)))
    assert main(["comfort", str(_record(tmp_path / "calm.csv", calm)), "--json"]) == 0


# ----------------------------------------------------------------------------- OSError


def _limited(argv: list[str], max_bytes: int) -> subprocess.CompletedProcess[str]:
    """``baja ARGV`` in a subprocess whose files cannot grow beyond ``max_bytes`` (EFBIG, as a
    full disk would refuse the write)."""

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG instead of the signal's core dump
        resource.setrlimit(resource.RLIMIT_FSIZE, (max_bytes, max_bytes))

    code = "import sys; from baja_sim.cli.main import main; sys.exit(main())"
    return subprocess.run(
        [sys.executable, "-c", code, *argv],
        capture_output=True,
        text=True,
        timeout=300,
        preexec_fn=limit,
        stdin=subprocess.DEVNULL,
        cwd=ROOT,
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["bag", "import", str(SAMPLE_CSV), "--channels", str(CHANNELS), "--out", "{out}"],
        ["bag", "recover", str(SAMPLE_BAG), "--out", "{out}"],
    ],
    ids=["import", "recover"],
)
def test_a_full_disk_during_a_bag_write_is_one_line_naming_the_bag(tmp_path, argv):
    out = tmp_path / "drive1"
    done = _limited([a.replace("{out}", str(out)) for a in argv], 64 * 1024)
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert f"'{out}'" in done.stderr and "(EFBIG)" in done.stderr
    assert sorted(os.listdir(tmp_path)) == []  # nothing partial left


def test_a_full_disk_while_writing_a_fragment_names_it(tmp_path, capsys, monkeypatch):
    """ENOSPC from fsync of the --out file (in-process fake): one line naming the file, no temp file left."""
    from baja_control.atomic import write_text_atomic

    def full(_fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    target = tmp_path / "cg.yaml"
    with pytest.raises(OSError) as info:
        write_text_atomic(target, "a: 1\n")
    assert info.value.filename == str(target) and os.listdir(tmp_path) == []


def test_an_unreadable_output_directory_is_one_line(tmp_path, capsys):
    locked = tmp_path / "ro"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK):
            pytest.skip("running as a user who may write anywhere (root)")
        line = one_line_error(capsys, ["bag", "recover", str(SAMPLE_BAG), "--out", str(locked / "rec")])
        assert str(locked) in line and "(EACCES)" in line
    finally:
        locked.chmod(0o700)


# ----------------------------------------------------------------------------- file modes


def test_atomic_writers_give_the_mode_open_would(tmp_path):
    from baja_control.atomic import write_text_atomic
    from baja_sim.calibrate.fragment import atomic_write

    old = os.umask(0o027)
    try:
        a = write_text_atomic(tmp_path / "a.yaml", "a: 1\n")
        atomic_write(tmp_path / "b.yaml", "b: 1\n", force=False)
        plain = tmp_path / "c.yaml"
        plain.write_text("c: 1\n")
    finally:
        os.umask(old)
    modes = {p.name: p.stat().st_mode & 0o777 for p in (a, tmp_path / "b.yaml", plain)}
    assert modes == {"a.yaml": 0o640, "b.yaml": 0o640, "c.yaml": 0o640}


# ----------------------------------------------------------------------------- YAML


def test_a_yaml_integer_of_5000_digits_is_one_line(capsys, tmp_path):
    f = tmp_path / "big.yaml"
    f.write_text("/**/vehicle_simulator:\n  ros__parameters:\n    a: " + "9" * 5000 + "\n")
    line = one_line_error(capsys, ["config", "check", str(f)])
    assert "5000 digits" in line and str(f) in line and len(line) < 300
