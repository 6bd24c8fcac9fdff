"""RoadProfile container, flat road, bumps, spec parsing and the numba lookups."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import ModelInputError
from baja_sim.road import LEFT, RIGHT, RoadProfile, bump_road, flat_road, road_from_spec
from baja_sim.road.bumps import bump_shape
from baja_sim.road.kernels import height_kernel, slope_kernel


def test_linear_interpolation_and_clamping():
    z = np.array([0.0, 1.0, 3.0, 2.0])
    r = RoadProfile(0.5, z, -z, "t", "test", s0_m=10.0)
    assert r.length_m == 1.5
    assert r.height(10.25, LEFT) == pytest.approx(0.5)
    assert r.height(10.75, RIGHT) == pytest.approx(-2.0)
    assert r.height(9.0, LEFT) == 0.0 and r.height(20.0, LEFT) == 2.0
    s = np.array([10.0, 10.6, 11.4])
    np.testing.assert_allclose(r.height(s, LEFT), np.interp(s, r.s_m, z))
    for si in (9.0, 10.0, 10.3, 11.1, 11.5, 12.0):
        assert height_kernel(r.stacked()[LEFT], r.s0_m, r.ds_m, si) == pytest.approx(r.height(si, LEFT))
    assert slope_kernel(z, 10.0, 0.5, 10.6) == pytest.approx(4.0)
    with pytest.raises(ValueError):
        r.z_left_m[0] = 5.0  # frozen data


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(ds_m=0.0), "ds_m"),
        (dict(z_right_m=np.zeros(3)), "equal lengths"),
        (dict(z_left_m=np.array([0.0, np.nan, 0.0, 0.0])), "NaN"),
        (dict(z_left_m=np.zeros(1), z_right_m=np.zeros(1)), ">= 2"),
    ],
)
def test_invalid_profiles(kwargs, match):
    base = dict(ds_m=0.1, z_left_m=np.zeros(4), z_right_m=np.zeros(4), name="x", provenance="p")
    base.update(kwargs)
    with pytest.raises(ModelInputError, match=match):
        RoadProfile(**base)
    with pytest.raises(ModelInputError, match="track"):
        RoadProfile(0.1, np.zeros(4), np.zeros(4), "x", "p").height(0.0, 2)


def test_flat_road():
    r = flat_road(50.0, 0.02)
    assert r.length_m == pytest.approx(50.0) and not r.z_left_m.any() and not r.z_right_m.any()


@pytest.mark.parametrize("shape", ["haversine", "trapezoid", "triangle", "rectangle"])
def test_bump_geometry(shape):
    r = bump_road(height_m=0.08, length_m=0.4, shape=shape, positions_m=(5.0, 12.0), road_length_m=20.0, ds_m=0.001)
    s = r.s_m
    for p in (5.0, 12.0):
        assert r.height(p + 0.2, LEFT) == pytest.approx(0.08)  # top at mid-length
        assert r.height(p - 0.01, LEFT) == 0.0 and r.height(p + 0.41, LEFT) == 0.0
    area = np.trapezoid(r.z_left_m, s) / 2  # per bump
    expected = {"haversine": 0.5, "trapezoid": 0.75, "triangle": 0.5, "rectangle": 1.0}[shape] * 0.08 * 0.4
    assert area == pytest.approx(expected, rel=0.01)
    np.testing.assert_array_equal(r.z_left_m, r.z_right_m)  # two parallel bumps (seed Ch. 4.4.2)
    assert r.track_width_m == 1.35


def test_bump_on_one_track_and_errors():
    r = bump_road(tracks="left")
    assert r.z_left_m.max() == pytest.approx(0.075) and not r.z_right_m.any()
    with pytest.raises(ModelInputError, match="does not fit"):
        bump_road(positions_m=(29.8,), road_length_m=30.0)
    with pytest.raises(ModelInputError, match="shape"):
        bump_shape(np.array([0.5]), "sinc")
    with pytest.raises(ModelInputError, match="tracks"):
        bump_road(tracks="middle")


def test_road_from_spec():
    assert road_from_spec("flat", 30.0).name == "flat"
    r = road_from_spec("iso8608:d", 30.0, seed=2)
    assert r.name == "iso8608:D" and r.length_m >= 30.0
    assert road_from_spec("bump", 30.0).z_left_m.max() > 0
    assert road_from_spec("belgian_block", 25.0).length_m == pytest.approx(25.0)
    with pytest.raises(ModelInputError, match="road spec"):
        road_from_spec("cobbles", 10.0)
    with pytest.raises(ModelInputError, match="class"):
        road_from_spec("iso8608:Z", 10.0)
