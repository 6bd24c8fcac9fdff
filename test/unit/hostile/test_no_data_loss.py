"""Nothing the tool did not create is deleted or overwritten: replay work dirs, identify
fragments, sweep outputs. Each test reproduces a user's loss first (see the hostile suite)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_sim.cli.main import main

REPO = Path(__file__).resolve().parents[3]
SAMPLE = REPO / "bags" / "samples" / "synthetic_bump"


class _Stop(Exception):
    """Raised instead of starting the controller processes: the test ends there."""


@pytest.fixture
def no_processes(monkeypatch):
    import baja_sim.process_group as processes

    class Group:
        def __init__(self, *a, **k):
            raise _Stop

    monkeypatch.setattr(processes, "ProcessGroup", Group)


@pytest.fixture
def bag(tmp_path: Path) -> Path:
    copy = tmp_path / "drive"
    shutil.copytree(SAMPLE, copy)
    return copy


def _replay(bag: Path, work: Path, force: bool = False) -> None:
    from baja_sim.bag.replay import replay_controller

    with pytest.raises(_Stop):
        replay_controller(bag, work=work, force=force) if force else replay_controller(bag, work=work)


def test_replay_keeps_a_users_files_in_an_existing_work_dir(tmp_path: Path, bag: Path, no_processes) -> None:
    from baja_sim.bag.replay import replay_controller

    scratch = tmp_path / "scratch"
    scratch.mkdir()
    (scratch / "notes.txt").write_text("keep")
    with pytest.raises(ConfigError, match="scratch"):
        replay_controller(bag, work=scratch)
    assert (scratch / "notes.txt").read_text() == "keep"


def test_replay_never_deletes_the_bag(bag: Path, no_processes) -> None:
    from baja_sim.bag.replay import replay_controller

    before = sorted(p.name for p in bag.iterdir())
    for work, force in ((bag, False), (bag, True), (bag / "import", True), (bag.parent, True)):
        with pytest.raises(ConfigError, match="bag"):
            replay_controller(bag, work=work, **({"force": True} if force else {}))
        assert sorted(p.name for p in bag.iterdir()) == before


def test_replay_reuses_its_own_work_dir_and_force_spares_foreign_files(tmp_path: Path, bag: Path, no_processes) -> None:
    work = tmp_path / "w"
    _replay(bag, work)  # created and marked by the tool
    assert (work / "run").is_dir()
    _replay(bag, work)  # its own: reused
    (work / "mine.txt").write_text("user file")
    _replay(bag, work)  # still its own; the user's file stays
    assert (work / "mine.txt").read_text() == "user file"
    foreign = tmp_path / "f"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep")
    _replay(bag, foreign, force=True)
    assert (foreign / "notes.txt").read_text() == "keep" and (foreign / "run").is_dir()


def test_identify_refuses_to_replace_an_existing_file(tmp_path: Path, capsys) -> None:
    from baja_sim.identify import synthetic as syn
    from baja_sim.identify.cg import TiltGeometry
    from baja_sim.identify.io import write_bench_csv

    cols, meta = syn.tilt_test(
        0.6096,
        0.3851,
        TiltGeometry(lift_arm_m=1.60, lift_height_m=0.35, mass_kg=251.71),
        np.array([0.0, 0.0, 4.0, 8.0, 12.0, 16.0, 20.0, 24.0]),
        2.0,
        np.random.default_rng(1),
        0.0,
    )
    tilt = write_bench_csv(tmp_path / "tilt.csv", cols, meta, "tilt test")
    vehicle = tmp_path / "my_vehicle.yaml"
    whole = (REPO / "config" / "vehicle.yaml").read_text()
    vehicle.write_text(whole)
    assert main(["identify", "cg", str(tilt), "--out", str(vehicle)]) == 2
    err = capsys.readouterr().err
    assert "my_vehicle.yaml" in err and "--force" in err
    assert vehicle.read_text() == whole
    assert main(["identify", "cg", str(tilt), "--out", str(vehicle), "--force"]) == 0
    assert "cg_height_m" in vehicle.read_text() and not list(tmp_path.glob("*.tmp*"))


class _Ev:
    def __call__(self, spec, points):
        return [
            {
                "weighted_rms_wb": p.gain + 10 * p.c_fac,
                "control": p.control,
                "gain_nspm": p.gain,
                "c_fac": p.c_fac,
                "bias": p.bias,
                "damper": p.damper,
            }
            for p in points
        ]


def test_sweep_refuses_another_grid_and_says_what_differs(tmp_path: Path) -> None:
    from baja_sim.studies.runner import run_sweep
    from baja_sim.studies.sweep import SweepSpec

    first = SweepSpec("ride", "skyhook", (0.0, 1000.0, 2000.0), (0.0, 0.5), bias=1.0)
    other = SweepSpec("ride", "groundhook", (0.0, 500.0), (0.5,), bias=1.0)
    run_sweep(first, tmp_path, evaluator=_Ev(), progress=False)
    before = (tmp_path / "sweep.csv").read_text(), (tmp_path / "sweep.json").read_text()
    with pytest.raises(ConfigError) as info:
        run_sweep(other, tmp_path, evaluator=_Ev(), progress=False)
    text = str(info.value)
    assert "control" in text and "gains" in text and "--force" in text
    assert ((tmp_path / "sweep.csv").read_text(), (tmp_path / "sweep.json").read_text()) == before
    run_sweep(first, tmp_path, evaluator=_Ev(), progress=False)  # the same grid: a resume
    recs = run_sweep(other, tmp_path, evaluator=_Ev(), progress=False, force=True)
    assert len(json.loads((tmp_path / "sweep.json").read_text())) == len(recs) == 2


def test_sweep_refuses_a_directory_that_is_not_a_sweep(tmp_path: Path) -> None:
    from baja_sim.studies.runner import run_sweep
    from baja_sim.studies.sweep import SweepSpec

    (tmp_path / "sweep.csv").write_text("my own table\n")
    spec = SweepSpec("ride", "skyhook", (0.0,), (0.0,), bias=1.0)
    with pytest.raises(ConfigError, match="not a sweep"):
        run_sweep(spec, tmp_path, evaluator=_Ev(), progress=False)
    assert (tmp_path / "sweep.csv").read_text() == "my own table\n"


def test_replay_default_work_dir_is_in_the_state_dir_not_beside_the_bag(
    tmp_path: Path, bag: Path, no_processes, monkeypatch
) -> None:
    """Nothing is written beside the bag (a bag in the repository stays untouched); an old
    ``.<bag>.replay`` beside it is left as it is (nothing in it is known to be the tool's)."""
    from baja_sim.bag.replay import replay_controller
    from baja_sim.bag.workdir import default_work_dir

    state = tmp_path.parent / f"{tmp_path.name}-state"  # apart from the folder the bag is in
    monkeypatch.setenv("BAJA_STATE_DIR", str(state))
    old = bag.parent / f".{bag.name}.replay"
    (old / "outputs").mkdir(parents=True)
    (old / "outputs" / "old.mcap").write_text("a file of unknown origin")
    before = sorted(p.name for p in bag.parent.iterdir())
    with pytest.raises(_Stop):
        replay_controller(bag)
    assert sorted(p.name for p in bag.parent.iterdir()) == before
    assert (old / "outputs" / "old.mcap").read_text() == "a file of unknown origin"
    work = default_work_dir(bag, "replay")
    assert work.parent == state / "work" and (work / "run").is_dir()


def test_sweep_without_a_spec_record_is_compared_by_its_points(tmp_path: Path) -> None:
    from baja_sim.studies.runner import SPEC_FILE, run_sweep
    from baja_sim.studies.sweep import SweepSpec

    run_sweep(SweepSpec("ride", "skyhook", (0.0, 1000.0), (0.0,), bias=1.0), tmp_path, evaluator=_Ev(), progress=False)
    (tmp_path / SPEC_FILE).unlink()  # as written before the spec record existed
    with pytest.raises(ConfigError, match="1 of its 2 points"):
        run_sweep(SweepSpec("ride", "skyhook", (0.0,), (0.0,), bias=1.0), tmp_path, evaluator=_Ev(), progress=False)
    recs = run_sweep(
        SweepSpec("ride", "skyhook", (0.0, 1000.0, 2000.0), (0.0,), bias=1.0), tmp_path, evaluator=_Ev(), progress=False
    )  # contains the sweep there: extended
    assert [r["gain_nspm"] for r in recs] == [0.0, 1000.0, 2000.0]
