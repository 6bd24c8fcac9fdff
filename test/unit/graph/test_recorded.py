"""A graph run's record (run/param_files.yaml + the copied parameter files) read back."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from baja_control.errors import FileFormatError
from baja_sim.desk_graph.bringup import PARAM_FILES, GraphRun, write_run_files
from baja_sim.desk_graph.recorded import recorded_run


def _recorded_bag(tmp_path: Path, **run_args) -> Path:
    """A bag folder whose run/ is what the bringup writes for ``GraphRun(**run_args)``."""
    bag = tmp_path / "bag"
    run_dir = tmp_path / ".bag.run"
    write_run_files(GraphRun(bag=bag, **run_args), run_dir)
    bag.mkdir()
    shutil.copytree(run_dir, bag / "run")
    return bag


def test_the_run_is_rebuilt_from_its_files_in_their_order(tmp_path: Path) -> None:
    extra = tmp_path / "ratio.yaml"  # read last by the emulator: its ratio wins over config/control.yaml
    extra.write_text(
        yaml.safe_dump({"/**/sensor_emulator": {"ros__parameters": {"cvt_speed": {"reduction_ratio": 9.5}}}})
    )
    bag = _recorded_bag(
        tmp_path,
        scenario="ride",
        road="iso8608:C",
        seed=7,
        speed_kmh=20.0,
        duration_s=4.0,
        c_fac=0.3,
        extra_params=(extra,),
    )
    run = recorded_run(bag)
    assert run is not None and run.namespace == ""
    info = run.info()
    assert (info["road"], info["road_seed"], info["speed_kmh"], info["maneuver"]) == ("iso8608:C", 7, 20.0, "ride")
    assert info["cvt_reduction_ratio"] == 9.5
    assert run.vehicle().passive_damper.c_fac == 0.3  # the derived vehicle file of the run
    assert run.sensor_params().sample_rate_hz == pytest.approx(100.0)
    # the very road of the run: the same profile as the simulator builds for these parameters
    from baja_sim import maneuvers

    want = maneuvers.ride("iso8608:C", 20.0, 4.0, seed=7).road
    got = run.road()
    np.testing.assert_array_equal(got.stacked(), want.stacked())
    assert got.s0_m == want.s0_m and got.ds_m == want.ds_m


def test_a_bag_without_a_run_record_is_not_a_graph_run(tmp_path: Path) -> None:
    (tmp_path / "bag" / "run").mkdir(parents=True)
    assert recorded_run(tmp_path / "bag") is None


@pytest.mark.parametrize("name", ["gone.yaml", "../00-control.yaml"])
def test_a_record_naming_a_file_not_in_the_run_folder_is_refused(tmp_path: Path, name: str) -> None:
    bag = _recorded_bag(tmp_path, scenario="ride", duration_s=2.0)
    manifest = bag / "run" / PARAM_FILES
    doc = yaml.safe_load(manifest.read_text())
    doc["nodes"]["sensor_emulator"].append(name)
    manifest.write_text(yaml.safe_dump(doc))
    with pytest.raises(FileFormatError, match=r"nodes\.sensor_emulator: files \[.*\] are not in"):
        recorded_run(bag)


def test_a_namespaced_run_is_read_under_its_namespace(tmp_path: Path) -> None:
    bag = _recorded_bag(tmp_path, scenario="bump", speed_kmh=12.0, namespace="car2")
    run = recorded_run(bag)
    assert run is not None and run.namespace == "car2"
    assert (run.info()["maneuver"], run.info()["road"], run.info()["speed_kmh"]) == ("bump", "bump", 12.0)
