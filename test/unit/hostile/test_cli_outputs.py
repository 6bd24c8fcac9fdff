"""Every output directory holds only what its tool wrote: one marker per tool, no file a tool
did not write is replaced (even with --force), nothing is written inside a bag, and the
default work directories are in the state directory, not beside the bag (the repository)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_sim.bag.workdir import default_work_dir, marker, prepare_work_dir
from baja_sim.cli.main import main
from baja_sim.owned_files import claim, list_name

REPO = Path(__file__).resolve().parents[3]
SAMPLE = REPO / "bags" / "samples" / "synthetic_bump"
SAMPLE_CSV = REPO / "bags" / "samples" / "synthetic_bump.csv"
CHANNELS = REPO / "config" / "channels" / "seed_edaq.yaml"
HIL_ENTRIES = ("run", "logs", "record.json")
REPLAY_ENTRIES = ("run", "logs", "outputs")


@pytest.fixture
def bag(tmp_path: Path) -> Path:
    copy = tmp_path / "drive"
    shutil.copytree(SAMPLE, copy)
    return copy


def test_hil_and_replay_keep_their_own_markers(tmp_path: Path) -> None:
    work = tmp_path / "w"
    prepare_work_dir(work, HIL_ENTRIES, "hil")
    (work / "record.json").write_text("the rig's record")
    (work / "run").mkdir()
    (work / "logs").mkdir()
    assert (work / marker("hil")).is_file() and marker("hil") != marker("replay")
    # replay finds a directory it did not make: refused, and with --force nothing of hil's goes
    with pytest.raises(ConfigError, match="not created by this tool"):
        prepare_work_dir(work, REPLAY_ENTRIES, "replay")
    with pytest.raises(ConfigError, match=r"already holds \['logs', 'run'\]"):
        prepare_work_dir(work, REPLAY_ENTRIES, "replay", force=True)
    assert (work / "record.json").read_text() == "the rig's record" and (work / "run").is_dir()


def test_a_users_file_named_like_an_entry_of_another_tool_survives(tmp_path: Path) -> None:
    work = tmp_path / "w"
    prepare_work_dir(work, HIL_ENTRIES, "hil")
    (work / "outputs").write_text("the user's, named like a replay entry")
    prepare_work_dir(work, HIL_ENTRIES, "hil")  # hil clears only what its marker lists
    assert (work / "outputs").read_text() == "the user's, named like a replay entry"


def test_a_work_dir_inside_any_bag_is_refused(tmp_path: Path, bag: Path) -> None:
    with pytest.raises(ConfigError, match="lies inside the bag"):
        prepare_work_dir(bag / "scratch", HIL_ENTRIES, "hil")
    assert not (bag / "scratch").exists()


def test_default_work_dirs_are_in_the_state_dir(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.setenv("BAJA_STATE_DIR", str(tmp_path / "state"))
    for tool in ("hil", "replay"):
        work = default_work_dir(SAMPLE, tool)
        assert REPO not in work.parents and tmp_path / "state" in work.parents
        assert work.name.startswith("synthetic_bump-") and work.name.endswith(f".{tool}")
    assert default_work_dir(SAMPLE, "hil") != default_work_dir(SAMPLE.parent / "other" / SAMPLE.name, "hil")


def test_recover_into_the_source_bag_is_refused(bag: Path, capsys) -> None:
    before = sorted(p.name for p in bag.iterdir())
    rc = main(["bag", "recover", str(bag), "--out", str(bag / "inner")])
    err = capsys.readouterr().err
    assert rc == 2 and "lies inside the bag" in err and len(err.strip().splitlines()) == 1, err
    assert sorted(p.name for p in bag.iterdir()) == before


def test_import_into_a_bag_is_refused(bag: Path, capsys) -> None:
    before = sorted(p.name for p in bag.iterdir())
    rc = main(["bag", "import", str(SAMPLE_CSV), "--channels", str(CHANNELS), "--out", str(bag / "drive2")])
    assert rc == 2 and "lies inside the bag" in capsys.readouterr().err
    assert sorted(p.name for p in bag.iterdir()) == before


def test_graph_run_into_a_bag_is_refused_before_starting(bag: Path, capsys) -> None:
    rc = main(["graph", "run", "--scenario", "ride", "--duration-s", "1", "--out", str(bag / "run1")])
    err = capsys.readouterr().err
    assert rc == 2 and "--out" in err and "lies inside the bag" in err, err
    assert not (bag / "run1").exists()


def test_a_plot_replaces_only_files_its_tool_wrote(tmp_path: Path) -> None:
    user = tmp_path / "ride_wb.png"
    user.write_bytes(b"the user's figure")
    with pytest.raises(ConfigError, match="was not written by baja sweep"):
        claim(user, "sweep")
    assert user.read_bytes() == b"the user's figure"
    mine = claim(tmp_path / "ride_other.png", "sweep")
    mine.write_bytes(b"v1")
    assert claim(mine, "sweep") == mine  # its own: may be replaced
    with pytest.raises(ConfigError, match="not written by baja replay"):
        claim(mine, "replay")  # another tool's file is not replay's
    assert (tmp_path / list_name("sweep")).is_file()


def test_the_sweep_figures_do_not_replace_a_users_png(tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from baja_sim.studies.figures import _save

    (tmp_path / "ride_wb.png").write_bytes(b"the user's figure")
    fig = plt.figure()
    with pytest.raises(ConfigError, match=r"ride_wb\.png"):
        _save(fig, tmp_path / "ride_wb.png")
    assert (tmp_path / "ride_wb.png").read_bytes() == b"the user's figure"
    assert not plt.get_fignums()  # the figure is closed either way


def test_replay_plots_do_not_replace_a_users_validate_png(tmp_path: Path) -> None:
    from baja_sim.bag.validate import GROUPS, ValidationResult, plot_overlays

    names = GROUPS["damper_stroke"]
    t = np.linspace(0.0, 1.0, 50)
    series = {n: np.sin(t) for n in names}
    metrics = {n: {"nrms": 0.1, "correlation": 0.9} for n in names}
    result = ValidationResult(t, series, series, metrics, {}, 0.0)
    (tmp_path / "validate_damper_stroke.png").write_bytes(b"the user's")
    with pytest.raises(ConfigError, match=r"validate_damper_stroke\.png"):
        plot_overlays(result, tmp_path)
    assert (tmp_path / "validate_damper_stroke.png").read_bytes() == b"the user's"
    other = tmp_path / "own"
    assert [p.name for p in plot_overlays(result, other)] == ["validate_damper_stroke.png"]
    assert [p.name for p in plot_overlays(result, other)] == ["validate_damper_stroke.png"]  # its own again
