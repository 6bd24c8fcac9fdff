"""`baja config check` and the parameter classes refuse files that would run silently wrong:
an empty file, a misspelled node section, a watchdog timeout the controller can never meet."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from baja_control.errors import ConfigError
from baja_sim.cli.main import main

REPO = Path(__file__).resolve().parents[3]


def _write(tmp_path: Path, text: str, name: str = "params.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("text", ["", "# only a comment\n", "---\n"])
def test_config_check_fails_on_an_empty_file(tmp_path: Path, capsys, text: str) -> None:
    path = _write(tmp_path, text)
    assert main(["config", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "params.yaml" in err and "empty" in err


def test_config_check_fails_on_an_unknown_node_section(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, "/damper_controler:\n  ros__parameters:\n    watchdog:\n      stale_timeout_s: 0.05\n")
    assert main(["config", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "/damper_controler" in err and "damper_controller" in err  # names the section and the likely node


def test_config_check_passes_the_shipped_files(capsys) -> None:
    files = [str(p) for p in sorted((REPO / "config").glob("*.yaml"))]
    assert main(["config", "check", "--json", *files]) == 0, capsys.readouterr().err
    checked = {(Path(r["file"]).name, r["node"]) for r in json.loads(capsys.readouterr().out)["checked"]}
    # every node section of every shipped file was validated against its node's class ...
    from baja_control.params import read_yaml

    sections = {(Path(f).name, str(k).rsplit("/", 1)[-1]) for f in files for k in read_yaml(f) if str(k) != "/**"}
    assert checked == sections
    # ... the car's CAN nodes among them
    assert {("can.yaml", "damper_driver"), ("can.yaml", "daq_bridge")} <= checked


@pytest.mark.parametrize("node", ["damper_driver", "daq_bridge"])
def test_the_shipped_can_sections_name_every_parameter_of_their_node(node: str) -> None:
    """config/can.yaml is the bring-up's one place for the CAN nodes' settings: a parameter it
    leaves out would run on a code default nobody sees in the file."""
    from baja_control.params import read_yaml
    from baja_control.params.registry import params_class

    section = read_yaml(REPO / "config" / "can.yaml")[f"/**/{node}"]["ros__parameters"]

    def flat(mapping: dict, prefix: str = "") -> set[str]:
        out: set[str] = set()
        for key, value in mapping.items():
            out |= flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {prefix + key}
        return out

    assert flat(section) == {leaf.name for leaf in params_class(node).leaves()}


def test_node_file_without_its_section_is_reported() -> None:
    """The message a node logs when none of its parameter files names it."""
    from baja_control.params.loader import foreign_sections

    doc = {"/damper_controler": {"ros__parameters": {}}, "/recorder": {"ros__parameters": {}}}
    assert foreign_sections(doc, "damper_controller") == ["/damper_controler", "/recorder"]
    assert foreign_sections({"/damper_controller": {"ros__parameters": {}}}, "damper_controller") is None
    assert foreign_sections({"/**": {"ros__parameters": {}}}, "damper_controller") is None
    assert foreign_sections({"/ns/damper_controller": {"ros__parameters": {}}}, "damper_controller", "ns") is None


def test_sections_naming_no_known_node_are_found() -> None:
    from baja_control.params.registry import unknown_sections

    doc = {"/damper_controler": {}, "/recorder": {}, "/**": {}, "/ns/system_controller": {}}
    assert unknown_sections(doc) == ["/damper_controler"]


def test_node_warnings_for_a_misspelled_section_and_none_for_the_graphs_own_files(tmp_path: Path) -> None:
    from baja_control.params.registry import params_file_warnings
    from baja_sim.desk_graph.bringup import GraphRun, write_run_files

    typo = _write(tmp_path, "/damper_controler:\n  ros__parameters: {}\n", "typo.yaml")
    alone = params_file_warnings([str(typo)], "damper_controller")
    assert len(alone) == 2 and all("typo.yaml" in w and "/damper_controler" in w for w in alone)
    files = write_run_files(GraphRun(bag=tmp_path / "bag"), tmp_path / "run")
    for node, paths in files.items():
        assert params_file_warnings([str(p) for p in paths], node) == [], node
    shared = params_file_warnings([str(p) for p in files["damper_controller"]] + [str(typo)], "damper_controller")
    assert len(shared) == 1 and "name no known node" in shared[0]


def test_params_files_are_found_in_ros_args() -> None:
    from baja_control.params.loader import params_files_in_args

    argv = [
        "prog",
        "--bag",
        "x.yaml",
        "--ros-args",
        "-p",
        "a:=1",
        "--params-file",
        "a.yaml",
        "--",
        "--params-file",
        "not_ros.yaml",
        "--ros-args",
        "--params-file",
        "b.yaml",
    ]
    assert params_files_in_args(argv) == ["a.yaml", "b.yaml"]


@pytest.mark.parametrize("timeout", [0.0, 0.005, 0.01])
def test_stale_timeout_must_exceed_one_control_period(timeout: float) -> None:
    """A demand is one period old when the next one is due, plus the latency: a watchdog
    deadline at or below one period keeps the controller in fail-safe forever."""
    from baja_control.damper_controller import DamperControllerParams

    with pytest.raises(ConfigError, match="stale_timeout_s"):
        DamperControllerParams.from_mapping({"period_s": 0.01, "watchdog": {"stale_timeout_s": timeout}})


def test_stale_timeout_of_the_shipped_config_is_kept() -> None:
    from baja_control.damper_controller import DamperControllerParams
    from baja_control.params import load_params

    p = load_params(REPO / "config" / "control.yaml", DamperControllerParams, "damper_controller")
    assert p.watchdog.stale_timeout_s > p.period_s


@pytest.mark.parametrize(("key", "value"), [("lockstep_timeout_s", 0.001), ("startup_timeout_s", 0.0)])
def test_graph_timeouts_that_always_fire_are_refused(key: str, value: float) -> None:
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams

    with pytest.raises(ConfigError, match=key):
        VehicleSimulatorParams.from_mapping({"sim": {key: value}})
