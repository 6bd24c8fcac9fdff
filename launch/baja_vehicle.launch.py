"""ROS 2 launch file for the vehicle computer: the controllers, the damper driver, the recorder.

On the car the vehicle simulator and the sensor emulator are not started: the
car's logger publishes ``sensors/daq`` (or its drivers the four per-sensor topics,
``graph.sensor_input: per_sensor``; see baja_control/graph/topics.py and
docs/hardware.md). The controllers run composed in one ``control_stack`` process; the
``damper_driver`` turns ``control/damper_current`` into CAN frames (config/can.yaml).
Wall-clock time, no /clock.

The damper controller and the damper driver are managed (lifecycle) nodes: at each start
of their process the lifecycle manager configures and activates them (until then the
board holds its own safe current); a configure that fails ends the launch with the
reason. The control stack is required: its exit ends the launch. The damper driver is
respawned ``RESPAWN_DELAY_S`` after it exits (and configured and activated again).

    ros2 launch baja baja_vehicle.launch.py bag:=/data/run_001 [namespace:=car1]
        [log_level:=debug] [record:=false] [can_params:=/etc/baja/can.yaml]
Discovery: LOCALHOST unless ROS_AUTOMATIC_DISCOVERY_RANGE names a range.
"""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, GroupAction, SetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node, PushRosNamespace

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from baja_common import LAUNCH_ARGUMENTS, RESPAWN_DELAY_S, live_view, managed, required_exit, ros_arguments

from baja_control.graph.discovery import KEY as DISCOVERY_KEY
from baja_control.graph.discovery import discovery_range


def generate_launch_description() -> LaunchDescription:
    config = os.path.join(get_package_share_directory("baja"), "config")
    files = [os.path.join(config, f) for f in ("control.yaml", "graph.yaml") if os.path.exists(os.path.join(config, f))]
    # No name= for the composed executable: a name remap would rename both of its nodes.
    control_stack = Node(
        package="baja",
        executable="control_stack",
        output="screen",
        parameters=files,
        ros_arguments=ros_arguments(),
        on_exit=required_exit("control_stack"),
    )
    driver = Node(
        package="baja",
        executable="damper_driver",
        name="damper_driver",
        output="screen",
        parameters=[LaunchConfiguration("can_params")],
        ros_arguments=ros_arguments(),
        respawn=True,
        respawn_delay=RESPAWN_DELAY_S,
    )
    return LaunchDescription(
        [
            # Discovery stays on this machine unless the user names a range (blank = unset).
            SetEnvironmentVariable(DISCOVERY_KEY, discovery_range(os.environ)),
            *LAUNCH_ARGUMENTS,
            DeclareLaunchArgument("bag", default_value="baja_run", description="output bag directory (new)"),
            DeclareLaunchArgument(
                "can_params",
                default_value=os.path.join(config, "can.yaml"),
                description="the damper driver's parameter file (bus, DBC, fail-safe)",
            ),
            GroupAction(
                [
                    PushRosNamespace(LaunchConfiguration("namespace")),
                    Node(
                        package="baja",
                        executable="recorder",
                        name="recorder",
                        output="screen",
                        parameters=[*files, {"bag_path": LaunchConfiguration("bag"), "include_clock": False}],
                        ros_arguments=ros_arguments(),
                        condition=IfCondition(LaunchConfiguration("record")),
                    ),
                    control_stack,
                    managed(control_stack, ["damper_controller"]),
                    driver,
                    managed(driver, ["damper_driver"]),
                    live_view(),
                ]
            ),
        ]
    )
