"""The simulated board's physical coil against the controller's coil estimate: the same
relations (R and T from the mean-square current, its first-order update) wherever the
estimate can be (m <= I_cont^2), on random ratings and states; beyond it the board's R goes
on rising on the same line while the estimate caps it at the hot resistance."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.damper_controller.kernel import coil_state, limit_currents
from baja_control.vehicle import MrDamperLimits
from baja_sim.hardware.sim_board import (
    coil_resistance_ohm,
    coil_step,
    coil_temperature_c,
    mean_square_for_temperature,
)

DT = 0.01  # the controller's period [s]


@st.composite
def ratings(draw: st.DrawFn) -> MrDamperLimits:
    cold = draw(st.floats(1.0, 20.0))
    cont = draw(st.floats(0.2, 2.0))
    ambient = draw(st.floats(0.0, 40.0))
    return MrDamperLimits(
        max_current_a=draw(st.floats(cont, 4.0)),
        continuous_current_a=cont,
        coil_resistance_cold_ohm=cold,
        coil_resistance_hot_ohm=cold + draw(st.floats(0.0, 10.0)),
        supply_voltage_v=draw(st.floats(6.0, 48.0)),
        ambient_temperature_c=ambient,
        hot_temperature_c=ambient + draw(st.floats(5.0, 100.0)),
        thermal_time_constant_s=draw(st.floats(0.5, 600.0)),
    )


def _estimate(m: float, rating: MrDamperLimits) -> tuple[float, float, float]:
    alpha = 1.0 - math.exp(-DT / rating.thermal_time_constant_s)
    return coil_state(
        m,
        alpha,
        rating.continuous_current_a**2,
        rating.coil_resistance_cold_ohm,
        rating.coil_resistance_hot_ohm,
        rating.supply_voltage_v,
        rating.ambient_temperature_c,
        rating.hot_temperature_c,
    )


@settings(max_examples=200, deadline=None)
@given(ratings(), st.floats(0.0, 1.0))
def test_board_resistance_and_temperature_equal_the_estimate_up_to_the_rating(rating, heat):
    m = heat * rating.continuous_current_a**2
    supply, _, temperature = _estimate(m, rating)
    r = float(coil_resistance_ohm(np.array([m]), rating)[0])
    assert math.isclose(rating.supply_voltage_v / r, supply, rel_tol=1e-12)
    assert math.isclose(float(coil_temperature_c(np.array([m]), rating)[0]), temperature, rel_tol=1e-12, abs_tol=1e-9)
    # the fault injection's inverse lands on the same state
    assert math.isclose(mean_square_for_temperature(temperature, rating), m, rel_tol=1e-9, abs_tol=1e-12)


@settings(max_examples=100, deadline=None)
@given(ratings(), st.floats(1.0, 4.0))
def test_beyond_the_rating_the_board_heats_on_while_the_estimate_caps_r(rating, heat):
    m = heat * rating.continuous_current_a**2
    supply, _, temperature = _estimate(m, rating)
    assert math.isclose(float(coil_temperature_c(np.array([m]), rating)[0]), temperature, rel_tol=1e-12)
    assert math.isclose(supply, rating.supply_voltage_v / rating.coil_resistance_hot_ohm, rel_tol=1e-12)
    r = float(coil_resistance_ohm(np.array([m]), rating)[0])
    lo, hi = rating.coil_resistance_cold_ohm, rating.coil_resistance_hot_ohm
    assert math.isclose(r, lo + (hi - lo) * heat, rel_tol=1e-12) and r >= hi


@settings(max_examples=100, deadline=None)
@given(ratings(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_one_period_of_the_boards_thermal_state_is_the_budgets_update(rating, heat, share):
    """The board held at a current for one controller period moves its mean square as the
    controller's I^2t state moves on the same commanded current."""
    cont2 = rating.continuous_current_a**2
    m = heat * cont2
    supply, thermal, _ = _estimate(m, rating)
    cur = share * min(rating.max_current_a, supply, thermal)  # a current no limit lowers
    mean_sq = np.full(4, m)
    out = [np.empty(4) for _ in range(4)]
    flags = [np.empty(4, dtype=np.bool_) for _ in range(3)]
    limit_currents(
        np.full(4, 1000.0),
        np.full(4, cur),
        np.zeros(4, dtype=np.bool_),
        0.0,
        0.0,
        rating.max_current_a,
        mean_sq,
        1.0 - math.exp(-DT / rating.thermal_time_constant_s),
        cont2,
        rating.coil_resistance_cold_ohm,
        rating.coil_resistance_hot_ohm,
        rating.supply_voltage_v,
        rating.ambient_temperature_c,
        rating.hot_temperature_c,
        np.full(4, np.nan),
        rating.supply_voltage_v,
        out[0],
        out[1],
        flags[0],
        flags[1],
        flags[2],
        out[2],
        out[3],
    )
    np.testing.assert_allclose(out[0], cur, rtol=1e-12)  # commanded as asked
    _, m_board = coil_step(np.full(4, cur), np.full(4, m), np.full(4, cur), DT, rating)
    np.testing.assert_allclose(m_board, mean_sq, rtol=1e-12, atol=1e-15)
