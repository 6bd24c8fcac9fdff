"""What the tool offers, each with one line a user reads: laws, scenarios, roads, damper models.

The names come from where they are defined (:mod:`baja_control.names`, the road spec, the
damper fitters); this module only adds the sentence beside each, and a test holds the two
sets equal so no choice goes undescribed. Chapters refer to "Controllable suspension design
using magnetorheological fluid" (University of Pretoria).
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.names import LAWS, ROADS, SCENARIOS, Law, Road, Scenario

#: The MR damper model families ``baja damper fit --model`` fits (Ch. 3).
DAMPER_MODELS: tuple[str, ...] = (
    "bingham",
    "modified_bingham",
    "bouc_wen",
    "kwok",
    "tanh",
    "polynomial",
    "polynomial_split",
    "bls",
)

LAW_TEXT: dict[str, str] = {
    Law.PASSIVE: "no control: the MR dampers at the passive current (c_fac sets the passive damping)",
    Law.SKYHOOK: "continuous skyhook, force = gain x body velocity when dissipative (Ch. 2.4.1)",
    Law.GROUNDHOOK: "continuous groundhook, force = gain x wheel velocity when dissipative (Ch. 2.4.1)",
    Law.HYBRID: "hybrid: gain x (bias x skyhook + (1 - bias) x groundhook) (Ch. 2.4.1, eq. 7-8)",
    Law.SKYHOOK_2STATE: "on-off skyhook: the gain's force or none (Ch. 2.4.1)",
    Law.GROUNDHOOK_2STATE: "on-off groundhook: the gain's force or none (Ch. 2.4.1)",
    Law.DECISION: "ride/handling switch on lateral acceleration, yaw and steering rates; skyhook per mode (Ch. 5.4)",
}

SCENARIO_TEXT: dict[str, str] = {
    Scenario.RIDE: "straight run over a rough road at constant speed; ride comfort (Ch. 5.2)",
    Scenario.SINGLE_LANE_CHANGE: "single lane change on flat ground; yaw rate and roll (Ch. 5.3)",
    Scenario.SLALOM: "slalom on flat ground; rear dampers at the rebound stop (Ch. 5.3)",
    Scenario.DOUBLE_LANE_CHANGE: "double lane change (ISO 3888-1 style) on flat ground (Ch. 5.3)",
    Scenario.BUMP: "a single bump at constant speed; wheel and body transients",
}

ROAD_TEXT: dict[str, str] = {
    Road.FLAT: "flat ground",
    Road.BELGIAN_BLOCK: "the measured Belgian block (OpenCRG); :mirror, :psd or :stones extend it past 10 m",
    Road.ISO8608: "a random road of ISO 8608 class A..H, e.g. iso8608:C",
    Road.BUMP: "flat ground with one bump",
}

DAMPER_MODEL_TEXT: dict[str, str] = {
    "bingham": "Bingham: Coulomb yield force plus viscous damping (Ch. 3)",
    "modified_bingham": "Bingham with an arctangent yield and a time delay (Ch. 3.2.1, eq. 36)",
    "bouc_wen": "Bouc-Wen hysteresis, current-dependent parameters (Ch. 3)",
    "kwok": "Kwok et al. (2006) hysteresis at one current level (Ch. 3, eq. 14-15)",
    "tanh": "current-dependent hyperbolic tangent (Simon 2001; Ch. 3, eq. 16) and its inverse (eq. 17)",
    "polynomial": "polynomial in velocity and current, the damper controller's inverse (Ch. 3)",
    "polynomial_split": "two polynomials, split by the sign of acceleration or displacement (Ch. 3)",
    "bls": "generalised batch least squares with the study's regressor (Ch. 3, eq. 37-41)",
}


@dataclass(frozen=True)
class Entry:
    """One offered choice: the name a command takes and what it is."""

    name: str
    text: str


def _entries(names: tuple[str, ...], text: dict[str, str]) -> tuple[Entry, ...]:
    return tuple(Entry(name, text[name]) for name in names)


#: Every kind ``baja list`` knows, with its entries in the order the commands list them.
CATALOGUE: dict[str, tuple[Entry, ...]] = {
    "laws": _entries(LAWS, LAW_TEXT),
    "scenarios": _entries(SCENARIOS, SCENARIO_TEXT),
    "roads": _entries(ROADS, ROAD_TEXT),
    "models": _entries(DAMPER_MODELS, DAMPER_MODEL_TEXT),
}
