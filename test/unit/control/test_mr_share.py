"""Eq. 59 MR share on the damper axis."""

import pytest

from baja_control.control.mr_share import mr_share_axial


@pytest.mark.parametrize(
    "demand,passive,share",
    [
        (500.0, 200.0, 300.0),
        (500.0, 700.0, 0.0),
        (-500.0, -200.0, -300.0),
        (-500.0, -700.0, 0.0),
        (0.0, 100.0, 0.0),
        (300.0, -100.0, 400.0),
    ],
)
def test_share_is_demand_minus_passive_floored_in_demand_direction(demand, passive, share):
    assert mr_share_axial(demand, passive, 1.0, 0.0, False) == pytest.approx(share)


def test_share_is_converted_to_the_damper_axis():
    # demand 500 N vertical, passive 200 N vertical -> 300 N vertical -> 600 N axial at k = 0.5
    assert mr_share_axial(500.0, 200.0, 0.5, 0.1, True) == pytest.approx(600.0)


def test_active_share_is_removed_only_when_dissipative_only():
    assert mr_share_axial(500.0, 0.0, 0.5, -0.1, True) == 0.0  # tension while compressing: active
    assert mr_share_axial(500.0, 0.0, 0.5, -0.1, False) == pytest.approx(1000.0)
    assert mr_share_axial(500.0, 0.0, 0.5, 0.1, True) == pytest.approx(1000.0)
