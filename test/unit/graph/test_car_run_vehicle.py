"""``baja car run --vehicle``: the command lines the runner would start (nothing is started) give
the nodes that read ``graph.vehicle_file`` the merged car of the run directory, with the
overlays laid over config/vehicle.yaml; nothing else of an overlay reaches a node; a bad
overlay is refused in one line naming --vehicle before the run directory exists."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from baja_control.drivers.params import DamperDriverNodeParams
from baja_control.errors import ConfigError
from baja_control.graph.node_params import DamperControllerNodeParams, SystemControllerNodeParams
from baja_control.params import load_params, load_params_files, read_yaml
from baja_sim.cli.main import main
from baja_sim.desk_graph.car_run import CarRun, CarRunner
from baja_sim.desk_graph.vehicle_link import node_path_value
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]
BASE = REPO / "config" / "vehicle.yaml"
#: What each car-side node loads its parameters as (its ``graph.vehicle_file`` among them).
READERS = {
    "system_controller": SystemControllerNodeParams,
    "damper_controller": DamperControllerNodeParams,
    "damper_driver": DamperDriverNodeParams,
}


def _fragment(path: Path, mass_kg: float, extra: str = "") -> Path:
    path.write_text(f"/vehicle_simulator:\n  ros__parameters:\n    mass:\n      sprung_mass_kg: {mass_kg}\n{extra}")
    return path


def _params_files(cmd: list[str]) -> list[Path]:
    return [Path(cmd[i + 1]) for i, a in enumerate(cmd) if a == "--params-file"]


def _runner(tmp_path: Path, *overlays: Path) -> CarRunner:
    run = CarRun(bag=tmp_path / "drive", out=tmp_path / "run", realtime="off", vehicle_files=overlays)
    return CarRunner(run)


def test_every_vehicle_reader_runs_on_the_merged_car(tmp_path):
    base = load_params(BASE, VehicleParams, "vehicle_simulator")
    a = _fragment(tmp_path / "a.yaml", base.mass.sprung_mass_kg + 30.0)
    b = _fragment(tmp_path / "b.yaml", base.mass.sprung_mass_kg + 11.0)
    runner = _runner(tmp_path, a, b)
    try:
        commands = runner.process_commands(tmp_path / "run" / "bags" / "run_001")
    finally:
        runner._events_fh.close()
    merged = (tmp_path / "run" / "vehicle.yaml").resolve()
    readers_seen = set()
    for p, cmd in commands:
        files = _params_files(cmd)
        for node in p.nodes:
            if node in READERS:  # what the node reads: its files in order, later winning, as ROS does
                readers_seen.add(node)
                assert files[-1].name == "vehicle_link.yaml"
                assert load_params_files(files, READERS[node], node).graph.vehicle_file == str(merged)
        if not any(n in READERS for n in p.nodes):  # the bridge and the recorder read no car
            assert all(f.name != "vehicle_link.yaml" for f in files), p.name
    assert readers_seen == set(READERS)
    # the merged car: the later overlay wins; everything it does not name is config/vehicle.yaml's
    car = load_params(merged, VehicleParams, "vehicle_simulator")
    assert car.mass.sprung_mass_kg == base.mass.sprung_mass_kg + 11.0
    assert car.replace(mass=base.mass) == base
    # the first event names the files merged, base first
    first = json.loads((tmp_path / "run" / "events.jsonl").read_text().splitlines()[0])
    assert first["ev"] == "vehicle" and first["files"] == [str(BASE), str(a), str(b)]
    assert first["merged"] == str(tmp_path / "run" / "vehicle.yaml")


def test_without_overlays_the_processes_get_their_own_files_only(tmp_path):
    runner = _runner(tmp_path)
    try:
        commands = runner.process_commands(None)
    finally:
        runner._events_fh.close()
    for p, cmd in commands:
        assert _params_files(cmd) == p.parameter_paths(runner.graph_dir)
    assert not (tmp_path / "run" / "vehicle.yaml").exists()
    assert not (tmp_path / "run" / "vehicle_link.yaml").exists()
    assert (tmp_path / "run" / "events.jsonl").read_text() == ""


def test_only_the_overlays_vehicle_section_reaches_a_node(tmp_path):
    # an overlay that also names other nodes' parameters (the bus, another car file) changes the car only
    hostile = (
        "/**/damper_driver:\n  ros__parameters:\n    bus:\n      interface: socketcan\n"
        "    graph:\n      vehicle_file: /etc/passwd\n"
        "/**/system_controller:\n  ros__parameters:\n    graph:\n      vehicle_file: /etc/passwd\n"
    )
    frag = _fragment(tmp_path / "frag.yaml", 250.0, hostile)
    runner = _runner(tmp_path, frag)
    runner._events_fh.close()
    link = read_yaml(tmp_path / "run" / "vehicle_link.yaml")
    assert {k: v["ros__parameters"] for k, v in link.items()} == {
        f"/**/{n}": {"graph": {"vehicle_file": str((tmp_path / "run" / "vehicle.yaml").resolve())}} for n in READERS
    }
    assert list(read_yaml(tmp_path / "run" / "vehicle.yaml")) == ["/**/vehicle_simulator"]


@pytest.mark.parametrize(
    "text, needle, word",
    [
        (None, r"^--vehicle: .*control\.yaml.*vehicle_simulator", "--vehicle"),  # no vehicle_simulator section
        ("/vehicle_simulator:\n  ros__parameters:\n    mass:\n      sprung_mass_kg: -5.0\n", "sprung_mass_kg", "-5"),
    ],
)
def test_a_bad_overlay_is_refused_in_one_line_before_the_run_directory(tmp_path, capsys, text, needle, word):
    overlay = REPO / "config" / "control.yaml"
    if text is not None:
        overlay = tmp_path / "bad.yaml"
        overlay.write_text(text)
    with pytest.raises(ConfigError, match=needle):
        _runner(tmp_path, overlay)
    assert not (tmp_path / "run").exists()
    out = tmp_path / "cli"
    argv = ["car", "run", str(tmp_path / "drive"), "--hardware-sim", "--out", str(out), "--vehicle", str(overlay)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and word in err
    assert not out.exists()


def test_a_run_directory_path_with_a_control_character_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"graph\.vehicle_file: .*control character"):
        node_path_value(tmp_path / "run\nx" / "vehicle.yaml")
    frag = _fragment(tmp_path / "frag.yaml", 250.0)
    run = CarRun(bag=tmp_path / "drive", out=tmp_path / "run\nx", realtime="off", vehicle_files=(frag,))
    with pytest.raises(ConfigError, match="control character"):
        CarRunner(run)
    assert not (tmp_path / "run\nx").exists()  # refused before the run directory is made
    assert node_path_value(tmp_path / "run" / "vehicle.yaml") == str((tmp_path / "run" / "vehicle.yaml").resolve())


def test_the_summary_names_the_merged_files(tmp_path, capsys, monkeypatch):
    # the run's bookkeeping without its processes: no rig, no graph, a stop request at once
    monkeypatch.setattr(CarRunner, "start_rig", lambda self: None)
    monkeypatch.setattr(CarRunner, "start_graph", lambda self: setattr(self, "stop_requests", 1))
    a = _fragment(tmp_path / "a.yaml", 231.0)
    b = _fragment(tmp_path / "b.yaml", 242.0)
    out = tmp_path / "run"
    argv = ["car", "run", str(tmp_path / "drive"), "--hardware-sim", "--realtime", "off", "--quiet"]
    assert main([*argv, "--out", str(out), "--vehicle", str(a), "--vehicle", str(b)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"] == [str(BASE), str(a), str(b)]
    assert summary["vehicle_file"] == str(out / "vehicle.yaml")
    text = capsys.readouterr().out
    for f in (BASE, a, b, out / "vehicle.yaml"):
        assert str(f) in text
    # without --vehicle the summary is what it was: no car files
    assert main([*argv, "--out", str(tmp_path / "plain")]) == 0
    plain = json.loads((tmp_path / "plain" / "summary.json").read_text())
    assert set(plain) == {"exit_code", "reason", "bags", "realtime"}
