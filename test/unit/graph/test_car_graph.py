"""The car graph description (config/car/car_graph.yaml): what it says, what it refuses, and that
the vehicle launch file and the launch-free runner (``baja car run``) start the same graph.

The launch file is imported with stand-ins for launch / launch_ros that record what it builds
(``test/unit/hostile/test_discovery_range.py``); the runner's command lines come from
:mod:`baja_sim.desk_graph.car_run` without starting anything."""

from __future__ import annotations

import ast
import copy
import sys
from pathlib import Path

import pytest
import yaml

from baja_control.graph.car_graph import CarGraphError, load_car_graph, parse_car_graph

REPO = Path(__file__).resolve().parents[3]
CONFIG = REPO / "config"
sys.path.insert(0, str(REPO / "test" / "unit" / "hostile"))
from test_discovery_range import _flat, _load_launch  # noqa: E402


def _doc() -> dict:
    return yaml.safe_load((CONFIG / "car" / "car_graph.yaml").read_text())


def test_the_car_graph_names_every_car_process_and_their_can_channels() -> None:
    g = load_car_graph(CONFIG / "car" / "car_graph.yaml", CONFIG)
    assert [p.name for p in g.processes] == ["control_stack", "damper_driver", "daq_bridge", "recorder"]
    can = yaml.safe_load((CONFIG / "can.yaml").read_text())
    # the channels are read from the CAN nodes' parameter file, not written twice
    assert g.process("damper_driver").can_channel == can["/**/damper_driver"]["ros__parameters"]["bus"]["channel"]
    assert g.process("daq_bridge").can_channel == can["/**/daq_bridge"]["ros__parameters"]["bus"]["channel"]
    assert g.process("control_stack").can_channel is None
    assert g.managed == ("damper_controller", "damper_driver")
    assert g.process("control_stack").required and g.process("damper_driver").respawn
    # a lost recorder never stops control: it respawns (into a new bag part), after a delay
    rec = g.process("recorder")
    assert rec.record and rec.respawn and not rec.required and rec.respawn_delay_s > 0.0
    # the bridge and the driver beside the control stack at real-time priority
    prio = {p.name: p.realtime.priority for p in g.processes}
    assert prio["damper_driver"] == prio["daq_bridge"] == prio["control_stack"] > 0


def test_every_executable_is_one_setup_py_declares() -> None:
    tree = ast.parse((REPO / "setup.py").read_text())
    (nodes,) = [n.value for n in tree.body if isinstance(n, ast.AnnAssign) and getattr(n.target, "id", "") == "NODES"]
    declared = ast.literal_eval(nodes)
    from baja_sim.desk_graph.car_run import module_of

    g = load_car_graph(CONFIG / "car" / "car_graph.yaml", CONFIG)
    for exe in [p.executable for p in g.processes] + [g.supervisor.executable]:
        assert declared[exe] == f"{module_of(exe)}:main"


@pytest.mark.parametrize(
    ("path", "value", "words"),
    [
        (("processes", 0, "executable"), "control_stack; rm -rf /", "executable"),
        (("processes", 0, "nodes"), ["a b"], "nodes[0]"),
        (("processes", 0, "parameters"), ["../etc/passwd.yaml"], "parameters[0]"),
        (("processes", 0, "parameters"), ["missing.yaml"], "configuration directory"),
        (("processes", 0, "policy"), "sometimes", "policy"),
        (("processes", 1, "respawn_delay_s"), 0.0, "respawn_delay_s"),
        (("processes", 0, "realtime", "priority"), 100, "priority"),
        (("processes", 0, "realtime", "priority"), True, "priority"),
        (("processes", 0, "managed"), ["recorder"], "managed"),
        (("processes", 0, "unknown_key"), 1, "unknown_key"),
        (("memory", "mlockall"), "yes", "mlockall"),
        (("supervisor", "poll_period_s"), -1, "poll_period_s"),
    ],
)
def test_bad_values_are_refused_with_one_line_naming_the_key(path, value, words) -> None:
    doc = _doc()
    target = doc
    for k in path[:-1]:
        target = target[k]
    target[path[-1]] = value
    with pytest.raises(CarGraphError) as err:
        parse_car_graph(doc, "car graph 'x'", CONFIG)
    msg = str(err.value)
    assert "\n" not in msg and words in msg and msg.startswith("car graph 'x'")


def test_a_process_twice_or_a_channel_twice_is_refused(tmp_path: Path) -> None:
    doc = _doc()
    doc["processes"].append(copy.deepcopy(doc["processes"][0]))
    with pytest.raises(CarGraphError, match="appear once"):
        parse_car_graph(doc, "g", CONFIG)
    # two processes on one CAN channel (a second driver on the board's bus)
    (tmp_path / "can.yaml").write_text((CONFIG / "can.yaml").read_text().replace("channel: can1", "channel: can0"))
    doc = _doc()
    doc["processes"] = [p for p in doc["processes"] if p["name"] in ("damper_driver", "daq_bridge")]
    with pytest.raises(CarGraphError, match="each CAN channel used by one process"):
        parse_car_graph(doc, "g", tmp_path)


