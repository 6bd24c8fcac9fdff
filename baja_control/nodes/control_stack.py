"""control_stack: the system controller and the damper controller, two ROS nodes in one process.

The car's control path in one executable: the system controller hands each force demand to
the damper controller in-process (no DDS hop, no second deserialisation: the current is
computed in the same callback as the demand), and still publishes ``control/force_demand``
for the bag and for tools. Both nodes keep their names, parameters (``/system_controller``,
``/damper_controller`` sections of the same parameter files), topics, status and
diagnostics, and each still runs alone (``ros2 run baja system_controller`` /
``damper_controller``): the currents are the same either way (test/ros/test_control_stack.py
checks them cycle by cycle). One lean executor serves both nodes.

The damper controller is a managed (lifecycle) node: the process starts with it
unconfigured (a demand handed over then is not answered); ``lifecycle_manager`` (the launch
files, ``baja graph run``) configures and activates it over its ``~/change_state``
service, which the lean executor serves in the same wait set as the messages (no timer, no
extra wake-up per control period). The system controller is a plain node; its gains are
tuned while the damper controller is inactive (deactivate, set, activate).
"""

from __future__ import annotations

from rclpy.node import Node

from baja_control.nodes.damper_controller import DamperControllerNode
from baja_control.nodes.params_bridge import run_nodes
from baja_control.nodes.system_controller import SystemControllerNode


def _wire(nodes: list[Node]) -> None:
    damper, system = nodes
    system.demand_sink = damper.on_demand  # type: ignore[attr-defined]
    # the gains are tuned while the damper controller is not commanding
    system.command_path_state = lambda: damper.lifecycle_state  # type: ignore[attr-defined]


def main(args: list[str] | None = None) -> int:
    # The damper controller first: it must exist (and command its fail-safe) before any demand.
    return run_nodes([lambda: DamperControllerNode(subscribe_demand=False), SystemControllerNode], args, wire=_wire)


if __name__ == "__main__":
    raise SystemExit(main())
