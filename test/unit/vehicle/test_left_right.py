"""Left and right from the road to the figures: a bump on the left track (road row 0,
REP-103 +y) must reach the left wheels (FL, RL = corners 0, 2, hard points at +y) first
and the ride summary's per-wheel figures in the same order."""

import numpy as np
import pytest

from baja_sim.evaluation import ride_summary
from baja_sim.maneuvers import Scenario, constant
from baja_sim.road import bump_road
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle import simulate
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams


@pytest.mark.parametrize("side", ["left", "right"])
def test_a_one_sided_bump_reaches_the_wheels_of_its_side(side):
    params = VehicleParams()
    v = 15.0 / 3.6
    road = bump_road(positions_m=(4.0,), road_length_m=20.0, tracks=side)
    tr = simulate(Scenario("one_sided_bump", 3.0, constant(v), road=road, output_rate_hz=500.0), params)
    P = build_model(params).P
    hit, spared = ((0, 2), (1, 3)) if side == "left" else ((1, 3), (0, 2))
    for i in hit:  # the bump side's hard points are on that side of base_link
        assert np.sign(P[K.P_HY + i]) == (1.0 if side == "left" else -1.0)
    z = tr.road_height_m
    assert z[:, list(hit)].max() > 0.05 and np.abs(z[:, list(spared)]).max() == 0.0
    s = ride_summary(tr, skip_s=0.2)
    for a, b in zip(hit, spared):  # same axle: the bumped wheel moves far more than its partner
        assert s["wheel_rms"][a] > 2.0 * s["wheel_rms"][b]
        assert s["suspension_travel_max_m"][a] > 2.0 * s["suspension_travel_max_m"][b]
    # the body rolls away from the bump: the left side up is positive roll (REP-103)
    roll_peak = tr.euler_rad[np.argmax(np.abs(tr.euler_rad[:, 0])), 0]
    assert np.sign(roll_peak) == (1.0 if side == "left" else -1.0)
