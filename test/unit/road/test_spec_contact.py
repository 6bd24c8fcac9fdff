"""Road spec options (extension, contact) and the simulator applying the profile's contact model."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from baja_control.errors import ModelInputError
from baja_sim.road import DEFAULT_CONTACT, DEFAULT_CRG_PATH, bump_road, envelope, road_from_spec
from baja_sim.road.contact import effective_profile
from baja_sim.road.crg import DEFAULT_EXTENSION
from baja_sim.road.spec import parse_road_spec
from baja_sim.road.tandem_cam import TandemCamParams, static_contact_length, tandem_cam


def test_parse_options():
    assert parse_road_spec("belgian_block") == parse_road_spec("belgian_block:" + DEFAULT_EXTENSION)
    rs = parse_road_spec("Belgian_Block:mirror,rigid_disc")
    assert (rs.name, rs.extension, rs.contact) == ("belgian_block", "mirror", "rigid_disc")
    rs = parse_road_spec("iso8608:d,tandem_cam")
    assert (rs.name, rs.road_class, rs.contact) == ("iso8608", "D", "tandem_cam")
    assert parse_road_spec("bump").contact == DEFAULT_CONTACT
    for bad, what in (
        ("flat:psd", "option 'psd'"),
        ("belgian_block:tile", "option 'tile'"),
        ("iso8608", "class"),
        ("belgian_block:psd,,", "empty option"),
        ("cobbles", "road spec"),
    ):
        with pytest.raises(ModelInputError, match=what):
            parse_road_spec(bad)


def test_defaults_are_the_enveloping_tyre_and_the_stones_continuation():
    assert DEFAULT_CONTACT == "tandem_cam" and DEFAULT_EXTENSION == "stones"


@pytest.mark.skipif(not DEFAULT_CRG_PATH.exists(), reason="measured road not available")
def test_spec_builds_the_chosen_road():
    psd = road_from_spec("belgian_block:psd,rigid_disc", 30.0, seed=3)
    mirror = road_from_spec("belgian_block:mirror", 30.0)
    assert psd.contact == "rigid_disc" and mirror.contact == DEFAULT_CONTACT
    n = 1001
    np.testing.assert_array_equal(psd.z_left_m[:n], mirror.z_left_m[:n])  # the measured patch
    m = 200  # past the 1 m fade-in: the second 10 m are the first, backwards
    np.testing.assert_array_equal(mirror.z_left_m[n - 1 : 2 * n - 1 - m], mirror.z_left_m[m:n][::-1])
    assert not np.allclose(psd.z_left_m[n:], mirror.z_left_m[n:])
    again = road_from_spec("belgian_block:psd", 30.0, seed=3)
    np.testing.assert_array_equal(again.z_right_m, psd.z_right_m)
    assert "seed 3" in psd.provenance
    assert road_from_spec("iso8608:C,rigid_disc", 20.0).contact == "rigid_disc"


def test_effective_profile_dispatch():
    b = bump_road(positions_m=(3.0,), road_length_m=8.0)
    rigid = effective_profile(replace(b, contact="rigid_disc"), 0.267, 80e3, 735.0)
    np.testing.assert_array_equal(rigid.z_left_m, envelope(b, 0.267).z_left_m)
    cam = effective_profile(b, 0.267, 80e3, 735.0, contact="tandem_cam")
    p = TandemCamParams(unloaded_radius_m=0.267, contact_length_m=static_contact_length(0.267, 80e3, 735.0))
    np.testing.assert_array_equal(cam.z_left_m, tandem_cam(b, p).z_left_m)
    with pytest.raises(ModelInputError, match="contact"):
        effective_profile(b, 0.267, 80e3, 735.0, contact="soft")


def test_simulator_samples_the_profiles_contact_model():
    from baja_sim.maneuvers import Scenario, constant
    from baja_sim.vehicle import simulate

    b = bump_road(positions_m=(3.0,), road_length_m=12.0)  # 75 mm haversine, 0.5 m long
    peaks = {}
    for contact in ("rigid_disc", "tandem_cam"):
        tr = simulate(Scenario("bump", 1.5, constant(4.0), road=replace(b, contact=contact), output_rate_hz=1000.0))
        peaks[contact] = tr.road_height_m.max(axis=0)
    # the rigid disc reaches the crest; the tandem cams (0.11 m apart) straddle it and stay below
    np.testing.assert_allclose(peaks["rigid_disc"], 0.075, atol=1e-4)
    cam_peak = tandem_cam(b, TandemCamParams(contact_length_m=static_contact_length(0.267, 80e3, 735.0))).z_left_m.max()
    assert cam_peak < 0.072
    np.testing.assert_allclose(peaks["tandem_cam"], cam_peak, atol=2e-3)


def test_canonical_spec_spells_out_the_defaults():
    from baja_sim.road.spec import canonical_road_spec

    assert canonical_road_spec("belgian_block") == f"belgian_block:{DEFAULT_EXTENSION},{DEFAULT_CONTACT}"
    assert canonical_road_spec("Belgian:mirror,rigid_disc") == "belgian_block:mirror,rigid_disc"
    assert canonical_road_spec("iso8608:c") == f"iso8608:C,{DEFAULT_CONTACT}"
    assert canonical_road_spec("flat") == f"flat:{DEFAULT_CONTACT}"
    for spec in ("belgian_block:mirror,rigid_disc", "iso8608:E,tandem_cam", "bump:rigid_disc"):
        assert parse_road_spec(canonical_road_spec(spec)) == parse_road_spec(spec)
