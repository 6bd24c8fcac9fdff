"""Control options shared by ``baja ride``, ``baja handling`` and ``baja quarter-car``.

``add_control_arguments(parser)`` adds ``--law``, ``--gain-nspm``, ``--bias``, ``--damper``,
``--estimator`` (and ``--control-config``); ``choice_from_args(args)`` turns them into a
:class:`baja_sim.api.ControlChoice` (None without ``--law``: the passive car) and
``settings_from_args(args, handling)`` into the closed loop's settings
(:func:`baja_sim.api.control_settings`).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from baja_sim.api import ControlChoice
    from baja_sim.closed_loop import ClosedLoopSettings

from baja_control.names import DAMPER_MODES, ESTIMATORS, FIXED_LAWS, LAWS

CONTROLS = LAWS


def add_control_arguments(parser: argparse.ArgumentParser, quarter_car: bool = False) -> None:
    from baja_sim.cli.parser import deprecated_aliases

    g = parser.add_argument_group("semi-active control")
    choices = FIXED_LAWS if quarter_car else CONTROLS
    g.add_argument(
        "--law",
        default=None,
        choices=choices,
        help="control law; default: no controller (the passive car, MR dampers off)",
    )
    g.add_argument(
        "--gain-nspm",
        type=float,
        default=None,
        metavar="G",
        help="control gain G [N s/m] (default from config/control.yaml; seed: 1200 ride, 4000/8000 handling)",
    )
    g.add_argument("--bias", type=float, default=None, help="hybrid bias a, 0..1 (eq. 8; 1 = skyhook)")
    deprecated_aliases(parser, {"--control": "--law", "--gain": "--gain-nspm"})
    if quarter_car:
        return
    g.add_argument(
        "--damper",
        default="ideal",
        choices=DAMPER_MODES,
        help="ideal: demanded MR forces delivered; model: Bouc-Wen plant, polynomial inverse (seed Ch. 5.2.3)",
    )
    g.add_argument(
        "--estimator",
        default="sensors",
        choices=ESTIMATORS,
        help="controller inputs: true states or the emulated Table 4-2 sensors + estimator",
    )
    g.add_argument(
        "--control-config",
        default=None,
        help="control parameter file (default: control.yaml of the configuration directory)",
    )


def choice_from_args(args: argparse.Namespace) -> ControlChoice | None:
    """The control the options name; None without ``--law``."""
    from baja_sim.api import ControlChoice

    if getattr(args, "law", None) is None:
        return None
    check_law_option("--gain-nspm", "gain_nspm", args.gain_nspm)
    check_law_option("--bias", "bias", args.bias)
    return ControlChoice(
        args.law, args.gain_nspm, args.bias, getattr(args, "damper", "ideal"), getattr(args, "estimator", "sensors")
    )


def check_law_option(option: str, key: str, value: float | None) -> None:
    """ConfigError naming ``option`` (not the parameter class) if ``value`` is outside the range
    the control law's parameter ``key`` declares (config/control.yaml's schema)."""
    import math

    from baja_control.control.params import LawParams
    from baja_control.errors import ConfigError

    if value is None:
        return
    spec = next(leaf.spec for leaf in LawParams.leaves() if leaf.name == key)
    lo = -math.inf if spec.lo is None else spec.lo
    hi = math.inf if spec.hi is None else spec.hi
    if not (math.isfinite(value) and lo <= value <= hi):
        unit = f" {spec.unit}" if spec.unit and spec.unit != "1" else ""
        raise ConfigError(f"{option} {value:g}: expected {lo:g} .. {hi:g}{unit}")


def control_path(args: argparse.Namespace):
    """The control parameter file the options name (``--control-config``, else control.yaml)."""
    from baja_sim.api import control_file

    return control_file(getattr(args, "control_config", None), key="--control-config")


def settings_from_args(args: argparse.Namespace, handling: bool = False) -> ClosedLoopSettings | None:
    """The closed loop's settings of the options; None without ``--law``."""
    from baja_sim.api import control_settings

    choice = choice_from_args(args)
    return None if choice is None else control_settings(choice, handling, control_path(args))
