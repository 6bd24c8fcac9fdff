"""Control options shared by ``baja ride``, ``baja handling`` and ``baja quarter-car``.

``add_control_arguments(parser)`` adds ``--control``, ``--gain``, ``--bias``, ``--damper``,
``--estimator`` (and ``--control-config``); ``controller_from_args(args, vehicle_params)``
returns ``(controller, plant)`` for :func:`baja_sim.vehicle.simulate` (``(None, 'ideal')``
when ``--control`` is not given, so the commands run as before); ``control_summary``
gives the JSON additions ``mean_current_a`` (4), ``saturation_pct`` (4), ``mode_switches``.
"""

from __future__ import annotations

import argparse
from typing import Any

from baja_control.names import DAMPER_MODES, ESTIMATORS, FIXED_LAWS, LAWS

CONTROLS = LAWS


def add_control_arguments(parser: argparse.ArgumentParser, quarter_car: bool = False) -> None:
    g = parser.add_argument_group("semi-active control (issue 5)")
    choices = FIXED_LAWS if quarter_car else CONTROLS
    g.add_argument("--control", default=None, choices=choices,
                   help="control law; default: no controller (the plain passive run)")
    g.add_argument("--gain", type=float, default=None,
                   help="control gain G [N s/m] (default from config/control.yaml; seed: 1200 ride, 4000/8000 handling)")
    g.add_argument("--bias", type=float, default=None, help="hybrid bias a, 0..1 (eq. 8; 1 = skyhook)")
    if quarter_car:
        return
    g.add_argument("--damper", default="ideal", choices=DAMPER_MODES,
                   help="ideal: demanded MR forces delivered; model: Bouc-Wen plant, polynomial inverse (seed Ch. 5.2.3)")
    g.add_argument("--estimator", default="sensors", choices=ESTIMATORS,
                   help="controller inputs: true states or the emulated Table 4-2 sensors + estimator")
    g.add_argument("--control-config", default=None,
                   help="control parameter file (default: config/control.yaml)")


def _control_yaml(args: argparse.Namespace):
    """The control parameter file: --control-config, else control.yaml on the config search path
    (None if there is none: the declared defaults are used)."""
    from baja_control.errors import ConfigError
    from baja_control.params.paths import resolve_config

    path = getattr(args, "control_config", None)
    if path:
        return resolve_config(path, key="--control-config")
    try:
        return resolve_config("control.yaml", key="--control-config")
    except ConfigError:
        return None


def law_from_args(args: argparse.Namespace, base=None):
    """LawParams with --control/--gain/--bias applied (validated)."""
    from baja_control.control.params import LawParams

    law = base or LawParams()
    changes: dict[str, Any] = {"law": args.control}
    if args.gain is not None:
        changes["gain_nspm"] = float(args.gain)
    if args.bias is not None:
        changes["bias"] = float(args.bias)
    return law.replace(**changes)


def settings_from_args(args: argparse.Namespace, handling: bool = False):
    from baja_control.control.params import SystemControllerParams
    from baja_control.damper_controller.params import DamperControllerParams
    from baja_control.params import load_params
    from baja_sim.closed_loop import ClosedLoopSettings
    from baja_sim.sensors.params import SensorParams

    path = _control_yaml(args)
    if path is not None:
        control = load_params(path, SystemControllerParams, "system_controller")
        damper = load_params(path, DamperControllerParams, "damper_controller")
        sensors = load_params(path, SensorParams, "sensor_emulator")
    else:
        control, damper, sensors = SystemControllerParams(), DamperControllerParams(), SensorParams()
    law = law_from_args(args, control.law)
    if handling and args.gain is None and args.control in ("skyhook", "groundhook", "hybrid"):
        law = law.replace(gain_nspm=control.decision.handling_gain_nspm)
    if handling:  # seed eq. 60: handling runs condition on the damper's own velocity
        law = law.replace(use_damper_velocity=True)
    if args.control == "decision" and args.gain is not None:
        control = control.replace(decision=control.decision.replace(handling_gain_nspm=float(args.gain)))
    control = control.replace(law=law)
    return ClosedLoopSettings(control=control, damper=damper, sensors=sensors,
                              damper_mode=args.damper, estimator=args.estimator)


def controller_from_args(args: argparse.Namespace, vehicle_params: Any = None, handling: bool = False):
    """(controller, plant) for baja_sim.vehicle.simulate; (None, 'ideal') without --control."""
    if getattr(args, "control", None) is None:
        return None, "ideal"
    from baja_control.damper import seed_polynomial_model
    from baja_sim.closed_loop import ClosedLoopController
    from baja_control.names import PLANT_OF_DAMPER
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import VehicleParams

    vp = vehicle_params or VehicleParams()
    settings = settings_from_args(args, handling=handling)
    plant = PLANT_OF_DAMPER[settings.damper_mode]
    model = build_model(vp, plant=plant)
    return ClosedLoopController(settings, model, vp, seed_polynomial_model()), plant


def quarter_car_controller_from_args(args: argparse.Namespace):
    """Controller for baja_sim.quarter_car (true states, ideal force), or None."""
    if getattr(args, "control", None) is None:
        return None
    from baja_sim.closed_loop.quarter_car import QuarterCarController

    return QuarterCarController(law_from_args(args), passive_damping_nspm=float(args.cs))


def control_summary(controller: Any) -> dict[str, Any]:
    """JSON additions of a closed-loop run (empty without a controller)."""
    if controller is None:
        return {}
    if not hasattr(controller, "damper"):  # quarter car: true states, ideal force, no currents
        law = controller.law
        return {"control": law.law, "gain_nspm": law.gain_nspm, "bias": law.bias}
    law = controller.settings.control.law
    return {
        "control": law.law,
        "gain_nspm": law.gain_nspm,
        "bias": law.bias,
        "damper": controller.settings.damper_mode,
        "estimator": controller.settings.estimator,
        "mean_current_a": [float(x) for x in controller.damper.mean_current_a],
        "saturation_pct": [float(x) for x in controller.damper.saturation_pct],
        "mode_switches": int(controller.system.mode_switches),
        "watchdog_events": int(controller.damper.watchdog.counters.events),
    }
