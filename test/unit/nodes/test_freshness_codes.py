"""The safety policy's state and level numbers are the messages' constants."""

from __future__ import annotations

from baja_control.graph.freshness import CommandState, Level


def test_command_states_are_the_damper_current_command_states() -> None:
    from baja_msgs.msg import DamperCurrentCommand

    for state in CommandState:
        assert getattr(DamperCurrentCommand, f"STATE_{state.name}") == state.value


def test_levels_are_the_controller_status_and_diagnostic_levels() -> None:
    from diagnostic_msgs.msg import DiagnosticStatus

    from baja_msgs.msg import ControllerStatus

    for level in Level:
        assert getattr(ControllerStatus, f"LEVEL_{level.name}") == level.value
        assert getattr(DiagnosticStatus, level.name) == bytes([level.value])
