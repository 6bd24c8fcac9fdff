"""`baja report study` end to end on reduced grids (the full report takes minutes): the report,
its figures and the side-by-side table are written, and a rerun resumes without new runs."""

import json

import pytest

from baja_sim.cli.main import main
from baja_sim.studies import combined as C
from baja_sim.studies.report import run as R
from baja_sim.studies.sweep import SweepSpec


@pytest.mark.timeout(600)
def test_report_seed_small(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(R, "RIDE_C_FACS", (0.0, 0.075, 0.2, 1.0))
    monkeypatch.setattr(R, "SKYHOOK_GAINS", (0.0, 1200.0, 4000.0))
    monkeypatch.setattr(R, "GROUNDHOOK_GAINS", (0.0, 400.0, 4000.0))
    monkeypatch.setattr(R, "SLC_PASSIVE_C_FACS", (0.2, 0.6, 1.0))
    monkeypatch.setattr(
        R,
        "ride_spec",
        lambda control, gains, damper="ideal", c_facs=None, duration_s=1.5, config=None: SweepSpec(
            "ride",
            control,
            tuple(gains),
            tuple(c_facs or R.RIDE_C_FACS),
            damper=damper,
            duration_s=duration_s,
            config=config,
        ),
    )
    orig = C.combined_scenario
    monkeypatch.setattr(C, "combined_scenario", lambda name: orig(name, rough_s=2.0))
    monkeypatch.setattr(
        C,
        "default_candidates",
        lambda p, f: [
            C.Candidate("passive 7.5 %", 0.075, "passive"),
            C.Candidate("skyhook 4000 @ 7.5 %", 0.075, "skyhook", 4000.0),
            C.Candidate("decision 0/4000 @ 7.5 %", 0.075, "decision", 4000.0),
        ],
    )
    out = tmp_path / "rep"
    assert main(["report", "study", "--out", str(out), "--duration-s", "1.5", "--quiet", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    md = (out / "report.md").read_text()
    assert "| optimal passive: c_fac / Wb | 7.5 % / 0.9533 |" in md
    assert "### Answer" in md and "**Answer:**" in md
    assert summary["checks"] == len([line for line in md.splitlines() if line.endswith(("| yes |", "| **NO** |"))])
    for line in md.splitlines():
        if line.startswith("![") and "](" in line:
            assert (out / line.split("](")[1].rstrip(")")).exists()
    # rerun: everything is resumed (no sweep point and no combined run is redone)
    calls = []
    monkeypatch.setattr(C, "run_candidate", lambda *a, **k: calls.append(a) or {})
    import baja_sim.studies.runner as RN

    monkeypatch.setattr(RN, "evaluate_points", lambda spec, pts: calls.append(pts) or [])
    capsys.readouterr()
    assert main(["report", "seed", "--out", str(out), "--duration-s", "1.5", "--quiet"]) == 0
    assert calls == []
    # the former name still runs, with a one-line notice naming the new one
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "deprecated" in err and "baja report study" in err
