"""The names module is the one source of the choices: the kernels branch on its codes, the
messages carry them, and every command-line choice list of those kinds is one of its tuples."""

import argparse

import numpy as np
import pytest

from baja_control import names
from baja_control.control.params import LawParams, MrShareParams, SystemControllerParams
from baja_control.control.system import SystemController
from baja_control.estimation import StateEstimate

# A corner where every law gives a different, non-zero force (zs*rel > 0 and zu*rel < 0).
ZS, ZU, REL = 0.4, -0.3, 0.2
GAIN, BIAS, C_ON, C_OFF = 1000.0, 0.25, 3000.0, 500.0
EXPECTED = {  # seed eq. 1-8, Ch. 2.4.1.3, written out for this corner
    "passive": 0.0,
    "skyhook": GAIN * ZS,
    "groundhook": -GAIN * ZU,
    "hybrid": GAIN * (BIAS * ZS + (1 - BIAS) * -ZU),
    "skyhook_2state": C_ON * REL,
    "groundhook_2state": C_ON * REL,
}


def test_every_fixed_law_has_a_code_and_an_expected_force():
    assert set(names.LAW_CODES) == set(names.FIXED_LAWS) == set(EXPECTED)
    assert sorted(names.LAW_CODES.values()) == list(range(len(names.FIXED_LAWS)))
    assert len(set(EXPECTED.values())) == len(EXPECTED) - 1  # only the two 2-state forces agree here


def test_law_codes_are_the_message_mode_codes():
    from baja_msgs.msg import DamperForceDemand as M

    assert names.MODE_CODES == {
        "passive": M.MODE_PASSIVE,
        "skyhook": M.MODE_SKYHOOK,
        "groundhook": M.MODE_GROUNDHOOK,
        "hybrid": M.MODE_HYBRID,
        "skyhook_2state": M.MODE_SKYHOOK_ON_OFF,
        "groundhook_2state": M.MODE_GROUNDHOOK_ON_OFF,
        "decision": M.MODE_SKYHOOK,
    }


def _law(name):
    return LawParams(law=name, gain_nspm=GAIN, bias=BIAS, on_damping_nspm=C_ON, off_damping_nspm=C_OFF)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_system_controller_gives_each_laws_force(name):
    p = SystemControllerParams(law=_law(name), share=MrShareParams(subtract_passive=False, dissipative_only=False))
    ctl = SystemController(p, np.ones(4))
    v = np.full(4, 1.0)
    cmd = ctl.step(StateEstimate(0.0, ZS * v, ZU * v, REL * v, REL * v, np.zeros(4), 0.0, 0.0, 0.0))
    np.testing.assert_allclose(cmd.demand_vertical_n, EXPECTED[name], rtol=1e-12)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_batch_kernel_gives_each_laws_force(name):
    from baja_sim.studies import batch_control as B
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import VehicleParams

    m = build_model(VehicleParams(), plant="ideal")
    ctl = B.BatchControl.from_settings(_settings(name), force_limits_n=(-1e9, 1e9)).row()
    aux = np.zeros(K.N_AUX)
    aux[K.A_BODYVZ : K.A_BODYVZ + 4] = ZS
    aux[K.A_WVEL : K.A_WVEL + 4] = ZU
    zsu = ZS - ZU
    aux[K.A_SVEL : K.A_SVEL + 4] = zsu  # rel = xmr (eq. 60) = zs - zu here, so both conditions agree
    out = np.zeros(4)
    B.control_law(ctl, aux, m.P, m.damper_v, m.damper_f, out)
    expected = {**EXPECTED, "skyhook_2state": C_ON * zsu, "groundhook_2state": C_ON * zsu}[name]
    np.testing.assert_allclose(out * m.P[K.P_RM : K.P_RM + 4], expected, rtol=1e-12)


def _settings(name):
    from baja_sim.closed_loop import ClosedLoopSettings

    p = SystemControllerParams(
        law=_law(name).replace(use_damper_velocity=True),
        share=MrShareParams(subtract_passive=False, dissipative_only=False),
    )
    return ClosedLoopSettings(control=p, estimator="truth", damper_mode="ideal")


def test_plant_of_each_damper_mode():
    assert set(names.PLANT_OF_DAMPER) == set(names.DAMPER_MODES)
    assert set(names.PLANT_OF_DAMPER.values()) <= set(names.PLANTS)


#: Options whose choices are names of the names module, by their destination.
NAMED_OPTIONS = {"law", "damper", "estimator", "scenario"}


def _choice_actions(parser, path=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for cmd, sub in action.choices.items():
                yield from _choice_actions(sub, (*path, cmd))
        elif action.choices is not None and action.dest in NAMED_OPTIONS:
            yield path, action


def test_every_cli_choice_list_of_a_named_kind_is_a_names_tuple():
    from baja_sim.cli.main import build_parser

    tuples = [v for k, v in vars(names).items() if k.isupper() and isinstance(v, tuple)]
    found = list(_choice_actions(build_parser()))
    assert {a.dest for _, a in found} >= NAMED_OPTIONS
    for path, action in found:
        assert any(action.choices is t for t in tuples), (path, action.dest, action.choices)