def _launch_nodes(monkeypatch, **arguments: str) -> list:
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    top = _load_launch(monkeypatch, "baja_vehicle.launch.py")
    values = {
        a.args[0] if a.args else a.kwargs.get("name"): a.kwargs.get("default_value")
        for a in top
        if type(a).__name__ == "DeclareLaunchArgument"
    }
    values.update({"namespace": "", **arguments})
    return [a for a in _flat(top, values) if type(a).__name__ == "Node" and a.kwargs["executable"] != "live_view"]


def _launch_view(node) -> tuple:
    kw = node.kwargs
    files = tuple(Path(p).name for p in kw.get("parameters", ()) if isinstance(p, str))
    policy = "required" if "on_exit" in kw else "respawn" if kw.get("respawn") else "once"
    return (
        kw["executable"],
        kw.get("name"),
        files,
        policy,
        kw.get("respawn_delay"),
        tuple(kw.get("arguments", ())),
        kw.get("prefix", ""),
    )


def _runner_view(monkeypatch) -> list[tuple]:
    from baja_sim.desk_graph import car_run

    g = load_car_graph(CONFIG / "car" / "car_graph.yaml", CONFIG)
    out = []
    for p in g.processes:
        cmd = car_run.process_command(p, CONFIG, 29536, Path("/tmp/bag"), "python", realtime=True)
        files = tuple(Path(cmd[i + 1]).name for i, a in enumerate(cmd) if a == "--params-file")
        prefix = cmd[: cmd.index("python")]
        assert cmd[cmd.index("python") + 1 : cmd.index("python") + 3] == ["-m", car_run.module_of(p.executable)]
        out.append(
            (
                p.executable,
                p.nodes[0] if len(p.nodes) == 1 else None,
                files,
                p.policy,
                p.respawn_delay_s if p.respawn else None,
                (),
                " ".join(prefix),
            )
        )
    sup = car_run.supervisor_command(g, "python")
    args = tuple(sup[3 : sup.index("--ros-args")])
    out.append(("lifecycle_manager", sup[-1].split(":=")[1], (), "required", None, args, ""))
    return out


def test_the_launch_file_and_the_runner_start_the_same_graph(monkeypatch) -> None:
    launch = sorted(_launch_view(n) for n in _launch_nodes(monkeypatch))
    runner = sorted(_runner_view(monkeypatch))
    assert launch == runner
    names = [v[0] for v in launch]
    assert "daq_bridge" in names  # the car's sensor input
    supervisor = next(v for v in launch if v[0] == "lifecycle_manager")
    assert "--supervise" in supervisor[5] and {"damper_controller", "damper_driver"} <= set(supervisor[5])


def test_record_false_and_realtime_false(monkeypatch) -> None:
    nodes = _launch_nodes(monkeypatch, record="false", realtime="false")
    assert "recorder" not in [n.kwargs["executable"] for n in nodes]
    assert all("prefix" not in n.kwargs for n in nodes)
    rt = {n.kwargs["executable"]: n.kwargs.get("prefix", "") for n in _launch_nodes(monkeypatch)}
    for name in ("control_stack", "damper_driver", "daq_bridge"):
        p = load_car_graph(CONFIG / "car" / "car_graph.yaml", CONFIG).process(name).realtime
        cpus = ",".join(str(c) for c in p.cpus)
        assert rt[name] == f"taskset -c {cpus} chrt -f {p.priority}"


def test_a_required_exit_ends_the_launch_with_an_error_but_a_clean_stop_does_not(monkeypatch) -> None:
    nodes = _launch_nodes(monkeypatch)
    stack = next(n for n in nodes if n.kwargs["executable"] == "control_stack")
    on_exit = stack.kwargs["on_exit"]

    class Event:
        returncode = -9

    class Running:
        is_shutdown = False

    class Stopping:
        is_shutdown = True

    with pytest.raises(RuntimeError, match="required process control_stack exited"):
        on_exit(Event(), Running())
    assert on_exit(Event(), Stopping()) is None
    # every process gets the description's memory settings
    g = load_car_graph(CONFIG / "car" / "car_graph.yaml", CONFIG)
    assert all(n.kwargs.get("additional_env", g.memory.env()) == g.memory.env() for n in nodes[:-1])


def test_the_rig_runs_on_the_cpus_no_real_time_process_is_pinned_to(monkeypatch) -> None:
    """The rehearsal's hardware stand-ins (rig, probe) go where the car's SCHED_FIFO processes
    are not pinned (the car graph's realtime.cpus); with none pinned, or none left, nowhere in
    particular."""
    from baja_control.errors import ConfigError
    from baja_sim.desk_graph import car_run

    g = load_car_graph()
    pinned = {c for p in g.processes if p.realtime.priority > 0 for c in p.realtime.cpus}
    assert pinned == {1}  # config/car/car_graph.yaml: the real-time processes on CPU 1
    monkeypatch.setattr(car_run.os, "sched_getaffinity", lambda pid: {0, 1, 2, 3})
    assert car_run.outside_cpus(g) == (0, 2, 3)
    monkeypatch.setattr(car_run.os, "sched_getaffinity", lambda pid: {1})
    assert car_run.outside_cpus(g) == ()
    with pytest.raises(ConfigError, match="rig priority 99"):
        car_run.CarRun(bag=Path("b"), out=Path("o"), rig_rt_priority=99)
