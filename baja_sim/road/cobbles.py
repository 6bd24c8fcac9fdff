"""Continue the measured Belgian block with its own stones: courses re-laid, long waves synthesised.

The measured patch is paving laid in transverse courses (rows of setts across the
road, one course about 0.15 m long including its joint). A Gaussian continuation
(:mod:`baja_sim.road.continuation`) keeps the patch's octave-band PSD but not the
edges of the stones: its slope is Gaussian (excess kurtosis 0.1; the patch's is 6.6
on the left track, 11.6 on the right, 8.9 pooled). This continuation keeps the
stones, by splitting each track in two parts along the road:

1. Long waves L: the track low-passed (Gaussian kernel of standard deviation
   ``sigma_m`` = 0.15 m, by FFT of the track reflected at its ends, so the patch
   is not wrapped round). The stone texture is T = z - L.
2. Courses: the joints between courses are the local minima of the texture
   averaged across the paved width (|v| <= 1 m of the CRG file's 2-D grid,
   :data:`DEFAULT_JOINT_BAND_M`), at least ``min_course_m`` apart; on each track
   the joint is its own lowest sample within 3 cm of that (a joint line is not
   quite straight). A course is the strip across the road between two joints,
   so the left and the right track cross the same row of stones.
3. Re-laying: after the patch's last joint, pieces of 1..``max_run``
   consecutive measured courses (uniform; 0.15-0.9 m), each from a uniformly
   drawn first course, are laid joint to joint, both tracks from the same
   courses at the same place along the road (the layout follows the joints of
   the band; each track's piece starts where its own joint puts it). Where the
   joint regions of two pieces overlap on a track (1-5 samples), the first
   stone's wall down and the next one's up are cross-faded linearly; where they
   leave a gap, its bottom is bridged linearly. No step, no spike, no drift; the
   stones, their lengths and the joints between them are the patch's, drawn at
   random. Pieces of several courses keep the course-to-course height pattern
   over a few courses: with single courses the slope kurtosis comes out about 5.
4. Long waves of the continuation: a random-phase synthesis
   (:func:`baja_sim.road.continuation.synthesise`) whose octave-band levels are
   the patch's band levels minus those of the re-laid texture (measured on the
   re-laid texture itself, same estimator; at least 1 % of the patch's), with the
   band co-spectrum of the patch minus that of the texture, so that texture + long
   waves has the patch's band PSD. It is joined to the patch's long waves at the
   last joint the way the Gaussian continuation joins the record (circular shift
   to the best-matching sample, then height and slope offsets faded out over
   ``blend_m``).

The measured samples are kept as they are up to the first one a re-laid piece
touches (9.85 m of the 10 m file). The long waves beyond the patch are Gaussian
(the patch holds only a few periods of its 2-3 m waves, too few to re-lay).

What does not carry over exactly (test/unit/road/test_cobbles.py states the
tolerances): the co-spectrum ratio in the 2 cycles/m octave (0.43 on the patch,
about 0.1 here: the patch's long waves and texture are correlated there and
the re-laid texture is not), and 0.5-2 dB more power in the 32 cycles/m octave
(3 cm waves: the cross-faded joints), far shorter than the tyre's 0.12-0.15 m
contact, which the tandem cams average out.

Deterministic for a given ``seed`` (numpy ``default_rng``; the pieces and the
synthesis phases come from two streams spawned from it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.continuation import DEFAULT_CONTINUATION_SEED, synthesise
from baja_sim.road.spectrum import BandSpectrum, band_spectrum

#: Long-wave / texture split: Gaussian low-pass of this standard deviation along the road [m]
#: (half power at 1.25 cycles/m; a course of 0.15 m is entirely texture).
DEFAULT_SIGMA_M = 0.15
#: Joints are at least this far apart [m] (a local minimum closer to a deeper one is not a joint).
DEFAULT_MIN_COURSE_M = 0.08
#: Longest piece of consecutive measured courses laid as one [courses] (runs are 1..this).
DEFAULT_MAX_RUN = 6
#: Half-width of the band across the road whose mean texture locates the joints [m].
DEFAULT_JOINT_BAND_M = 1.0
#: A track's own joint bottom lies within this distance of the band's joint [m].
DEFAULT_JOINT_REACH_M = 0.03


@dataclass(frozen=True)
class Courses:
    """The patch cut into courses: texture, long waves and joints of the two tracks.

    ``texture`` (2, n) and ``long_waves`` (2, n) [m] of the left and right track;
    ``joints`` (J,) sample indices of the joints, increasing; course k spans
    joints[k] .. joints[k + 1].
    """

    texture: np.ndarray
    long_waves: np.ndarray
    joints: np.ndarray
    ds_m: float

    @property
    def lengths_m(self) -> np.ndarray:
        """Course lengths [m] (joint to joint)."""
        return np.diff(self.joints) * self.ds_m


@dataclass(frozen=True)
class StoneContinuation:
    """The continued tracks and what they were built from."""

    z_left_m: np.ndarray  # (n_out,) measured samples, then re-laid courses + synthesised long waves [m]
    z_right_m: np.ndarray
    n_kept: int  # leading samples identical to the record
    joint_index: int  # the patch's last joint: the continuation starts here
    courses: Courses
    first: np.ndarray  # (P,) first measured course of each re-laid piece, in order along the road
    run: np.ndarray  # (P,) consecutive measured courses in each piece
    seed: int


def _no_pieces() -> tuple[np.ndarray, np.ndarray]:
    return np.zeros(0, np.int64), np.zeros(0, np.int64)


def lowpass(z: np.ndarray, ds_m: float, sigma_m: float) -> np.ndarray:
    """Gaussian low-pass along the last axis (std ``sigma_m`` [m]); the record is reflected at
    both ends first, so no wrap-round from the FFT. ``z`` (..., n)."""
    z = np.asarray(z, dtype=np.float64)
    n = z.shape[-1]
    ext = np.concatenate([z[..., ::-1], z, z[..., ::-1]], axis=-1)
    freq = np.fft.rfftfreq(ext.shape[-1], ds_m)
    gain = np.exp(-0.5 * (2.0 * math.pi * freq * sigma_m) ** 2)
    return np.fft.irfft(np.fft.rfft(ext, axis=-1) * gain, ext.shape[-1], axis=-1)[..., n : 2 * n]


def find_joints(band_texture: np.ndarray, ds_m: float, min_course_m: float) -> np.ndarray:
    """Joints: local minima of ``band_texture`` (1-D, the texture averaged across the road),
    deepest first, each at least ``min_course_m`` [m] from every deeper one. Sorted indices."""
    m = np.asarray(band_texture, dtype=np.float64)
    i = np.flatnonzero((m[1:-1] < m[:-2]) & (m[1:-1] <= m[2:])) + 1
    sep = max(1, int(round(min_course_m / ds_m)))
    taken = np.zeros(m.size, dtype=bool)
    keep: list[int] = []
    for k in i[np.argsort(m[i], kind="stable")]:
        if not taken[max(0, k - sep + 1) : k + sep].any():
            keep.append(int(k))
            taken[k] = True
    return np.array(sorted(keep), dtype=np.int64)


def cut_courses(
    z_left: np.ndarray,
    z_right: np.ndarray,
    band: np.ndarray,
    ds_m: float,
    *,
    sigma_m: float = DEFAULT_SIGMA_M,
    min_course_m: float = DEFAULT_MIN_COURSE_M,
) -> Courses:
    """Split the tracks into long waves and texture and locate the joints (module doc, 1-2).

    ``band`` (m, n): grid lines across the paved width (same stations as the tracks), whose
    mean texture locates the joints."""
    tracks = np.vstack([z_left, z_right]).astype(np.float64)
    lw = lowpass(tracks, ds_m, sigma_m)
    band = np.atleast_2d(np.asarray(band, dtype=np.float64))
    if band.shape[-1] != tracks.shape[-1]:
        raise ModelInputError(
            f"cut_courses: band has {band.shape[-1]} stations, the tracks {tracks.shape[-1]}; expected equal"
        )
    mean = np.mean(band, axis=0)  # the low-pass is linear: average across the road first
    band_tex = mean - lowpass(mean, ds_m, sigma_m)
    joints = find_joints(band_tex, ds_m, min_course_m)
    if joints.size < 3:
        raise ModelInputError(f"cut_courses: {joints.size} joints found; expected a paved record of several courses")
    return Courses(tracks - lw, lw, joints, float(ds_m))


def track_joints(texture: np.ndarray, joints: np.ndarray, reach: int) -> np.ndarray:
    """(2, J) each track's own joint bottom: the lowest texture sample within ``reach`` samples
    of each joint of the band (a joint line across the road is not quite straight)."""
    n = texture.shape[1]
    out = np.empty((texture.shape[0], joints.size), dtype=np.int64)
    for i, k in enumerate(joints):
        lo, hi = max(0, int(k) - reach), min(n, int(k) + reach + 1)
        out[:, i] = lo + np.argmin(texture[:, lo:hi], axis=1)
    return out


def lay_courses(
    courses: Courses, n_out: int, rng: np.random.Generator, max_run: int = 1, reach_m: float = DEFAULT_JOINT_REACH_M
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(texture (2, n_out), first, run): the record's texture up to its last joint, then pieces
    of ``run`` consecutive measured courses (1..``max_run``, uniform) from course ``first``
    (uniform over the record), laid joint to joint (module doc, 3)."""
    tex, jts = courses.texture, courses.joints
    n_courses = jts.size - 1
    if not 1 <= max_run <= n_courses:
        raise ModelInputError(f"lay_courses: max_run = {max_run!r}; expected 1..{n_courses} (the record's courses)")
    reach = max(0, int(round(reach_m / courses.ds_m)))
    tj = track_joints(tex, jts, reach)
    j0 = int(jts[-1])
    n_buf = max(n_out, j0 + 1) + int(np.max(jts[max_run:] - jts[:-max_run])) + reach + 2
    out = np.zeros((2, n_buf))
    for t in range(2):
        out[t, : tj[t, -1] + 1] = tex[t, : tj[t, -1] + 1]
    need = max(n_out, j0 + 1) - 1 - j0
    mean_len = float(np.mean(np.diff(jts))) * 0.5 * (1 + max_run)
    firsts: list[np.ndarray] = []
    runs: list[np.ndarray] = []
    covered = 0
    while covered < need:  # draw in batches, then cut to what covers the road
        m = max(16, int(1.2 * (need - covered) / mean_len) + 1)
        r = rng.integers(1, max_run + 1, m)
        k = (rng.random(m) * (n_courses - r + 1)).astype(np.int64)  # first course: the run fits
        firsts.append(k)
        runs.append(r)
        covered += int(np.sum(jts[k + r] - jts[k]))
    first = np.concatenate(firsts) if firsts else np.zeros(0, np.int64)
    run = np.concatenate(runs) if runs else np.zeros(0, np.int64)
    cum = np.cumsum(jts[first + run] - jts[first])
    n_used = int(np.searchsorted(cum, need)) + 1 if need > 0 else 0
    first, run = first[:n_used], run[:n_used]
    end = tj[:, -1].copy()  # each track's last written sample
    p = j0  # output index of the current joint of the band
    for k, r in zip(first, run):
        for t in range(2):
            a, b = int(tj[t, k]), int(tj[t, k + r])
            s0 = p + a - int(jts[k])  # the piece where its own joints put it
            e = int(end[t])
            if s0 > e + 1:  # a wider joint: its bottom bridged between the two bottoms
                out[t, e + 1 : s0] = np.interp(np.arange(e + 1, s0), [e, s0], [out[t, e], tex[t, a]])
            piece = tex[t, a : b + 1]
            n_ov = e - s0 + 1  # samples both pieces cover: the end of one joint, the start of the other
            if n_ov > 0:  # cross-faded: the first stone's wall down, the next one's up, no step
                w = np.arange(1, n_ov + 1) / (n_ov + 1.0)
                out[t, s0 : e + 1] = (1.0 - w) * out[t, s0 : e + 1] + w * piece[:n_ov]
            lo = max(n_ov, 0)
            out[t, s0 + lo : s0 + b - a + 1] = piece[lo:]
            end[t] = s0 + b - a
        p += int(jts[k + r] - jts[k])
    return out[:, :n_out], first, run


