"""Sign logic of every law over a table of velocity combinations (seed eq. 1-8, 60), and the
kernel against an independent reference on random inputs."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.control.laws import law_demand
from baja_control.control.params import LawParams
from baja_control.errors import ConfigError
from baja_control.names import FIXED_LAWS, LAW_CODES

VALUES = (-0.7, -0.2, 0.0, 0.3, 0.9)
TABLE = list(itertools.product(VALUES, VALUES, VALUES))  # (zs, zu, rel)
G = 1200.0
C_ON, C_OFF = 3000.0, 100.0


def _law(name, zs, zu, rel, gain=G, bias=1.0, c_on=C_ON, c_off=C_OFF):
    return law_demand(LAW_CODES[name], zs, zu, rel, gain, bias, c_on, c_off)


def _expected_sky(zs, rel, gain=G):
    # eq. 1: zs*zsu > 0 -> c zs ; eq. 3: otherwise 0
    return gain * zs if zs * rel > 0 else 0.0


def _expected_gnd(zu, rel, gain=G):
    # eq. 4: zu*zsu < 0 -> -c zu ; eq. 6: otherwise 0
    return -gain * zu if zu * rel < 0 else 0.0


def _reference(name, zs, zu, rel, gain, bias, c_on, c_off):
    """The laws as the seed writes them (eq. 1-8, Ch. 2.4.1.3), written independently."""
    if name == "passive":
        return 0.0
    if name == "skyhook":
        return _expected_sky(zs, rel, gain)
    if name == "groundhook":
        return _expected_gnd(zu, rel, gain)
    if name == "hybrid":
        return bias * _expected_sky(zs, rel, gain) + (1 - bias) * _expected_gnd(zu, rel, gain)
    if name == "skyhook_2state":
        return c_on * rel if zs * rel > 0 else c_off * rel
    return c_on * rel if zu * rel < 0 else c_off * rel


@pytest.mark.parametrize("zs,zu,rel", TABLE)
def test_skyhook_groundhook_hybrid_table(zs, zu, rel):
    assert _law("skyhook", zs, zu, rel) == pytest.approx(_expected_sky(zs, rel))
    assert _law("groundhook", zs, zu, rel) == pytest.approx(_expected_gnd(zu, rel))
    for a in (0.0, 0.3, 1.0):
        exp = a * _expected_sky(zs, rel) + (1 - a) * _expected_gnd(zu, rel)
        assert _law("hybrid", zs, zu, rel, bias=a) == pytest.approx(exp)


@pytest.mark.parametrize("name", FIXED_LAWS)
def test_every_law_is_dissipative_over_the_table(name):
    for zs, zu, rel in TABLE:
        # tension (+) only while extending (+): force and relative velocity never oppose
        assert _law(name, zs, zu, rel, bias=0.5) * rel >= 0.0


def test_hybrid_endpoints_equal_skyhook_and_groundhook():
    for zs, zu, rel in TABLE:
        assert _law("hybrid", zs, zu, rel, bias=1.0) == _law("skyhook", zs, zu, rel)
        assert _law("hybrid", zs, zu, rel, bias=0.0) == _law("groundhook", zs, zu, rel)


def test_two_state_switches_damping_on_the_skyhook_condition():
    zs = [0.5, 0.5, -0.5, -0.5]
    rel = [0.2, -0.2, 0.2, -0.2]
    f = [_law("skyhook_2state", a, 0.0, r) for a, r in zip(zs, rel)]
    np.testing.assert_allclose(f, [3000 * 0.2, 100 * -0.2, 100 * 0.2, 3000 * -0.2])
    f = [_law("groundhook_2state", 0.0, a, r) for a, r in zip(zs, rel)]  # zu = zs of the row above
    np.testing.assert_allclose(f, [100 * 0.2, 3000 * -0.2, 3000 * 0.2, 100 * -0.2])


def test_eq60_variant_uses_damper_velocity_not_vertical_relative_velocity():
    # Handling case of seed Fig. 5-17: zsu and x_mr disagree in sign.
    zs, zsu, xmr = 0.4, 0.1, -0.05
    assert _law("skyhook", zs, 0.0, zsu) == pytest.approx(480.0)  # eq. 1: would be active vs x_mr
    assert _law("skyhook", zs, 0.0, xmr) == 0.0  # eq. 60: not deliverable, zero


def test_passive_is_zero_and_bad_gains_are_rejected_by_the_parameters():
    assert all(_law("passive", zs, zu, rel) == 0.0 for zs, zu, rel in TABLE)
    with pytest.raises(ConfigError):
        LawParams(gain_nspm=-1.0)
    with pytest.raises(ConfigError):
        LawParams(law="hybrid", bias=1.5)


_v = st.floats(-5.0, 5.0, allow_nan=False)
_gain = st.floats(0.0, 1.0e4, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(FIXED_LAWS), _v, _v, _v, _gain, st.floats(0.0, 1.0), _gain, _gain)
def test_kernel_equals_the_seed_equations_on_random_inputs(name, zs, zu, rel, gain, bias, c_on, c_off):
    got = law_demand(LAW_CODES[name], zs, zu, rel, gain, bias, c_on, c_off)
    assert got == pytest.approx(_reference(name, zs, zu, rel, gain, bias, c_on, c_off), rel=1e-12, abs=1e-9)
