"""Tandem-cam (Schmeitz-type) effective road against closed forms."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from baja_control.errors import ConfigError, ModelInputError
from baja_sim.road import RoadProfile, flat_road
from baja_sim.road.envelope import envelope_track
from baja_sim.road.tandem_cam import (
    TandemCamParams,
    cam_height_track,
    cam_lowering,
    static_contact_length,
    tandem_cam,
    tandem_cam_params,
    tandem_cam_track,
)

DS = 0.001
R = 0.267


def _params(spacing_m=0.12, **kw):
    return TandemCamParams(unloaded_radius_m=R, ellips_shift=1.0, contact_length_m=spacing_m, **kw)


def test_circle_cam_without_spacing_is_the_rigid_disc():
    rng = np.random.default_rng(4)
    z = np.cumsum(rng.normal(0.0, 1e-3, 3000))
    p = TandemCamParams(unloaded_radius_m=R, ellips_length=1.0, ellips_height=1.0, ellips_order=2.0, ellips_shift=0.0)
    w, _ = tandem_cam_track(z, 0.01, p)
    np.testing.assert_allclose(w, envelope_track(z, 0.01, R), atol=1e-12)


def test_cam_shape():
    a, b = 0.3, 0.2
    u = np.array([0.0, 0.1, 0.3])
    # (|u|/a)^c + (|y|/b)^c = 1 on the boundary, y measured from the centre; c(u) = b - |y|
    for order in (1.8, 2.0, 3.0):
        c = cam_lowering(u, a, b, order)
        y = b - c
        np.testing.assert_allclose((u / a) ** order + (y / b) ** order, 1.0, atol=1e-12)
    assert cam_lowering(0.0, a, b, 2.0) == 0.0 and cam_lowering(a, a, b, 2.0) == pytest.approx(b)


def _step_closed_form(s, s_edge, height, p):
    """One cam: on the step it is H, ahead of the edge it rests on the edge: H - c(distance)."""
    d = s_edge - s
    c = cam_lowering(np.minimum(np.abs(d), p.semi_length_m), p.semi_length_m, p.semi_height_m, p.ellips_order)
    return np.where(d <= 0, height, np.where(d <= p.semi_length_m, np.maximum(0.0, height - c), 0.0))


def test_step_closed_form():
    p = _params(0.12)
    height, s_edge = 0.05, 1.5
    s = DS * np.arange(3001)
    z = np.where(s >= s_edge - 1e-12, height, 0.0)
    h = cam_height_track(z, DS, p.semi_length_m, p.semi_height_m, p.ellips_order)
    np.testing.assert_allclose(h, _step_closed_form(s, s_edge, height, p), atol=1e-12)
    w, beta = tandem_cam_track(z, DS, p)
    half = 0.5 * p.cam_spacing_m  # 60 mm = 60 samples: the shifted cams lie on the grid
    rear, front = _step_closed_form(s - half, s_edge, height, p), _step_closed_form(s + half, s_edge, height, p)
    inner = (s > half + DS) & (s < s[-1] - half - DS)
    np.testing.assert_allclose(w[inner], 0.5 * (rear + front)[inner], atol=1e-12)
    np.testing.assert_allclose(beta[inner], ((front - rear) / p.cam_spacing_m)[inner], atol=1e-9)
    # the effective step is spread over the spacing: half height where the wheel centre is at the edge
    assert w[int(round(s_edge / DS))] == pytest.approx(
        0.5 * (height + _step_closed_form(np.array([s_edge - half]), s_edge, height, p)[0]), abs=1e-12
    )
    # and it is smoother than the rigid disc's: the steepest effective slope is lower
    assert np.abs(np.diff(w)).max() < np.abs(np.diff(envelope_track(z, DS, R))).max()


def test_short_cleat_gives_the_double_hump():
    # a 20 mm x 10 mm cleat, shorter than the 150 mm cam spacing: each cam climbs it in turn,
    # so the effective height has two humps of H/2 with a dip to 0 between (a known tandem-cam trait)
    p = _params(0.15)
    height, c0, c1 = 0.01, 1.0, 1.02
    s = DS * np.arange(2001)
    z = np.where((s >= c0 - 1e-12) & (s <= c1 + 1e-12), height, 0.0)
    h = cam_height_track(z, DS, p.semi_length_m, p.semi_height_m, p.ellips_order)
    dist = np.where(s < c0, c0 - s, np.where(s > c1, s - c1, 0.0))
    lower = cam_lowering(np.minimum(dist, p.semi_length_m), p.semi_length_m, p.semi_height_m, p.ellips_order)
    expected_h = np.where(dist <= p.semi_length_m, np.maximum(0.0, height - lower), 0.0)
    np.testing.assert_allclose(h, expected_h, atol=1e-12)
    w, _ = tandem_cam_track(z, DS, p)
    assert w.max() == pytest.approx(height / 2, abs=1e-12)
    mid = int(round(0.5 * (c0 + c1) / DS))
    assert w[mid] < 0.25 * height  # between the humps
    assert h.max() == pytest.approx(height)


@pytest.mark.parametrize("wavelength_m", [5.0, 1.0, 0.48, 0.24])
def test_sine_is_scaled_by_cos_pi_spacing_over_wavelength(wavelength_m):
    # on a smooth road each cam follows the surface, so the tandem average of a sine is the sine
    # times cos(pi l_s / lambda): 5 m passes unchanged, 0.24 m (2 l_s) cancels
    p = _params(0.12)
    amp = 0.002
    s = DS * np.arange(int(round(12 * wavelength_m / DS)) + 1)
    z = amp * np.sin(2 * np.pi * s / wavelength_m)
    w, beta = tandem_cam_track(z, DS, p)
    inner = (s > 2 * wavelength_m) & (s < s[-1] - 2 * wavelength_m)
    basis = np.exp(-2j * np.pi * s[inner] / wavelength_m)
    gain = 2 * np.mean(w[inner] * basis) / (2 * np.mean(z[inner] * basis))
    expected = math.cos(math.pi * p.cam_spacing_m / wavelength_m)
    # a cam on a slope m rides O(m^(c/(c-1))) above it; here m <= 2 pi amp / lambda = 0.05,
    # which leaves the fundamental within 1e-3 (measured 1e-4 at 0.48 m)
    assert abs(gain - expected) < 1e-3
    if wavelength_m == 5.0:
        assert abs(gain - 1.0) < 0.003
    # effective slope: (h_f - h_r) / l_s = slope x sin(pi l_s / lambda) / (pi l_s / lambda)
    x = math.pi * p.cam_spacing_m / wavelength_m
    slope_gain = 2 * np.mean(beta[inner] * basis) / (2 * np.mean(np.gradient(z, DS)[inner] * basis))
    assert abs(slope_gain - math.sin(x) / x) < 5e-3


def test_flat_road_unchanged_and_profile_wrapper():
    f = flat_road(10.0, 0.01)
    e = tandem_cam(f, _params())
    np.testing.assert_array_equal(e.z_left_m, f.z_left_m)
    assert "tandem-cam" in e.provenance and e.contact == f.contact


def test_parameters_from_the_tir_file():
    from baja_sim.tyre import load_tir

    tir = load_tir()
    p = tandem_cam_params(tir, 735.0)
    assert p.unloaded_radius_m == tir.unloaded_radius_m == pytest.approx(0.267)
    rho = 735.0 / tir.vertical_stiffness_npm
    assert p.contact_length_m == pytest.approx(2 * math.sqrt(2 * 0.267 * rho - rho**2))
    assert p.cam_spacing_m == pytest.approx(0.8 * p.contact_length_m)
    assert p.semi_length_m == pytest.approx(0.267) and p.ellips_order == 1.8
    assert static_contact_length(0.3, 1e5, 0.0) == 0.0
    for leaf in TandemCamParams.leaves():
        assert leaf.spec.unit and leaf.spec.source


def test_bad_parameters():
    with pytest.raises(ConfigError):
        TandemCamParams(ellips_order=0.5)
    with pytest.raises(ModelInputError, match="order"):
        cam_height_track(np.zeros(10), 0.01, 0.1, 0.1, 0.5)
    with pytest.raises(ModelInputError, match="static_contact_length"):
        static_contact_length(0.3, -1.0, 700.0)
    with pytest.raises(ModelInputError, match="contact"):
        RoadProfile(0.01, np.zeros(5), np.zeros(5), "x", "y", contact="soft")


def _tir_with_contact_patch(tmp_path, body):
    from baja_sim.tyre.tir import DEFAULT_TIR_PATH

    f = tmp_path / "swift.tir"
    f.write_text(DEFAULT_TIR_PATH.read_text() + "[CONTACT_PATCH]\n" + body)
    return f


def test_contact_patch_of_a_swift_tir_is_used(tmp_path):
    from baja_sim.road.tandem_cam import contact_patch_from_tir
    from baja_sim.tyre import load_tir
    from baja_sim.tyre.tir import DEFAULT_TIR_PATH

    assert contact_patch_from_tir(DEFAULT_TIR_PATH) == {}  # PAC89 file: defaults apply
    f = _tir_with_contact_patch(tmp_path, "ELLIPS_SHIFT = 0.6\nELLIPS_ORDER = 2.2  $ cam exponent\n")
    assert contact_patch_from_tir(f) == {"ellips_shift": 0.6, "ellips_order": 2.2}
    p = tandem_cam_params(load_tir(f), 735.0)
    assert p.ellips_shift == 0.6 and p.ellips_order == 2.2 and p.ellips_length == 1.0
    assert tandem_cam_params(load_tir(f), 735.0, ellips_shift=0.5).ellips_shift == 0.5


def test_bad_contact_patch_values_name_file_line_and_key(tmp_path):
    from baja_control.errors import FileFormatError
    from baja_sim.road.tandem_cam import contact_patch_from_tir

    f = _tir_with_contact_patch(tmp_path, "ELLIPS_ORDER = 0.2\n")
    n_lines = len(f.read_text().splitlines())
    with pytest.raises(FileFormatError, match=rf"swift.tir:{n_lines}: \[CONTACT_PATCH\] key 'ELLIPS_ORDER'"):
        contact_patch_from_tir(f)
    g = _tir_with_contact_patch(tmp_path, "ELLIPS_SHIFT = 'wide'\n")
    with pytest.raises(FileFormatError, match="expected a number"):
        contact_patch_from_tir(g)
    with pytest.raises(FileFormatError, match=re.escape(f"'{tmp_path / 'none.tir'}': no such file")):
        contact_patch_from_tir(tmp_path / "none.tir")


def test_simulator_reads_the_tyre_files_contact_patch(tmp_path):
    # the same bump with a [CONTACT_PATCH] that sets the cam spacing to zero: the effective
    # crest then is a single cam's, i.e. the full 75 mm
    from dataclasses import replace

    from baja_sim.maneuvers import Scenario, constant
    from baja_sim.road import bump_road
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle_params import VehicleParams

    f = _tir_with_contact_patch(tmp_path, "ELLIPS_SHIFT = 0.0\n")
    vp = VehicleParams()
    vp = vp.replace(tyre=vp.tyre.replace(property_file=str(f)))
    b = replace(bump_road(positions_m=(3.0,), road_length_m=12.0), contact="tandem_cam")
    sc = Scenario("bump", 1.5, constant(4.0), road=b, output_rate_hz=1000.0)
    single = simulate(sc, vp).road_height_m.max()
    tandem = simulate(sc).road_height_m.max()
    assert single == pytest.approx(0.075, abs=3e-4) and tandem < 0.072