def _long_wave_target(ref: BandSpectrum, tex: BandSpectrum) -> BandSpectrum:
    """Band levels and co-spectrum ratio the long waves need so that long waves + texture
    (independent) have the patch's ``ref`` levels; a band the texture alone fills gets a
    floor of 1 % of the patch's level."""
    gl = np.maximum(ref.gd_left_m3 - tex.gd_left_m3, 0.01 * ref.gd_left_m3)
    gr = np.maximum(ref.gd_right_m3 - tex.gd_right_m3, 0.01 * ref.gd_right_m3)
    co_ref = ref.coherence * np.sqrt(ref.gd_left_m3 * ref.gd_right_m3)
    co_tex = tex.coherence * np.sqrt(tex.gd_left_m3 * tex.gd_right_m3)
    rho = np.clip((co_ref - co_tex) / np.sqrt(gl * gr), -1.0, 1.0)
    return BandSpectrum(ref.centre_cpm, ref.lo_cpm, ref.hi_cpm, gl, gr, rho, ref.n_lines)


def _join_long_waves(lw_end: np.ndarray, syn: np.ndarray, ds_m: float, n_new: int, blend_m: float) -> np.ndarray:
    """Synthesis (2, M) shifted to best match the measured long waves' end (2, 2: last two
    samples) in height and slope, offsets faded out over ``blend_m``; returns (2, n_new) for the
    samples after the joint."""
    cost = np.zeros(syn.shape[1])
    for y, z in zip(syn, lw_end):
        d = y - np.roll(y, 1)
        cost += ((y - z[1]) / max(np.std(y), 1e-15)) ** 2 + ((d - (z[1] - z[0])) / max(np.std(d), 1e-15)) ** 2
    k = int(np.argmin(cost))
    syn = np.roll(syn, -k, axis=1)
    x = ds_m * np.arange(1, n_new + 1)
    fade = np.where(x < blend_m, 0.5 + 0.5 * np.cos(np.pi * x / max(blend_m, 1e-12)), 0.0)
    out = np.empty((2, n_new))
    for t, (y, z) in enumerate(zip(syn, lw_end)):
        d0 = z[1] - y[0]
        d1 = ((z[1] - z[0]) - (y[0] - y[-1])) / ds_m
        out[t] = y[1 : n_new + 1] + (d0 + d1 * x) * fade
    return out


