"""The names of every choice the project offers, in one place: control laws, damper modes
and plants, estimators, decision modes, scenarios (manoeuvres) and roads.

Each choice is a :class:`enum.StrEnum`, so a member equals its string (``Law.SKYHOOK ==
"skyhook"``) and the YAML files, command lines and messages keep plain strings. The tuples
beside them (``LAWS``, ``DAMPER_MODES``, ...) are what ``choices=`` lists and parameter
validation use; the integer codes are what the numba kernels branch on and what the ROS
messages carry (``DamperForceDemand.MODE_*``). Car side: :mod:`baja_sim` imports it too.
"""

from __future__ import annotations

from enum import StrEnum


class Law(StrEnum):
    """Control law of the system controller (seed Ch. 2.4.1, eq. 1-8; Ch. 5.4 decision)."""

    PASSIVE = "passive"
    SKYHOOK = "skyhook"
    GROUNDHOOK = "groundhook"
    HYBRID = "hybrid"
    SKYHOOK_2STATE = "skyhook_2state"
    GROUNDHOOK_2STATE = "groundhook_2state"
    DECISION = "decision"  # ride/handling switch; runs skyhook with the mode's gain


#: Every law, in the order the command line lists them.
LAWS: tuple[str, ...] = tuple(m.value for m in Law)
#: The laws with fixed gains (everything but the decision strategy, which needs lateral signals).
FIXED_LAWS: tuple[str, ...] = tuple(m.value for m in Law if m is not Law.DECISION)
#: Kernel code of each fixed law (:func:`baja_control.control.kernel.law_demand` branches on
#: these); equal to ``baja_msgs/DamperForceDemand.MODE_*``.
LAW_CODES: dict[str, int] = {
    Law.PASSIVE.value: 0,
    Law.SKYHOOK.value: 1,
    Law.GROUNDHOOK.value: 2,
    Law.HYBRID.value: 3,
    Law.SKYHOOK_2STATE.value: 4,
    Law.GROUNDHOOK_2STATE.value: 5,
}
#: ``DamperForceDemand.MODE_*`` per law: a fixed law's own code; the decision strategy runs skyhook.
MODE_CODES: dict[str, int] = {**LAW_CODES, Law.DECISION.value: LAW_CODES[Law.SKYHOOK]}
#: Laws a gain sweep varies (one gain, and the hybrid's bias).
SWEEP_LAWS: tuple[str, ...] = (Law.SKYHOOK.value, Law.GROUNDHOOK.value, Law.HYBRID.value)


class DecisionMode(StrEnum):
    """Mode of the ride/handling decision strategy (seed Ch. 5.4)."""

    RIDE = "ride"
    HANDLING = "handling"


class DamperMode(StrEnum):
    """How the MR dampers are simulated (seed Ch. 5.2.3)."""

    IDEAL = "ideal"  # the demanded force is delivered
    MODEL = "model"  # Bouc-Wen plant driven by the current of the polynomial inverse


DAMPER_MODES: tuple[str, ...] = tuple(m.value for m in DamperMode)


class Plant(StrEnum):
    """The simulator's MR damper plant."""

    IDEAL = "ideal"  # input: axial force [N]
    BOUC_WEN = "bouc_wen"  # input: coil current [A]


PLANTS: tuple[str, ...] = tuple(m.value for m in Plant)
#: The plant that simulates each damper mode.
PLANT_OF_DAMPER: dict[str, str] = {
    DamperMode.IDEAL.value: Plant.IDEAL.value,
    DamperMode.MODEL.value: Plant.BOUC_WEN.value,
}


class Estimator(StrEnum):
    """Where the controller's inputs come from."""

    SENSORS = "sensors"  # the Table 4-2 sensors and the state estimator
    TRUTH = "truth"  # the simulator's true state


ESTIMATORS: tuple[str, ...] = tuple(m.value for m in Estimator)


class Scenario(StrEnum):
    """The test manoeuvres (seed Ch. 5.2-5.3) and the bump."""

    RIDE = "ride"
    SINGLE_LANE_CHANGE = "single_lane_change"
    SLALOM = "slalom"
    DOUBLE_LANE_CHANGE = "double_lane_change"
    BUMP = "bump"


SCENARIOS: tuple[str, ...] = tuple(m.value for m in Scenario)
#: The handling manoeuvres (a steering input on flat ground).
HANDLING_MANEUVERS: tuple[str, ...] = (
    Scenario.SINGLE_LANE_CHANGE.value,
    Scenario.SLALOM.value,
    Scenario.DOUBLE_LANE_CHANGE.value,
)
#: What a gain sweep can run: the ride and the handling manoeuvres.
SWEEP_TESTS: tuple[str, ...] = (Scenario.RIDE.value, *HANDLING_MANEUVERS)


class Road(StrEnum):
    """Base road names of a road spec (``NAME[:OPTION,...]``, see baja_sim.road.spec)."""

    FLAT = "flat"
    BELGIAN_BLOCK = "belgian_block"
    ISO8608 = "iso8608"
    BUMP = "bump"


ROADS: tuple[str, ...] = tuple(m.value for m in Road)
