"""Damper controller: zero demand, inverse, clamps, I^2t budget, coil supply limit, watchdog."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.damper_controller import (
    CoilBudget,
    DamperController,
    DamperControllerParams,
    DamperDemand,
    WatchdogParams,
)
from baja_control.errors import ConfigError, DataError
from baja_control.vehicle import MrDamperLimits

DT = 0.01


def _demand(t, f, v=0.5, a=0.0, stamp=None):
    return DamperDemand(
        time_s=t,
        stamp_s=t if stamp is None else stamp,
        force_n=np.broadcast_to(f, (4,)).astype(float),
        velocity_mps=np.full(4, v),
        selector=np.full(4, a),
    )


def test_zero_demand_gives_zero_current(linear_damper):
    ctl = DamperController(DamperControllerParams(), linear_damper)
    cmd = ctl.step(_demand(0.0, 0.0, v=0.8))
    assert np.all(cmd.current_a == 0.0) and not cmd.saturated.any() and not cmd.fail_safe.any()
    # the 0 A force is what the damper then delivers
    np.testing.assert_allclose(cmd.expected_force_n, linear_damper.c0 * 0.8)


def test_inverse_delivers_the_demand_within_range(linear_damper):
    ctl = DamperController(DamperControllerParams(), linear_damper)
    f = np.array([500.0, 1000.0, 1500.0, 2000.0])
    cmd = ctl.step(DamperDemand(0.0, 0.0, f, np.full(4, 0.5), np.zeros(4)))
    np.testing.assert_allclose(cmd.current_a, (f - 800 * 0.5) / (2500 * 0.5))
    np.testing.assert_allclose(cmd.expected_force_n, f)
    assert not cmd.saturated.any()


def test_clamps_report_saturation(linear_damper):
    ctl = DamperController(DamperControllerParams(), linear_damper)
    # too large (needs > 2 A), below the 0 A force, wrong direction (active), fine
    f = np.array([5000.0, 100.0, -300.0, 1000.0])
    cmd = ctl.step(DamperDemand(0.0, 0.0, f, np.full(4, 0.5), np.zeros(4)))
    np.testing.assert_allclose(cmd.current_a[:3], [2.0, 0.0, 0.0])
    assert list(cmd.saturated) == [True, True, True, False]
    assert ctl.saturation_pct[0] == pytest.approx(100.0) and ctl.saturation_pct[3] == 0.0


def test_i2t_budget_allows_2a_briefly_then_holds_rms_at_1a(linear_damper):
    coil = MrDamperLimits(thermal_time_constant_s=5.0, supply_voltage_v=24.0)  # isolate the thermal limit
    ctl = DamperController(DamperControllerParams(), linear_damper, rating=coil)
    big = 5000.0  # asks for the 2 A clamp continuously
    n = int(60.0 / DT)
    cur = np.empty(n)
    allowed = np.empty(n)
    limited = np.empty(n, dtype=bool)
    for k in range(n):
        cmd = ctl.step(_demand(k * DT, big))
        cur[k], limited[k], allowed[k] = cmd.current_a[0], cmd.thermal_limited[0], cmd.current_limit_a[0]
    burst = np.argmax(cur < 2.0 - 1e-9) * DT
    # the reported limit is what was allowed: I_max while the burst lasts, then the budget's,
    # which the commanded current (asking for more) then equals
    assert np.all(allowed[: int(burst / DT) - 1] == pytest.approx(2.0))
    np.testing.assert_allclose(allowed[int(burst / DT) + 1 :], cur[int(burst / DT) + 1 :], rtol=1e-12)
    # 2 A allowed at first, for tau ln(4/3) (budget of the exponential mean square)
    assert cur[0] == pytest.approx(2.0)
    assert burst == pytest.approx(5.0 * math.log(4.0 / 3.0), abs=0.05)
    assert limited[int(burst / DT) + 1] and not limited[0]
    # afterwards held: exponentially weighted mean square never above 1 A^2
    alpha = 1 - math.exp(-DT / 5.0)
    m = 0.0
    for i in cur:
        m += alpha * (i * i - m)
        assert m <= 1.0 + 1e-9
    # and the plain RMS over the last 30 s (steady state) is <= 1 A, and close to it
    tail = cur[-int(30 / DT) :]
    assert math.sqrt(np.mean(tail**2)) <= 1.0 + 1e-9
    assert math.sqrt(np.mean(tail**2)) > 0.99
    # the coil is at its maximum operating temperature then
    assert cmd.coil_temperature_c[0] == pytest.approx(71.0, abs=0.5)


def test_hot_coil_supply_limits_reachable_current(linear_damper):
    ctl = DamperController(
        DamperControllerParams(), linear_damper, rating=MrDamperLimits(thermal_time_constant_s=1000.0)
    )
    ctl.budget.reset(mean_square_a2=0.999)  # almost hot: 12 V / ~7 ohm
    # tau = 1000 s: the thermal budget still allows sqrt(m + (1 - m)/alpha) ~ 10 A, so only the supply binds
    assert np.all(ctl.budget.thermal_limit_a() > 5.0)
    cmd = ctl.step(_demand(0.0, 5000.0))
    r = 5.0 + 2.0 * 0.999
    np.testing.assert_allclose(cmd.current_a, 12.0 / r)
    np.testing.assert_allclose(cmd.current_limit_a, 12.0 / r)  # V / R(T) is the limit in force
    assert cmd.supply_limited.all() and not cmd.thermal_limited.any()
    cold = DamperController(DamperControllerParams(), linear_damper).step(_demand(0.0, 5000.0))
    assert not cold.supply_limited.any()  # 12 V / 5 ohm = 2.4 A > 2 A
    np.testing.assert_allclose(cold.current_limit_a, 2.0)  # so I_max is


@pytest.mark.parametrize("mode,expected", [("soft", 0.0), ("handling", 0.8)])
def test_nan_input_gives_fail_safe_and_an_event(linear_damper, mode, expected):
    p = DamperControllerParams(watchdog=WatchdogParams(fail_safe_mode=mode, handling_current_a=0.8))
    ctl = DamperController(p, linear_damper)
    f = np.array([1000.0, np.nan, 1000.0, 1000.0])
    cmd = ctl.step(DamperDemand(0.0, 0.0, f, np.full(4, 0.5), np.zeros(4)))
    assert list(cmd.fail_safe) == [False, True, False, False]
    assert cmd.current_a[1] == pytest.approx(expected)
    assert cmd.current_a[0] == pytest.approx((1000 - 400) / 1250)
    assert len(cmd.events) == 1 and cmd.events[0].kind == "non_finite" and cmd.events[0].corners == (1,)
    # persisting fault: no new event, the counter grows
    cmd2 = ctl.step(DamperDemand(0.01, 0.01, f, np.full(4, 0.5), np.zeros(4)))
    assert cmd2.events == () and ctl.watchdog.counters.periods["non_finite"] == 2
    # recovery and a new onset produce a second event
    ctl.step(_demand(0.02, 1000.0))
    cmd4 = ctl.step(DamperDemand(0.03, 0.03, f, np.full(4, np.nan), np.zeros(4)))
    assert len(cmd4.events) == 1 and ctl.watchdog.counters.events == 2


def test_stale_and_out_of_range_input(linear_damper):
    p = DamperControllerParams(watchdog=WatchdogParams(fail_safe_mode="handling", handling_current_a=0.5))
    ctl = DamperController(p, linear_damper)
    fresh = ctl.step(_demand(1.00, 1000.0, stamp=0.99))
    assert not fresh.fail_safe.any()
    stale = ctl.step(_demand(1.10, 1000.0, stamp=0.99))
    assert stale.fail_safe.all() and np.allclose(stale.current_a, 0.5)
    assert [e.kind for e in stale.events] == ["stale"] and stale.events[0].corners == (0, 1, 2, 3)
    limit = p.watchdog.max_abs_force_n
    oor = ctl.step(DamperDemand(1.2, 1.2, np.array([1.01 * limit, 0, 0, 0]), np.zeros(4), np.zeros(4)))
    assert list(oor.fail_safe) == [True, False, False, False]
    assert any(e.kind == "out_of_range" for e in oor.events)


def test_a_demand_beyond_the_dampers_capacity_saturates_instead_of_failing_safe(linear_damper):
    """Small MR installation ratios make large axial demands legitimate (1.4 kN vertical at a
    0.17 ratio is 8.2 kN): the current saturates at I_max, it does not drop to the fail-safe."""
    ctl = DamperController(DamperControllerParams(), linear_damper)
    cmd = ctl.step(_demand(0.0, 8200.0, v=0.3))
    assert not cmd.fail_safe.any() and not cmd.events
    assert np.allclose(cmd.current_a, ctl.rating.max_current_a) and cmd.saturated.all()


def test_bad_shapes_and_params_rejected(linear_damper):
    ctl = DamperController(DamperControllerParams(), linear_damper)
    with pytest.raises(DataError):
        ctl.step(DamperDemand(0.0, 0.0, np.zeros(3), np.zeros(4), np.zeros(4)))
    with pytest.raises(ConfigError):
        MrDamperLimits(continuous_current_a=3.0)
    with pytest.raises(ConfigError):
        DamperController(
            DamperControllerParams(watchdog=WatchdogParams(handling_current_a=1.9)),
            linear_damper,
            rating=MrDamperLimits(max_current_a=1.5),
        )


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 4.0), st.floats(0.1, 100.0))
def test_coil_budget_limits_follow_the_thermal_model(m, tau):
    """Supply limit V / R(T), thermal limit and temperature of the budget (the kernel's
    coil_state) against the model written out (thermal.py's docstring)."""
    rating = MrDamperLimits(thermal_time_constant_s=tau)
    budget = CoilBudget(rating, DT)
    budget.reset(mean_square_a2=m)
    alpha = 1.0 - math.exp(-DT / tau)
    heat = m / rating.continuous_current_a**2
    r = rating.coil_resistance_cold_ohm + (rating.coil_resistance_hot_ohm - rating.coil_resistance_cold_ohm) * min(
        heat, 1.0
    )
    np.testing.assert_allclose(budget.supply_limit_a(), rating.supply_voltage_v / r, rtol=1e-12)
    np.testing.assert_allclose(
        budget.thermal_limit_a(), math.sqrt(max(m + (rating.continuous_current_a**2 - m) / alpha, 0.0)), rtol=1e-12
    )
    t = rating.ambient_temperature_c + (rating.hot_temperature_c - rating.ambient_temperature_c) * heat
    np.testing.assert_allclose(budget.temperature_c, t, rtol=1e-12)


def test_measured_coil_resistance_limits_its_corner_to_v_over_r(linear_damper):
    """A coil measured at 7.5 ohm on 12 V carries at most 12 / 7.5 = 1.6 A; the corners not
    measured (NaN) keep the model's limit (cold: I_max = 2 A, as 12 V / 5 ohm = 2.4 A > 2 A)."""
    ctl = DamperController(DamperControllerParams(), linear_damper)
    r = np.array([np.nan, 7.5, np.nan, np.nan])
    cmd = ctl.step(_demand(0.0, 5000.0), r, 12.0)  # asks for the 2 A clamp everywhere
    np.testing.assert_allclose(cmd.current_limit_a, [2.0, 1.6, 2.0, 2.0], rtol=1e-12)
    np.testing.assert_allclose(cmd.current_a, [2.0, 1.6, 2.0, 2.0], rtol=1e-12)
    assert list(cmd.supply_limited) == [False, True, False, False] and not cmd.thermal_limited.any()
    np.testing.assert_allclose(cmd.requested_current_a, 2.0)  # the inverse's, before the limits
    # the force the damper delivers at the lowered current
    np.testing.assert_allclose(cmd.expected_force_n, (800.0 + 2500.0 * cmd.current_a) * 0.5, rtol=1e-12)
    # the I^2t state advanced on the limited current: m = alpha I^2 from cold
    alpha = 1.0 - math.exp(-DT / ctl.rating.thermal_time_constant_s)
    np.testing.assert_allclose(ctl.budget.mean_square_a2, alpha * np.array([4.0, 2.56, 4.0, 4.0]), rtol=1e-12)


def test_measured_supply_voltage_and_a_cooler_measurement(linear_damper):
    """The measured supply is the V of V / R (0: the rated 12 V); a measured R below the
    model's R(T) does not raise the model's limit (the least of the two holds)."""
    ctl = DamperController(DamperControllerParams(), linear_damper)
    cmd = ctl.step(_demand(0.0, 5000.0), np.array([7.5, 7.5, np.nan, 6.0]), 9.0)
    np.testing.assert_allclose(cmd.current_limit_a, [1.2, 1.2, 2.0, 1.5], rtol=1e-12)
    rated = DamperController(DamperControllerParams(), linear_damper).step(_demand(0.0, 5000.0), np.full(4, 7.5), 0.0)
    np.testing.assert_allclose(rated.current_limit_a, 1.6, rtol=1e-12)
    hot = DamperController(
        DamperControllerParams(), linear_damper, rating=MrDamperLimits(thermal_time_constant_s=1000.0)
    )
    hot.budget.reset(mean_square_a2=0.999)  # model: 12 V / (5 + 2 * 0.999) ohm
    cmd = hot.step(_demand(0.0, 5000.0), np.array([5.0, np.nan, 5.0, np.nan]), 12.0)
    np.testing.assert_allclose(cmd.current_limit_a, 12.0 / (5.0 + 2.0 * 0.999), rtol=1e-12)
    assert cmd.supply_limited.all()


def test_no_measurement_is_the_model_limit(linear_damper):
    """All NaN (or None) gives the same command as the model alone, the same I^2t state."""
    a = DamperController(DamperControllerParams(), linear_damper)
    b = DamperController(DamperControllerParams(), linear_damper)
    for k in range(50):
        ca = a.step(_demand(k * DT, 5000.0))
        cb = b.step(_demand(k * DT, 5000.0), np.full(4, np.nan), 12.0)
        np.testing.assert_array_equal(ca.current_a, cb.current_a)
        np.testing.assert_array_equal(ca.current_limit_a, cb.current_limit_a)
    np.testing.assert_array_equal(a.budget.mean_square_a2, b.budget.mean_square_a2)
    with pytest.raises(DataError, match="coil_resistance_ohm"):
        a.step(_demand(1.0, 5000.0), np.full(3, 7.5), 12.0)