def stone_continuation(
    z_left: np.ndarray,
    z_right: np.ndarray,
    band: np.ndarray,
    ds_m: float,
    n_out: int,
    *,
    seed: int = DEFAULT_CONTINUATION_SEED,
    sigma_m: float = DEFAULT_SIGMA_M,
    min_course_m: float = DEFAULT_MIN_COURSE_M,
    blend_m: float = 0.5,
    min_period_m: float = 200.0,
    max_run: int = DEFAULT_MAX_RUN,
) -> StoneContinuation:
    """Keep the record and continue it to ``n_out`` samples with its own courses (module doc).

    ``z_left``, ``z_right`` (n,) the tracks [m]; ``band`` (m, n) grid lines across the paved
    width at the same stations (joint detection); ``ds_m`` spacing [m]."""
    zl = np.asarray(z_left, dtype=np.float64)
    zr = np.asarray(z_right, dtype=np.float64)
    if not (isinstance(n_out, (int, np.integer)) and n_out >= 1):
        raise ModelInputError(f"stone_continuation: n_out = {n_out!r}; expected a positive sample count")
    if not (blend_m >= 0 and sigma_m > 0):
        raise ModelInputError(
            f"stone_continuation: blend_m = {blend_m!r}, sigma_m = {sigma_m!r}; expected blend >= 0 and sigma > 0 [m]"
        )
    courses = cut_courses(zl, zr, band, ds_m, sigma_m=sigma_m, min_course_m=min_course_m)
    j0 = int(courses.joints[-1])  # the patch's last joint: the continuation starts here
    if n_out <= j0 + 1:
        return StoneContinuation(zl[:n_out].copy(), zr[:n_out].copy(), n_out, j0, courses, *_no_pieces(), int(seed))
    rng_order, rng_phase = (np.random.default_rng(s) for s in np.random.SeedSequence(int(seed)).spawn(2))
    n_tex = max(n_out, j0 + int(round(min_period_m / ds_m)))
    tex, first, run = lay_courses(courses, n_tex, rng_order, max_run)
    # long waves: what the patch's band levels leave after the re-laid texture's (both measured
    # the same way, over the continuation's length)
    ref = band_spectrum(zl, zr, ds_m)
    bands = (ref.centre_cpm, ref.lo_cpm, ref.hi_cpm)
    tex_spec = band_spectrum(tex[0, j0:], tex[1, j0:], ds_m, bands)
    target = _long_wave_target(ref, tex_spec)
    n_new = n_out - 1 - j0
    m = max(n_new + 2, int(round(min_period_m / ds_m)))
    m += m % 2
    syn = np.vstack(synthesise(target, m, ds_m, int(rng_phase.integers(2**63))))
    lw = np.empty((2, n_out))
    lw[:, : j0 + 1] = courses.long_waves[:, : j0 + 1]
    lw[:, j0 + 1 :] = _join_long_waves(courses.long_waves[:, j0 - 1 : j0 + 1], syn, ds_m, n_new, blend_m)
    z = lw + tex[:, :n_out]
    # up to each track's last joint the texture is the record's: the samples themselves (bit
    # for bit, not L + T rounded) as far as both tracks are untouched
    m = min(n_out, zl.size)
    changed = np.flatnonzero((tex[:, :m] != courses.texture[:, :m]).any(axis=0))
    n_keep = int(changed[0]) if changed.size else m
    z[0, :n_keep], z[1, :n_keep] = zl[:n_keep], zr[:n_keep]
    return StoneContinuation(z[0].copy(), z[1].copy(), n_keep, j0, courses, first, run, int(seed))
