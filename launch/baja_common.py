"""Pieces shared by the launch files (imported by them; not a launch file itself).

- ``LAUNCH_ARGUMENTS``: ``namespace`` (the whole graph under it; topics are relative),
  ``log_level`` (every node's, e.g. ``debug``, ``info``, ``warn``), ``record`` (``false``:
  no recorder), ``live_view`` (``true``: the Foxglove live view, docs/live_view.md, on
  ``live_view_host``:``live_view_port``, 127.0.0.1:8765 by default).
- :func:`live_view`: that node (started only with ``live_view:=true``).
- :func:`managed`: the lifecycle manager (``baja_control.nodes.lifecycle_manager``) started
  at every start of a process with managed nodes (the first start and each respawn): it
  configures and activates them; if it fails (e.g. a parameter that fails validation), the
  launch ends with its one-line reason.

A required node of the simulated graph (the simulator) is given ``on_exit=required_exit(...)``:
its exit ends the launch (exit 0: the scenario is done). A required car process
(``config/car/car_graph.yaml``) is given ``on_exit=required_failure(...)``: its exit ends the
launch with a non-zero exit code, so the unit restarts the car graph.
"""

from __future__ import annotations

from typing import Any

from launch.actions import DeclareLaunchArgument, RegisterEventHandler, Shutdown
from launch.conditions import IfCondition
from launch.event_handlers import OnProcessExit, OnProcessStart
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

#: How long a respawned driver waits before it starts again [s] (assumption: long enough for
#: a SocketCAN link or a USB adapter to come back, short against a run).
RESPAWN_DELAY_S = 2.0
#: How long the lifecycle manager waits for a node's services [s] (start-up: imports, numba cache).
MANAGER_TIMEOUT_S = 60.0

LAUNCH_ARGUMENTS = [
    DeclareLaunchArgument("namespace", default_value="", description="run the graph under this namespace"),
    DeclareLaunchArgument("log_level", default_value="info", description="every node's log level"),
    DeclareLaunchArgument("record", default_value="true", description="false: no recorder (no bag)"),
    DeclareLaunchArgument(
        "live_view", default_value="false", description="true: serve the topics to Foxglove (docs/live_view.md)"
    ),
    DeclareLaunchArgument(
        "live_view_host", default_value="127.0.0.1", description="the live view's address (loopback: SSH tunnel)"
    ),
    DeclareLaunchArgument("live_view_port", default_value="8765", description="the live view's WebSocket port"),
]


def live_view() -> Node:
    """The Foxglove live view, started with ``live_view:=true`` (it needs no parameter file)."""
    return Node(
        package="baja",
        executable="live_view",
        name="live_view",
        output="screen",
        parameters=[
            {
                "host": LaunchConfiguration("live_view_host"),
                "port": ParameterValue(LaunchConfiguration("live_view_port"), value_type=int),
            }
        ],
        ros_arguments=ros_arguments(),
        condition=IfCondition(LaunchConfiguration("live_view")),
    )


def ros_arguments() -> list[Any]:
    return ["--log-level", LaunchConfiguration("log_level")]


def required_exit(what: str) -> list[Any]:
    """``on_exit`` of a node the graph makes no sense without: its exit ends the launch."""
    return [Shutdown(reason=f"{what} exited")]


class RequiredProcessExited(RuntimeError):
    """A required car process exited: the launch ends with a non-zero exit (launch reports an
    exception from an event handler and returns 1), so the unit's ``Restart=`` restarts it."""


def required_failure(what: str) -> Any:
    """``on_exit`` of a required car process: its exit ends the launch with a non-zero exit code
    (a ``Shutdown`` action would end it with 0, and systemd would not restart the car).
    An exit while the launch is already stopping (SIGINT/SIGTERM to the unit) is the clean stop."""

    def on_exit(event: Any, context: Any) -> None:
        if getattr(context, "is_shutdown", False):
            return None
        raise RequiredProcessExited(
            f"required process {what} exited (code {getattr(event, 'returncode', '?')}): the car graph is stopped"
        )

    return on_exit


def managed(process: Node, nodes: list[str]) -> RegisterEventHandler:
    """At every start of ``process``: configure and activate its managed ``nodes``."""

    def on_start(event: Any, context: Any) -> list[Any]:
        # The namespace explicitly: this runs after the group that pushed it has ended.
        manager = Node(
            package="baja",
            executable="lifecycle_manager",
            output="screen",
            name=f"lifecycle_manager_{'_'.join(nodes)}",
            namespace=LaunchConfiguration("namespace"),
            arguments=[*nodes, "--timeout", str(MANAGER_TIMEOUT_S)],
            ros_arguments=ros_arguments(),
        )

        def on_exit(exit_event: Any, exit_context: Any) -> list[Any]:
            if exit_event.returncode != 0:
                return [
                    Shutdown(
                        reason=f"{', '.join(nodes)} could not be configured and activated "
                        "(the lifecycle manager's error above)"
                    )
                ]
            return []

        return [RegisterEventHandler(OnProcessExit(target_action=manager, on_exit=on_exit)), manager]

    return RegisterEventHandler(OnProcessStart(target_action=process, on_start=on_start))
