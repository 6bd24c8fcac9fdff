"""PSD-matched continuation of the measured Belgian block: spectrum, coherence, seed, seam, no mirror."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import ModelInputError
from baja_sim.road import DEFAULT_CRG_PATH, belgian_block
from baja_sim.road.continuation import psd_continuation
from baja_sim.road.spectrum import band_spectrum

pytestmark = pytest.mark.skipif(not DEFAULT_CRG_PATH.exists(), reason="measured road not available")

LENGTH_M = 150.0  # a 20 s run at 25 km/h plus margin


@pytest.fixture(scope="module")
def patch():
    return belgian_block(None, fade_in_m=0.0)


@pytest.fixture(scope="module")
def road():
    return belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd")


def _synth_spectrum(road, n_meas, ref):
    return band_spectrum(
        road.z_left_m[n_meas:], road.z_right_m[n_meas:], road.ds_m, (ref.centre_cpm, ref.lo_cpm, ref.hi_cpm)
    )


def test_measured_patch_is_kept_as_is(patch, road):
    assert road.length_m == pytest.approx(LENGTH_M)
    np.testing.assert_array_equal(road.z_left_m[: patch.n_samples], patch.z_left_m)
    np.testing.assert_array_equal(road.z_right_m[: patch.n_samples], patch.z_right_m)


@pytest.mark.parametrize("seed", [0, 1, 7])
def test_band_psd_and_coherence_match_the_patch(patch, seed):
    road = belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd", seed=seed)
    ref = band_spectrum(patch.z_left_m, patch.z_right_m, patch.ds_m)
    syn = _synth_spectrum(road, patch.n_samples, ref)
    np.testing.assert_array_equal(syn.centre_cpm, ref.centre_cpm)
    # stated tolerance: a band of L periodogram lines (Hann) scatters about 1/sqrt(L/2) in power,
    # so |dB| <= 10 log10(1 + 5/sqrt(L)) (25 lines: 3 dB ... 3000 lines: 0.4 dB); co-spectrum
    # ratio within 2.5/sqrt(L). Bands of fewer than 25 lines (the lowest octave) are not judged.
    judged = syn.n_lines >= 25
    assert judged.sum() >= 7
    tol_db = 10.0 * np.log10(1.0 + 5.0 / np.sqrt(syn.n_lines))
    for g_syn, g_ref in ((syn.gd_left_m3, ref.gd_left_m3), (syn.gd_right_m3, ref.gd_right_m3)):
        err_db = np.abs(10.0 * np.log10(g_syn / g_ref))
        assert np.all(err_db[judged] <= tol_db[judged]), (err_db, tol_db)
    dcoh = np.abs(syn.coherence - ref.coherence)
    assert np.all(dcoh[judged] <= 2.5 / np.sqrt(syn.n_lines[judged])), dcoh
    # the patch's strongest band (2-3 m waves, left and right in opposite phase) keeps its sign
    k = int(np.argmax(ref.gd_left_m3))
    assert ref.coherence[k] < -0.5 and syn.coherence[k] < -0.5


def test_same_seed_same_road_other_seed_other_road(road):
    again = belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd")  # default seed
    np.testing.assert_array_equal(again.z_left_m, road.z_left_m)
    np.testing.assert_array_equal(again.z_right_m, road.z_right_m)
    other = belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd", seed=5)
    n = 1001
    assert np.std(other.z_left_m[n:] - road.z_left_m[n:]) > 0.5 * np.std(road.z_left_m[n:])


def test_seam_has_no_step_and_no_slope_jump(patch, road):
    n = patch.n_samples
    for z_meas, z in ((patch.z_left_m, road.z_left_m), (patch.z_right_m, road.z_right_m)):
        d1 = np.diff(z_meas)
        d2 = np.abs(np.diff(z_meas, 2))
        step = z[n] - z[n - 1]  # first continued sample minus the last measured one
        slope_jump = abs(z[n] - 2.0 * z[n - 1] + z[n - 2])
        # the seam's step and curvature are ordinary ones of the measured surface
        assert abs(step) <= np.percentile(np.abs(d1), 99)
        assert slope_jump <= np.percentile(d2, 99)
        # and over the next 1 m (the blend) the curvature stays within the surface's own range
        assert np.abs(np.diff(z[n - 2 : n + 100], 2)).max() <= d2.max()


def test_seam_continuity_in_the_limit_of_a_smooth_record():
    # a smooth record (two long sines): height and slope continue across the seam to O(ds^2)
    ds = 0.01
    s = ds * np.arange(1001)
    zl, zr = 0.01 * np.sin(2 * np.pi * s / 3.0), 0.01 * np.cos(2 * np.pi * s / 2.5)
    c = psd_continuation(zl, zr, ds, 5001, seed=3)
    for z in (c.z_left_m, c.z_right_m):
        n = c.n_measured
        assert abs((z[n] - z[n - 1]) - (z[n - 1] - z[n - 2])) < 5e-5  # no slope jump (5 mm/m per 1 cm)


def test_no_mirror_symmetry_about_the_seam(patch, road):
    n = patch.n_samples
    x = np.arange(1, n)
    mirror = belgian_block(LENGTH_M, fade_in_m=0.0, extension="mirror")
    for zm, zp in ((mirror.z_left_m, road.z_left_m), (mirror.z_right_m, road.z_right_m)):
        assert np.corrcoef(zm[n - 1 + x], zm[n - 1 - x])[0, 1] == pytest.approx(1.0)  # the old road
        assert abs(np.corrcoef(zp[n - 1 + x], zp[n - 1 - x])[0, 1]) < 0.7
        assert np.sqrt(np.mean((zp[n - 1 + x] - zp[n - 1 - x]) ** 2)) > 0.5 * np.std(patch.z_left_m)
    # nor a plain repeat of the patch anywhere in the continuation
    z = road.z_left_m
    for k in range(1, int(LENGTH_M / 10.0) - 1):
        seg = z[k * (n - 1) : k * (n - 1) + n]
        assert abs(np.corrcoef(seg, patch.z_left_m)[0, 1]) < 0.7


def test_bad_arguments():
    with pytest.raises(ModelInputError, match="extension"):
        belgian_block(30.0, extension="tile")
    with pytest.raises(ModelInputError, match="n_out"):
        psd_continuation(np.zeros(100), np.zeros(100), 0.01, 0)
