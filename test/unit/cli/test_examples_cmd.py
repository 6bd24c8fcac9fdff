"""``baja examples DIR``: labelled SYNTHETIC inputs; a file it did not write is never replaced."""

from __future__ import annotations

import pytest

from baja_control.damper import io
from baja_control.errors import ConfigError
from baja_sim.examples import PITCH_RUNS, damper_runs, pitch_runs
from baja_sim.identify.io import read_bench_csv


def test_every_file_says_it_is_synthetic_and_reads_as_its_consumer_expects(tmp_path):
    files = damper_runs(tmp_path) + pitch_runs(tmp_path)
    assert [f.name for f in files[:2]] == ["run.csv", "test.csv"] and len(files) == 2 + PITCH_RUNS
    for f in files:
        head = f.read_text(encoding="utf-8").splitlines()[0]
        assert "SYNTHETIC" in head, (f, head)
    run = io.read_csv(str(files[0]))
    assert run["time_s"].size > 100 and abs(float(run["current_a"].mean()) - 1.0) < 0.2
    assert read_bench_csv(str(files[2])).path == str(files[2])
    # written again: the files are its own, so they are replaced
    assert damper_runs(tmp_path) == files[:2]


def test_a_file_it_did_not_write_is_refused(tmp_path):
    (tmp_path / "run.csv").write_text("mine\n")
    with pytest.raises(ConfigError, match=r"run\.csv' exists and was not written by baja examples"):
        damper_runs(tmp_path)
    assert (tmp_path / "run.csv").read_text() == "mine\n"
