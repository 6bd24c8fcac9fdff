"""ROS 2 launch file of the simulated graph, for real Jazzy installs.

A mirror of ``baja graph run`` (baja_sim/desk_graph/bringup.py): the same nodes with the same
parameter files, in the same order: recorder, controllers, sensor emulator; the damper
controller (a managed node) is configured and activated by the lifecycle manager, and the
simulator starts only then (so the run starts with the controller commanding, as
``baja graph run`` does); a configure that fails ends the launch with the reason. The
simulator is required: when it exits (the scenario done, or a failure) the launch ends and
every process with it.

Arguments: ``mode`` (lockstep | realtime), ``bag`` (output dir), ``record`` (false: no
recorder; the simulator then waits for the other subscribers only, not for the recorder's
30 s start-up timeout), ``composed`` (true: the system and damper controllers in one
``control_stack`` process, the default; false: two processes), ``namespace``,
``log_level``.

    ros2 launch baja baja_sim.launch.py mode:=lockstep bag:=/tmp/baja_bag [record:=false]
Discovery: LOCALHOST unless ROS_AUTOMATIC_DISCOVERY_RANGE names a range.
"""

import os
import sys
from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import (
    DeclareLaunchArgument,
    GroupAction,
    OpaqueFunction,
    RegisterEventHandler,
    SetEnvironmentVariable,
)
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node, PushRosNamespace

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from baja_common import LAUNCH_ARGUMENTS, MANAGER_TIMEOUT_S, live_view, required_exit, ros_arguments

from baja_control.graph.discovery import KEY as DISCOVERY_KEY
from baja_control.graph.discovery import discovery_range


def _graph(context, config: str) -> list:
    from launch.actions import Shutdown

    from baja_sim.desk_graph.bringup import required_subscribers

    arg = lambda name: LaunchConfiguration(name).perform(context)  # noqa: E731
    mode, record, composed = arg("mode"), arg("record").lower() == "true", arg("composed").lower() == "true"
    vehicle = os.path.join(config, "vehicle.yaml")
    control = [
        os.path.join(config, f) for f in ("control.yaml", "graph.yaml") if os.path.exists(os.path.join(config, f))
    ]
    common = {"use_sim_time": mode == "lockstep"}
    ros_args = ros_arguments()

    def node(executable: str, files: list, extra: dict | None = None, **kwargs) -> Node:
        return Node(
            package="baja",
            executable=executable,
            name=executable,
            output="screen",
            parameters=[*files, {**common, **(extra or {})}],
            ros_arguments=ros_args,
            **kwargs,
        )

    actions: list = [PushRosNamespace(LaunchConfiguration("namespace"))]
    if record:
        actions.append(node("recorder", control, {"bag_path": arg("bag")}))
    if composed:
        # No name= for the composed executable: a name remap would rename both of its nodes.
        actions.append(
            Node(
                package="baja",
                executable="control_stack",
                output="screen",
                parameters=[*control, common],
                ros_arguments=ros_args,
            )
        )
    else:
        actions += [node("damper_controller", control), node("system_controller", control)]
    actions.append(node("sensor_emulator", control))
    actions.append(live_view())
    required = required_subscribers([Path(vehicle), *map(Path, control)], record, arg("namespace"))
    simulator = Node(
        package="baja",
        executable="vehicle_simulator",
        name="vehicle_simulator",
        output="screen",
        parameters=[vehicle, *control, {"sim.mode": mode, "sim.required_subscribers": required}],
        ros_arguments=ros_args,
        on_exit=required_exit("vehicle_simulator"),
    )
    manager = Node(
        package="baja",
        executable="lifecycle_manager",
        name="lifecycle_manager",
        output="screen",
        arguments=["damper_controller", "--timeout", str(MANAGER_TIMEOUT_S)],
        ros_arguments=ros_args,
    )

    def after_manager(event, _context) -> list:
        if event.returncode != 0:
            return [
                Shutdown(
                    reason="damper_controller could not be configured and activated "
                    "(the lifecycle manager's error above)"
                )
            ]
        return [GroupAction([PushRosNamespace(LaunchConfiguration("namespace")), simulator])]

    actions += [RegisterEventHandler(OnProcessExit(target_action=manager, on_exit=after_manager)), manager]
    return [GroupAction(actions)]


def generate_launch_description() -> LaunchDescription:
    config = os.path.join(get_package_share_directory("baja"), "config")
    return LaunchDescription(
        [
            # Discovery stays on this machine unless the user names a range (blank = unset).
            SetEnvironmentVariable(DISCOVERY_KEY, discovery_range(os.environ)),
            *LAUNCH_ARGUMENTS,
            DeclareLaunchArgument("mode", default_value="lockstep", description="lockstep | realtime"),
            DeclareLaunchArgument("bag", default_value="baja_bag", description="output bag directory (new)"),
            DeclareLaunchArgument(
                "composed", default_value="true", description="true: control_stack (both controllers, one process)"
            ),
            OpaqueFunction(function=_graph, args=[config]),
        ]
    )
