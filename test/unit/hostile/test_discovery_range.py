"""ROS discovery stays on this machine unless the user names a range: a variable set but
empty (``ROS_AUTOMATIC_DISCOVERY_RANGE=``) counts as unset everywhere (rcl would otherwise
fall back to multicast discovery on every network)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import types
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
KEY = "ROS_AUTOMATIC_DISCOVERY_RANGE"


@pytest.mark.parametrize(
    ("value", "expected"),
    [(None, "LOCALHOST"), ("", "LOCALHOST"), ("  ", "LOCALHOST"), ("SUBNET", "SUBNET"), ("OFF", "OFF")],
)
def test_ros_env_treats_empty_as_unset(monkeypatch, value: str | None, expected: str) -> None:
    from baja_sim.process_group import ros_env

    if value is None:
        monkeypatch.delenv(KEY, raising=False)
    else:
        monkeypatch.setenv(KEY, value)
    assert ros_env()[KEY] == expected


def test_conftest_treats_empty_as_unset() -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env[KEY] = ""
    env["PYTHONPATH"] = str(REPO)
    code = (
        "import importlib.util, os; s = importlib.util.spec_from_file_location('c', 'test/conftest.py'); "
        f"m = importlib.util.module_from_spec(s); s.loader.exec_module(m); print(os.environ['{KEY}'])"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "LOCALHOST", out.stderr


def test_makefile_treats_empty_as_unset() -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env[KEY] = ""
    out = subprocess.run(
        ["make", "-s", "--no-print-directory", "--eval", f'show-range: ; @echo "[$${KEY}]"', "show-range"],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.stdout.strip() == "[LOCALHOST]", out.stderr
    env[KEY] = "SUBNET"
    out = subprocess.run(
        ["make", "-s", "--no-print-directory", "--eval", f'show-range: ; @echo "[$${KEY}]"', "show-range"],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.stdout.strip() == "[SUBNET]", out.stderr


def test_ci_script_treats_empty_as_unset() -> None:
    lines = [ln for ln in (REPO / ".ci" / "run").read_text().splitlines() if ln.startswith(f"export {KEY}")]
    assert lines
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env[KEY] = ""
    out = subprocess.run(
        ["bash", "-c", "set -euo pipefail; " + "; ".join(lines) + f'; echo "[${KEY}]"'],
        env=env,
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert out.stdout.strip() == "[LOCALHOST]"


class _Action:
    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _Configuration(_Action):
    def perform(self, context):
        return context[self.args[0]]


def _load_launch(monkeypatch, name: str):
    """Import a launch file with stand-ins for launch / launch_ros that record what the file
    builds (the real runs: test/ros/test_launch.py, where launch_ros is installed)."""
    launch = types.ModuleType("launch")
    launch.LaunchDescription = lambda actions: list(actions)
    actions = types.ModuleType("launch.actions")
    for kind in (
        "DeclareLaunchArgument",
        "SetEnvironmentVariable",
        "GroupAction",
        "OpaqueFunction",
        "RegisterEventHandler",
        "Shutdown",
    ):
        setattr(actions, kind, type(kind, (_Action,), {}))
    events = types.ModuleType("launch.event_handlers")
    events.OnProcessExit = type("OnProcessExit", (_Action,), {})
    events.OnProcessStart = type("OnProcessStart", (_Action,), {})
    conditions = types.ModuleType("launch.conditions")
    conditions.IfCondition = type("IfCondition", (_Action,), {})
    conditions.UnlessCondition = type("UnlessCondition", (_Action,), {})
    subs = types.ModuleType("launch.substitutions")
    subs.LaunchConfiguration = type("LaunchConfiguration", (_Configuration,), {})
    subs.PythonExpression = type("PythonExpression", (_Action,), {})
    subs.EnvironmentVariable = type("EnvironmentVariable", (_Action,), {})
    ros = types.ModuleType("launch_ros")
    ros_actions = types.ModuleType("launch_ros.actions")
    ros_actions.Node = type("Node", (_Action,), {})
    ros_actions.PushRosNamespace = type("PushRosNamespace", (_Action,), {})
    ros_params = types.ModuleType("launch_ros.parameter_descriptions")
    ros_params.ParameterValue = type("ParameterValue", (_Action,), {})
    ament = types.ModuleType("ament_index_python")
    ament_pk = types.ModuleType("ament_index_python.packages")
    ament_pk.get_package_share_directory = lambda pkg: str(REPO)
    for mod in (launch, actions, events, conditions, subs, ros, ros_actions, ros_params, ament, ament_pk):
        monkeypatch.setitem(sys.modules, mod.__name__, mod)
    monkeypatch.delitem(sys.modules, "baja_common", raising=False)  # the launch files' shared part, on the stand-ins
    spec = importlib.util.spec_from_file_location(f"_launch_{name}", REPO / "launch" / name)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate_launch_description()


def _flat(actions: list, arguments: dict[str, str] | None = None) -> list:
    """Every action, the groups' and (evaluated with ``arguments``) the opaque functions' too."""
    out = []
    for a in actions:
        out.append(a)
        if type(a).__name__ == "GroupAction":
            out += _flat(a.args[0], arguments)
        elif type(a).__name__ == "OpaqueFunction" and arguments is not None:
            out += _flat(a.kwargs["function"](arguments, *a.kwargs.get("args", [])), arguments)
    return out


@pytest.mark.parametrize("name", ["baja_sim.launch.py", "baja_vehicle.launch.py"])
@pytest.mark.parametrize(("value", "expected"), [(None, "LOCALHOST"), ("", "LOCALHOST"), ("SUBNET", "SUBNET")])
def test_launch_files_set_localhost_unless_a_range_is_named(monkeypatch, name: str, value, expected) -> None:
    if value is None:
        monkeypatch.delenv(KEY, raising=False)
    else:
        monkeypatch.setenv(KEY, value)
    actions = _load_launch(monkeypatch, name)
    kinds = [type(a).__name__ for a in actions]
    sets = [a for a in actions if type(a).__name__ == "SetEnvironmentVariable"]
    assert [a.args or (a.kwargs.get("name"), a.kwargs.get("value")) for a in sets] == [(KEY, expected)]
    assert kinds[0] == "SetEnvironmentVariable"  # before any node starts


def test_launch_files_run_the_composed_control_stack(monkeypatch) -> None:
    """The car's launch file starts the controllers composed (one process) and the damper
    driver; the simulated graph's does so by default (``composed:=true``), the standalone
    pair only otherwise."""
    monkeypatch.setenv(KEY, "LOCALHOST")
    vehicle = _load_launch(monkeypatch, "baja_vehicle.launch.py")
    defaults = {
        a.args[0] if a.args else a.kwargs.get("name"): a.kwargs.get("default_value")
        for a in vehicle
        if type(a).__name__ == "DeclareLaunchArgument"
    }
    car = [a for a in _flat(vehicle, defaults) if type(a).__name__ == "Node"]
    assert sorted(a.kwargs["executable"] for a in car) == [
        "control_stack",
        "damper_driver",
        "daq_bridge",
        "lifecycle_manager",
        "live_view",
        "recorder",
    ]
    view = next(a for a in car if a.kwargs["executable"] == "live_view")
    assert type(view.kwargs["condition"]).__name__ == "IfCondition"  # only with live_view:=true
    stack = next(a for a in car if a.kwargs["executable"] == "control_stack")
    assert "name" not in stack.kwargs  # a name remap would rename both of its nodes
    top = _load_launch(monkeypatch, "baja_sim.launch.py")
    args = {
        a.args[0] if a.args else a.kwargs.get("name"): a.kwargs.get("default_value")
        for a in top
        if type(a).__name__ == "DeclareLaunchArgument"
    }
    assert args["composed"] == "true"
    for composed, controllers in (("true", ["control_stack"]), ("false", ["damper_controller", "system_controller"])):
        values = {**args, "composed": composed, "namespace": ""}
        sim = [a.kwargs["executable"] for a in _flat(top, values) if type(a).__name__ == "Node"]
        assert [e for e in sim if e in ("control_stack", "damper_controller", "system_controller")] == controllers
