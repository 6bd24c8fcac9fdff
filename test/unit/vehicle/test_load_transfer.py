"""The closed-form steady-state lateral load transfer against steady corners of the 12-DOF model,
and the two contact-loss definitions in a corner: the inner units top out (the seed's measured
'contact loss', the damper plateau) long before an inner tyre leaves the road."""

import numpy as np
import pytest

from baja_sim.evaluation.summaries import contact_figures, rebound_stop_pct
from baja_sim.maneuvers import Scenario, constant
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle import simulate
from baja_sim.vehicle.load_transfer import describe, steady_load_transfer
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import GRAVITY_MPS2, VehicleParams


def _steady_corner(params, rack_m, hold_from_s=6.0):
    """Rack eased to ``rack_m`` over 1 s, held to 8 s at 25 km/h on a flat road; the hold's samples."""
    sc = Scenario(
        "steady_corner",
        8.0,
        constant(25.0 / 3.6),
        rack_m=lambda t: rack_m * np.clip(np.asarray(t) - 0.5, 0.0, 1.0),
        output_rate_hz=200.0,
    )
    tr = simulate(sc, params)
    return tr, tr.time_s > hold_from_s


@pytest.fixture(scope="module")
def base():
    return VehicleParams()


def test_closed_form_static_figures_follow_the_parameters(base):
    lt = steady_load_transfer(base)
    m = build_model(base)
    g = GRAVITY_MPS2
    # the loads at rest carry the whole car, and their sprung parts the sprung mass
    assert lt.static_load_n.sum() == pytest.approx(base.total_mass_kg * g, rel=1e-9)
    assert lt.sprung_load_n.sum() == pytest.approx(base.mass.sprung_mass_kg * g, rel=1e-6)
    # an isothermal gas spring (n = 1): wheel rate = sprung load^2 / (preload x gas column),
    # whatever the installation ratio
    sp = base.spring
    area = np.pi * (sp.piston_diameter_m / 2) ** 2
    for axle, (i, pa) in enumerate(((0, sp.precharge_front_pa), (2, sp.precharge_rear_pa))):
        assert sp.polytropic_exponent == 1.0
        col = sp.gas_column_front_m if i == 0 else sp.gas_column_rear_m
        assert lt.wheel_rate_npm[axle] == pytest.approx(lt.sprung_load_n[i] ** 2 / (pa * area * col), rel=1e-4)
        # preload at the wheel = installation ratio x gas preload at full extension
        assert lt.wheel_preload_n[i] == pytest.approx(m.P[K.P_RU + i] * pa * area, rel=1e-9)
    # the overturning moment at 1 g (sprung CoM, wheel centres, the CoM's shift in roll) over the track
    assert lt.total_transfer_n_per_g * 1.35 > base.mass.sprung_mass_kg * g * base.mass.cg_height_m
    assert "tops out" in describe(lt)


def test_closed_form_transfer_matches_a_steady_corner(base):
    lt = steady_load_transfer(base)
    tr, sel = _steady_corner(base, 0.0025)  # about 0.1 g: below every top-out threshold
    ay_g = float(np.mean(tr.accel_body_mps2[sel, 1])) / GRAVITY_MPS2
    assert 0.05 < ay_g < 0.8 * lt.top_out_g.min()
    fz = tr.tyre_vertical_force_n[sel].mean(axis=0)
    sim = np.array([fz[1] - fz[0], fz[3] - fz[2]]) / 2.0  # left turn: the right wheels are outer
    cf = ay_g * lt.transfer_n_per_g
    np.testing.assert_allclose(sim, cf, rtol=0.10)
    assert sim.sum() == pytest.approx(cf.sum(), rel=0.05)
    assert sim[1] / sim.sum() == pytest.approx(lt.rear_share, abs=0.04)
    roll = float(np.mean(tr.euler_rad[sel, 0]))
    assert roll == pytest.approx(ay_g * lt.roll_gradient_rad_per_g, rel=0.25)


def test_inner_units_top_out_long_before_an_inner_tyre_lifts(base):
    lt = steady_load_transfer(base)
    assert np.all(lt.top_out_g < 0.6) and np.all(lt.lift_off_g > 1.2)
    tr, sel = _steady_corner(base, 0.020)  # about 0.75 g
    ay_g = float(np.mean(tr.accel_body_mps2[sel, 1])) / GRAVITY_MPS2
    assert 0.65 < ay_g < 0.85
    topped = rebound_stop_pct(tr, build_model(base).static_travel_m, sel)
    assert topped[0] == 100.0 and topped[2] == 100.0  # inner (left) units on their rebound stops
    assert topped[1] == 0.0 and topped[3] == 0.0
    # ... while every tyre stays on the road with a load far from zero
    assert contact_figures(tr, sel)["separation_pct"] == [0.0] * 4
    assert np.min(tr.tyre_vertical_force_n[sel]) > 0.4 * lt.static_load_n[2]
