"""ROS 2 launch file for the vehicle computer: the car graph of ``config/car/car_graph.yaml``.

Every process comes from that description (baja_control/graph/car_graph.py), which the
launch-free rehearsal ``baja car run --hardware-sim`` reads as well: the composed
``control_stack`` (system and damper controllers), the ``damper_driver`` (CAN to the
current-driver board, ``can0``), the ``daq_bridge`` (the data logger's CAN frames, ``can1``,
to ``sensors/daq``), the recorder, and the lifecycle supervisor (``lifecycle_manager
--supervise``), which configures and activates the managed nodes (damper_controller,
damper_driver) and re-activates one that respawned or came back from its error state.
Wall-clock time, no /clock.

Policy per process (the description's): ``required`` (control_stack, the supervisor): its
exit ends the launch with a non-zero exit code, so the unit restarts the graph; ``respawn``
(damper_driver, daq_bridge, recorder): started again after its delay (the recorder into the
next part of the bag, ``<bag>.1``, ``<bag>.2``, ...). Real time:
with ``realtime:=true`` (the default) each process runs under its ``chrt -f``/``taskset``
prefix (the unit allows it: LimitRTPRIO, LimitMEMLOCK); every process gets the
description's memory settings (mlockall, gc.freeze) in its environment.

    ros2 launch baja baja_vehicle.launch.py bag:=/data/run_001 [namespace:=car1]
        [log_level:=debug] [record:=false] [can_params:=/etc/baja/can.yaml] [realtime:=false]
Discovery: LOCALHOST unless ROS_AUTOMATIC_DISCOVERY_RANGE names a range.
"""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, GroupAction, OpaqueFunction, SetEnvironmentVariable
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node, PushRosNamespace

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from baja_common import LAUNCH_ARGUMENTS, live_view, required_failure, ros_arguments

from baja_control.graph.car_graph import CAR_GRAPH_FILE, load_car_graph
from baja_control.graph.discovery import KEY as DISCOVERY_KEY
from baja_control.graph.discovery import discovery_range

#: The parameter file a CAN process reads, replaced by the ``can_params`` argument.
CAN_FILE = "can.yaml"


def car_nodes(context, config: str) -> list:
    """The car graph's processes as launch_ros Nodes (evaluated with the launch arguments)."""
    arg = lambda name: LaunchConfiguration(name).perform(context)  # noqa: E731
    graph = load_car_graph(os.path.join(config, CAR_GRAPH_FILE), config_dir=config)
    record = arg("record").lower() == "true"
    realtime = arg("realtime").lower() == "true"
    env = graph.memory.env()
    out: list = []
    for p in graph.processes:
        if p.record and not record:
            continue
        params: list = [arg("can_params") if f == CAN_FILE else os.path.join(config, f) for f in p.parameters]
        if p.record:
            params.append({"bag_path": arg("bag"), "include_clock": False})
        kwargs: dict = {}
        if len(p.nodes) == 1:  # a composed process gets no name= (a remap would rename all its nodes)
            kwargs["name"] = p.nodes[0]
        if realtime and p.realtime.prefix():
            kwargs["prefix"] = " ".join(p.realtime.prefix())
        if p.required:
            kwargs["on_exit"] = required_failure(p.name)
        elif p.respawn:
            kwargs["respawn"] = True
            kwargs["respawn_delay"] = p.respawn_delay_s
        out.append(
            Node(
                package="baja",
                executable=p.executable,
                output="screen",
                parameters=params,
                ros_arguments=ros_arguments(),
                additional_env=env,
                **kwargs,
            )
        )
    out.append(
        Node(
            package="baja",
            executable=graph.supervisor.executable,
            name="lifecycle_supervisor",
            output="screen",
            arguments=graph.supervisor.arguments(graph.managed),
            ros_arguments=ros_arguments(),
            on_exit=required_failure("lifecycle_supervisor"),
        )
    )
    return [GroupAction([PushRosNamespace(LaunchConfiguration("namespace")), *out, live_view()])]


def generate_launch_description() -> LaunchDescription:
    config = os.path.join(get_package_share_directory("baja"), "config")
    return LaunchDescription(
        [
            # Discovery stays on this machine unless the user names a range (blank = unset).
            SetEnvironmentVariable(DISCOVERY_KEY, discovery_range(os.environ)),
            *LAUNCH_ARGUMENTS,
            DeclareLaunchArgument("bag", default_value="baja_run", description="output bag directory (new)"),
            DeclareLaunchArgument(
                "can_params",
                default_value=os.path.join(config, CAN_FILE),
                description="the CAN nodes' parameter file (buses, DBCs, fail-safe)",
            ),
            DeclareLaunchArgument(
                "realtime",
                default_value="true",
                description="true: each process at the car graph's SCHED_FIFO priority (chrt -f)",
            ),
            OpaqueFunction(function=car_nodes, args=[config]),
        ]
    )
