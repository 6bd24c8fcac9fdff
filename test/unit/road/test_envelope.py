"""Rigid-disc tyre envelope against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_control.errors import ModelInputError
from baja_sim.road import RoadProfile, bump_road, envelope, flat_road
from baja_sim.road.envelope import envelope_track

R = 0.267
DS = 0.001


def test_step_up_closed_form():
    h, s_e = 0.05, 2.0
    n = 4001
    s = DS * np.arange(n)
    z = np.where(s >= s_e - 1e-12, h, 0.0)
    ze = envelope_track(z, DS, R)
    d = s_e - s
    expected = np.where(d <= 0, h, np.where(d < R, np.maximum(0.0, h + np.sqrt(np.maximum(R**2 - d**2, 0)) - R), 0.0))
    np.testing.assert_allclose(ze, expected, atol=1e-12)
    # contact starts ahead of the edge: 1 mm up at sqrt(R^2 - (R - h + 1 mm)^2) before it
    first = s[np.argmax(ze > 1e-3)]
    assert s_e - first == pytest.approx(math.sqrt(R**2 - (R - h + 1e-3) ** 2), abs=DS)


def test_narrow_pit_is_bridged():
    w, depth = 0.2, 0.1  # narrower than the footprint chord of 2R
    n = 3001
    s = DS * np.arange(n)
    a = 1.4
    z = np.where((s > a + 1e-9) & (s < a + w - 1e-9), -depth, 0.0)
    ze = envelope_track(z, DS, R)
    centre = int(round((a + w / 2) / DS))
    assert ze[centre] == pytest.approx(math.sqrt(R**2 - (w / 2) ** 2) - R, abs=1e-12)
    assert ze.min() > -depth / 2


def test_constant_slope_offset_closed_form():
    # a disc on a plane of slope t rides R (sqrt(1 + t^2) - 1) above the point follower
    t = 0.2
    s = DS * np.arange(3001)
    z = t * s
    ze = envelope_track(z, DS, R)
    interior = slice(400, -400)
    np.testing.assert_allclose(ze[interior] - z[interior], R * (math.sqrt(1 + t * t) - 1), atol=2e-6)


def test_gentle_profile_unchanged_at_crests_and_flat_unchanged():
    s = DS * np.arange(10001)
    z = 0.01 * np.sin(2 * np.pi * s / 5.0)  # curvature 0.016 1/m << 1/R
    ze = envelope_track(z, DS, R)
    crest = int(round(1.25 / DS))
    assert ze[crest] == pytest.approx(z[crest], abs=1e-12)
    assert np.all(ze >= z - 1e-15)  # a disc never sinks below the surface point under it
    f = flat_road(10.0)
    np.testing.assert_array_equal(envelope(f, R).z_left_m, f.z_left_m)


def test_envelope_of_bump_is_wider_and_not_higher():
    b = bump_road(height_m=0.05, length_m=0.3, shape="rectangle", positions_m=(5.0,), road_length_m=10.0, ds_m=DS)
    e = envelope(b, R)
    assert e.z_left_m.max() == pytest.approx(0.05)
    assert np.count_nonzero(e.z_left_m > 1e-4) > np.count_nonzero(b.z_left_m > 1e-4)
    assert "envelope" in e.provenance and isinstance(e, RoadProfile)
    with pytest.raises(ModelInputError, match="radius"):
        envelope(b, 0.0)
