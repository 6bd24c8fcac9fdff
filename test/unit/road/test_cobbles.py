"""The measured Belgian block continued with its own courses of setts (belgian_block:stones).

Every statistic is computed here, independently of baja_sim.road.cobbles: slopes by
np.diff, kurtosis by scipy.stats, joints by this file's own detector (minima of the two
tracks' mean texture, the texture being the track minus a 0.3 m moving average), and the
measured patch's sampling spread by a moving-block bootstrap of its own slopes.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import kurtosis

from baja_control.errors import ModelInputError
from baja_sim.road import DEFAULT_CRG_PATH, belgian_block, road_from_spec
from baja_sim.road.cobbles import cut_courses, lay_courses, stone_continuation
from baja_sim.road.spec import canonical_road_spec
from baja_sim.road.spectrum import band_spectrum

pytestmark = pytest.mark.skipif(not DEFAULT_CRG_PATH.exists(), reason="measured road not available")

LENGTH_M = 150.0  # a 20 s run at 25 km/h plus margin
DS = 0.01
SEEDS = (0, 1, 7)


@pytest.fixture(scope="module")
def patch():
    return belgian_block(None, fade_in_m=0.0)


@pytest.fixture(scope="module")
def roads():
    return {s: belgian_block(LENGTH_M, fade_in_m=0.0, extension="stones", seed=s) for s in SEEDS}


def _kept(patch, road) -> int:
    """Leading samples of ``road`` equal to the patch on both tracks."""
    n = patch.n_samples
    same = (road.z_left_m[:n] == patch.z_left_m) & (road.z_right_m[:n] == patch.z_right_m)
    return int(np.argmin(same)) if not same.all() else n


def _continuation(patch, road) -> tuple[np.ndarray, np.ndarray]:
    n = patch.n_samples  # judged beyond the whole measured record
    return road.z_left_m[n:], road.z_right_m[n:]


def _texture(z: np.ndarray) -> np.ndarray:
    k = 31  # 0.3 m moving average, edges by reflection
    pad = np.concatenate([z[k - 1 : 0 : -1], z, z[-2 : -k - 1 : -1]])
    avg = np.convolve(pad, np.ones(k) / k, mode="same")[k - 1 : k - 1 + z.size]
    return z - avg


def _joints(t: np.ndarray) -> np.ndarray:
    """Local minima of ``t`` at least 8 cm apart (deepest kept)."""
    i = np.flatnonzero((t[1:-1] < t[:-2]) & (t[1:-1] <= t[2:])) + 1
    keep: list[int] = []
    for k in i[np.argsort(t[i])]:
        if all(abs(k - j) >= 8 for j in keep):
            keep.append(int(k))
    return np.array(sorted(keep))


def _joint_stats(zl: np.ndarray, zr: np.ndarray) -> dict[str, np.ndarray]:
    """Course lengths [m] between joints of the mean texture; joint depths [m] (the lower of
    the two highest points within 6 cm either side, minus the joint bottom) and widths [m]
    (samples below half that depth) on the left track."""
    tl, tr = _texture(zl), _texture(zr)
    j = _joints(0.5 * (tl + tr))
    j = j[(j > 8) & (j < zl.size - 8)]
    depth, width = [], []
    for k in j:
        d = min(tl[k - 6 : k].max(), tl[k + 1 : k + 7].max()) - tl[k]
        depth.append(d)
        width.append(np.sum(tl[k - 6 : k + 7] < tl[k] + 0.5 * d) * DS)
    return {"length": np.diff(j) * DS, "depth": np.array(depth), "width": np.array(width)}


def _slopes(zl: np.ndarray, zr: np.ndarray) -> np.ndarray:
    return np.concatenate([np.diff(zl), np.diff(zr)]) / DS


def test_measured_patch_is_kept_up_to_its_last_joint(patch, roads):
    for road in roads.values():
        assert road.length_m == pytest.approx(LENGTH_M)
        k = _kept(patch, road)
        # the patch is kept sample for sample up to its last course joint (the last 15 cm
        # at most are the start of the first re-laid piece)
        assert k >= patch.n_samples - 16, k
        assert "courses re-laid" in road.provenance


def test_join_has_no_step_and_no_slope_jump(patch, roads):
    both = (patch.z_left_m, patch.z_right_m)
    d1 = np.abs(np.concatenate([np.diff(z) for z in both]))
    d2 = np.abs(np.concatenate([np.diff(z, 2) for z in both]))
    for road in roads.values():
        k = _kept(patch, road)
        for z in (road.z_left_m, road.z_right_m):
            # at the join (the last kept sample to the first re-laid joint's far side) steps and
            # curvature are ordinary ones of the measured surface (its 99th percentile) ...
            assert np.abs(np.diff(z[k - 2 : k + 4])).max() <= np.percentile(d1, 99)
            assert np.abs(np.diff(z[k - 2 : k + 4], 2)).max() <= np.percentile(d2, 99)
            # ... and over the next metre within the surface's own range
            assert np.abs(np.diff(z[k - 2 : k + 100])).max() <= d1.max()
            assert np.abs(np.diff(z[k - 2 : k + 100], 2)).max() <= d2.max()


def test_no_steps_where_re_laid_pieces_meet(patch, roads):
    ref = np.abs(np.concatenate([np.diff(patch.z_left_m), np.diff(patch.z_right_m)]))
    for road in roads.values():
        zl, zr = _continuation(patch, road)
        d = np.abs(np.concatenate([np.diff(zl), np.diff(zr)]))
        # the largest sample-to-sample steps are those of the stones' edges: the 99.9th
        # percentile within 10 % of the patch's, and the largest step of a 10 m stretch
        # (as long as the patch) typically (median of the stretches) within 15 % of the
        # patch's largest (a joint of two pieces is one measured wall down and one up)
        assert np.percentile(d, 99.9) <= 1.10 * np.percentile(ref, 99.9)
        n = patch.n_samples - 1
        stretch_max = [max(np.abs(np.diff(z[i : i + n])).max() for z in (zl, zr)) for i in range(0, zl.size - n, n)]
        assert np.median(stretch_max) <= 1.15 * ref.max(), (stretch_max, ref.max())


def test_band_psd_matches_the_patch(patch, roads):
    ref = band_spectrum(patch.z_left_m, patch.z_right_m, DS)
    bands = (ref.centre_cpm, ref.lo_cpm, ref.hi_cpm)
    for road in roads.values():
        zl, zr = _continuation(patch, road)
        syn = band_spectrum(zl, zr, DS, bands)
        # stated tolerance: the periodogram scatter of a band of L lines (as for the Gaussian
        # continuation, |dB| <= 10 log10(1 + 5 / sqrt(L))) plus 1 dB for the texture re-laid
        # from the patch's 60 courses, in the octaves of at least 25 lines up to 16 cycles/m
        # (6 cm waves); the 32 cycles/m octave (3 cm waves, 10 % of the tyre's contact
        # length) within 3 dB
        judged = (syn.n_lines >= 25) & (syn.centre_cpm <= 16.0)
        assert judged.sum() >= 7
        tol_db = 10.0 * np.log10(1.0 + 5.0 / np.sqrt(syn.n_lines)) + 1.0
        top = int(np.argmax(syn.centre_cpm))
        assert syn.centre_cpm[top] == 32.0
        for g_syn, g_ref in ((syn.gd_left_m3, ref.gd_left_m3), (syn.gd_right_m3, ref.gd_right_m3)):
            err_db = 10.0 * np.log10(g_syn / g_ref)
            assert np.all(np.abs(err_db[judged]) <= tol_db[judged]), (err_db, tol_db)
            assert abs(err_db[top]) <= 3.0, err_db
        # left/right co-spectrum: the patch's strongest octave (2-3 m waves, the tracks in
        # opposite phase) within 2.5 / sqrt(L); every judged octave within 0.45 (the 2
        # cycles/m octave loses most of its 0.43: module doc)
        k = int(np.argmax(ref.gd_left_m3))
        assert abs(syn.coherence[k] - ref.coherence[k]) <= 2.5 / np.sqrt(syn.n_lines[k])
        assert ref.coherence[k] < -0.5 and syn.coherence[k] < -0.5
        assert np.all(np.abs(syn.coherence - ref.coherence)[judged] <= 0.45), syn.coherence - ref.coherence


def _block_bootstrap_sd(slopes: np.ndarray, block: int, reps: int, rng) -> float:
    """Spread of the excess kurtosis of a record like ``slopes`` (moving blocks of ``block``)."""
    n = slopes.size
    starts = np.arange(n - block + 1)
    out = np.empty(reps)
    for r in range(reps):
        s = rng.choice(starts, n // block)
        out[r] = kurtosis(np.concatenate([slopes[i : i + block] for i in s]))
    return float(np.std(out))


def test_slope_kurtosis_is_the_patchs(patch, roads):
    meas_slopes = _slopes(patch.z_left_m, patch.z_right_m)
    k_meas = float(kurtosis(meas_slopes))  # excess kurtosis, both tracks pooled
    assert k_meas > 5.0  # the patch is far from Gaussian (0)
    # spread of the kurtosis between 10 m records: blocks of 0.3 m (two courses) of each track
    sd = np.hypot(
        *(
            _block_bootstrap_sd(np.diff(z) / DS, 30, 300, np.random.default_rng(3))
            for z in (patch.z_left_m, patch.z_right_m)
        )
    ) / np.sqrt(2.0)
    assert 0.5 < sd < 4.0
    for road in roads.values():
        zl, zr = _continuation(patch, road)
        k = float(kurtosis(_slopes(zl, zr)))
        # stated tolerance: within 2 sd of the measured patch's estimate (the continuation's own
        # estimate, 14x longer, scatters much less)
        assert abs(k - k_meas) <= 2.0 * sd, (k, k_meas, sd)
        # and the slope RMS within 10 %
        assert np.std(_slopes(zl, zr)) == pytest.approx(np.std(meas_slopes), rel=0.10)
    # the Gaussian continuation does not have it: the check can fail
    gauss = belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd")
    assert abs(kurtosis(_slopes(*_continuation(patch, gauss))) - k_meas) > 2.0 * sd


def test_course_length_and_joint_statistics_are_the_patchs(patch, roads):
    meas = _joint_stats(patch.z_left_m, patch.z_right_m)
    assert meas["length"].size >= 50
    assert 0.12 < np.mean(meas["length"]) < 0.18  # setts of about 0.15 m, measured
    for road in roads.values():
        cont = _joint_stats(*_continuation(patch, road))
        for key in ("length", "depth", "width"):
            m, c = meas[key], cont[key]
            n = m.size
            # stated tolerance: 3 standard errors of the patch's estimates (mean: sd/sqrt(n),
            # sd: sd/sqrt(2n)); skewness within 3 sqrt(6/n)
            assert abs(np.mean(c) - np.mean(m)) <= 3.0 * np.std(m) / np.sqrt(n), (key, np.mean(c), np.mean(m))
            assert abs(np.std(c) - np.std(m)) <= 3.0 * np.std(m) / np.sqrt(2 * n), (key, np.std(c), np.std(m))
            skew_m = np.mean((m - m.mean()) ** 3) / np.std(m) ** 3
            skew_c = np.mean((c - c.mean()) ** 3) / np.std(c) ** 3
            assert abs(skew_c - skew_m) <= 3.0 * np.sqrt(6.0 / n), (key, skew_c, skew_m)
    # the Gaussian continuation has no courses: its "courses" (minima of a random texture) are
    # shorter than the setts by more than the tolerance (the check can fail)
    gauss = _joint_stats(*_continuation(patch, belgian_block(LENGTH_M, fade_in_m=0.0, extension="psd")))
    m = meas["length"]
    assert abs(np.mean(gauss["length"]) - np.mean(m)) > 3.0 * np.std(m) / np.sqrt(m.size)


def test_left_and_right_cross_the_same_courses(patch):
    """A 2-D surface, not two independent profiles: over every re-laid piece, the left track's
    stones are the measured left track's and the right track's the measured right track's at
    the same place of the same courses (texture correlation typically > 0.8 on both; against
    the other track's stones there, near 0)."""
    from baja_sim.road.crg import _detrend, read_crg_surface

    zl, zr, band, _u0, _ = read_crg_surface(DEFAULT_CRG_PATH, 1.35, DS, 1.0)
    zl, zr = _detrend(zl), _detrend(zr)
    c = stone_continuation(zl, zr, band, DS, 6001, seed=4)
    meas = (_texture(zl), _texture(zr))
    out = (_texture(c.z_left_m), _texture(c.z_right_m))
    jts = c.courses.joints
    p = c.joint_index
    same, other = [], []
    for k, r in zip(c.first, c.run):
        a, b = int(jts[k]) + 4, int(jts[k + r]) - 4  # the piece's interior, its joints left out
        q = p + 4
        if q + (b - a) >= 6001 - 20:
            break
        if b - a >= 20 and p > 1100:  # clear of the moving average's reach into the patch
            for t in (0, 1):
                same.append(np.corrcoef(out[t][q : q + b - a], meas[t][a:b])[0, 1])
                other.append(np.corrcoef(out[t][q : q + b - a], meas[1 - t][a:b])[0, 1])
        p += int(jts[k + r] - jts[k])
    assert len(same) >= 30
    # each track's piece may sit up to 3 cm from the band's joint (its own joint bottom)
    assert np.median(same) > 0.8 and np.mean(np.asarray(same) > 0.6) >= 0.9, np.round(same, 2)
    assert abs(np.median(other)) < 0.3


def test_same_seed_same_road_bit_for_bit_other_seed_other_road(patch, roads):
    again = belgian_block(LENGTH_M, fade_in_m=0.0, extension="stones", seed=0)
    np.testing.assert_array_equal(again.z_left_m, roads[0].z_left_m)
    np.testing.assert_array_equal(again.z_right_m, roads[0].z_right_m)
    n = patch.n_samples
    a, b = roads[0].z_left_m[n:], roads[1].z_left_m[n:]
    assert np.std(a - b) > 0.5 * np.std(a)


def test_no_repeat_of_the_patch_in_the_continuation(patch, roads):
    n = patch.n_samples
    z = roads[0].z_left_m
    for k in range(1, int(LENGTH_M / 10.0) - 1):
        seg = z[k * (n - 1) : k * (n - 1) + n]
        assert abs(np.corrcoef(seg, patch.z_left_m)[0, 1]) < 0.7


def test_road_spec_names_it():
    assert canonical_road_spec("belgian_block:stones") == "belgian_block:stones,tandem_cam"
    road = road_from_spec("belgian_block:stones,rigid_disc", 30.0, seed=2)
    assert road.contact == "rigid_disc" and road.length_m >= 30.0 - DS
    assert "seed 2" in road.provenance


def test_bad_arguments(patch):
    zl, zr = patch.z_left_m, patch.z_right_m
    band = np.vstack([zl, zr])
    with pytest.raises(ModelInputError, match="n_out"):
        stone_continuation(zl, zr, band, DS, 0)
    with pytest.raises(ModelInputError, match="stations"):
        stone_continuation(zl, zr, band[:, :-1], DS, 5000)
    with pytest.raises(ModelInputError, match="joints found"):
        cut_courses(np.zeros(500), np.zeros(500), np.zeros((2, 500)), DS)
    courses = cut_courses(zl, zr, band, DS)
    with pytest.raises(ModelInputError, match="max_run"):
        lay_courses(courses, 5000, np.random.default_rng(0), max_run=0)
