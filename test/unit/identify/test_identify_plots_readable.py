"""`baja identify --plot`: a unit on every y axis and a legend where lines share a panel."""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from baja_sim.cli.main import main
from baja_sim.identify.synthetic import SyntheticUnit

UNIT = re.compile(r"\[[^\]]+\]")


@pytest.fixture
def saved(monkeypatch):
    figs = []
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda fig, path, **kw: figs.append(fig))
    monkeypatch.setattr(plt, "close", lambda fig=None: None)
    yield figs
    monkeypatch.undo()
    plt.close("all")


def _check(fig):
    for ax in fig.axes:
        if not ax.get_lines():
            continue
        assert UNIT.search(ax.get_ylabel()), ax.get_ylabel()
        if len([ln for ln in ax.get_lines() if ln.get_label() and not ln.get_label().startswith("_")]) > 1:
            assert ax.get_legend() is not None, ax.get_ylabel()


def test_every_identify_plot_is_readable(tmp_path, capsys, rng, bench, saved):
    tilt = bench.write_tilt(tmp_path / "tilt.csv", rng)
    runs = bench.write_pitch_runs(tmp_path, rng, n=3, deflection_noise_m=1e-5, force_noise_n=1.0)
    rig = bench.write_rig(tmp_path, np.random.default_rng(2), SyntheticUnit(), freqs=(0.01, 0.5, 1.0, 2.0))
    for argv in (["cg", str(tilt)], ["inertia", *map(str, runs)], ["unit", *map(str, rig)]):
        assert main(["identify", *argv, "--json", "--plot", str(tmp_path)]) == 0, capsys.readouterr().err
    capsys.readouterr()
    assert len(saved) == 3
    for fig in saved:
        _check(fig)
    assert saved[1].axes[0].get_ylabel() == "deflection_m [m]"
