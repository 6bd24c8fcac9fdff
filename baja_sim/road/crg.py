"""The measured Belgian block road from an OpenCRG file, as two tracks.

The file is read with ``pycrg`` (the OpenCRG C API): the elevation is
evaluated with a contact point at (u, v) on the reference line grid, u along
the road and v lateral (positive left), so the left track is v = +w/2 and the
right track v = -w/2 with w the track width (1.35 m, seed Ch. 4.4.2). Distance
s is the reference-line coordinate u shifted to start at 0; the small
curvature of the reference line of this file is ignored (the tracks are taken
as straight and equally long).

Extension to any run length (``extension``):

- ``"psd"``: the measured samples are kept as they are and continued by a
  random road with the measured patch's ISO 8608 octave-band levels and
  left/right co-spectrum ratio, joined without a step or a slope jump
  (:mod:`baja_sim.road.continuation`; seedable, default seed fixed). A run
  longer than the patch then sees one measured patch and a statistically
  equivalent road, not the same cobbles again: no artificial periodicity,
  no lines at multiples of 1/(2L), no time-reversed copy of the patch. The
  price: beyond the patch the cobbles are Gaussian, not the measured,
  non-Gaussian shapes.
- ``"stones"``: the measured samples kept up to the patch's last course joint,
  then its own courses of setts (strips across the road between two joints,
  located on the 2-D grid) re-laid in a seeded random order, in pieces of 1-6
  consecutive courses joined joint to joint, plus long waves synthesised to the
  patch's octave-band PSD less the re-laid texture's
  (:mod:`baja_sim.road.cobbles`). Keeps what the Gaussian continuation loses:
  the stones' edges (slope excess kurtosis about 7 against the patch's 8.9; the
  Gaussian continuation 0.1), course lengths and joints; both tracks cross the
  same courses.
- ``"mirror"``: MIRROR-REPEAT. The measured 10 m are laid out forwards, then
  backwards, then forwards... (z(2L - s) = z(s)), which keeps the surface
  continuous at every joint (a plain repeat would put a step of z(L) - z(0),
  up to tens of mm, into each track every 10 m) and keeps the measured
  cobble shapes, but makes the road periodic (period 2L, spectral lines at
  multiples of 1/(2L)) and puts a slope reversal at every joint.

Default: ``"stones"`` (the measured block's own non-Gaussian character beyond
the patch). A 20 s ride at 25 km/h covers 139 m; mirror-repeated,
that is seven passes over the same 10 m, forwards and backwards: a line
spectrum 0.35 Hz apart at that speed (body and wheel modes are hit or missed
by whichever line lies nearest) and a slope reversal at every joint. The
continuation is a stationary, broadband road with the patch's band levels
and coherence. Caveats: waves longer than the patch (below 0.088 cycles/m)
are absent, as they are from the patch itself, and the lowest bands are
estimated from few periodogram lines (0.125 and 0.25 cycles/m: 1 and 2), so
their levels carry the patch's sampling error into the continuation.

The measured patch by :mod:`baja_sim.road.spectrum` (detrended, octaves 0.125..32
cycles/m): ISO 8608 class E by the w = 2 fit over 0.125..2 cycles/m (Gd(n0) =
2.8e-3 m^3; both tracks pooled), but its spectrum is far flatter than n^-2
there (free fit w = 0.85, Gd(n0) = 4.3e-4 m^3) with most of its variance in
the 0.35-0.7 cycles/m octave (2-3 m waves, left and right in opposite phase,
co-spectrum ratio -0.86), so the class describes it poorly.

Before either, each track's linear trend (grade and bank of the measured
patch, about 3-4 mm/m) is removed (``detrend``) so the extended road does not
become a triangle wave or drift.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from baja_control.errors import DataError, FileFormatError, ModelInputError
from baja_sim.road.cobbles import DEFAULT_JOINT_BAND_M as JOINT_BAND_M
from baja_sim.road.cobbles import stone_continuation
from baja_sim.road.continuation import DEFAULT_CONTINUATION_SEED, psd_continuation
from baja_sim.road.profile import DEFAULT_TRACK_WIDTH_M, RoadProfile

#: Ways to extend the measured patch to a run's length (module doc).
EXTENSIONS = ("mirror", "psd", "stones")
DEFAULT_EXTENSION = "stones"


def _default_crg_path() -> Path:
    """The measured Belgian block (ASAM OpenCRG demo data, see config/roads/NOTICE.md):
    the copy shipped in config/roads (source tree or installed share), else the
    project's shared data beside the checkout."""
    from baja_control.errors import ConfigError
    from baja_control.params.paths import resolve_config

    try:
        return resolve_config("roads/belgian_block.crg", "road")
    except ConfigError:
        return Path(__file__).resolve().parents[3] / "shared" / "data" / "roads" / "belgian_block.crg"


DEFAULT_CRG_PATH = _default_crg_path()


def read_crg_tracks(
    path: str | os.PathLike[str], track_width_m: float, ds_m: float, band_half_width_m: float | None = None
) -> tuple[np.ndarray, np.ndarray, float, str]:
    """Sample the CRG surface along v = +-track_width/2 every ``ds_m`` over its u range.

    Returns (z_left, z_right, u_start, description). Raises FileFormatError if
    pycrg cannot load the file or the tracks fall outside its surface. With
    ``band_half_width_m``, see :func:`read_crg_surface` (the band is dropped here).
    """
    zl, zr, _band, u0, desc = read_crg_surface(path, track_width_m, ds_m, band_half_width_m)
    return zl, zr, u0, desc


def read_crg_surface(
    path: str | os.PathLike[str], track_width_m: float, ds_m: float, band_half_width_m: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, str]:
    """(z_left, z_right, band, u_start, description): the tracks as :func:`read_crg_tracks`,
    and ``band`` (m, n), grid lines every ``ds_m`` across |v| <= ``band_half_width_m`` [m]
    at the same stations (shape (0, n) when None), for what needs the surface between the
    tracks (the joints between courses of setts, :mod:`baja_sim.road.cobbles`)."""
    import pycrg

    from baja_control.infile import require_regular

    p = Path(path)
    if not p.exists():
        raise FileFormatError(f"{p}: no such OpenCRG file")
    require_regular(p, "OpenCRG file", origin=str(p))  # pycrg opens it by name: no FIFO, device, folder
    half = 0.5 * track_width_m
    reach = max(half, band_half_width_m or 0.0)
    try:
        with pycrg.DataSet.open(str(p)) as ds:
            u0, u1 = ds.u_range()
            grid = ds.grid()
            v_lo, v_hi = float(np.min(grid.v)), float(np.max(grid.v))
            if not (v_lo <= -reach and reach <= v_hi):
                raise FileFormatError(
                    f"{p}: lateral range v = {v_lo:g}..{v_hi:g} m does not contain the tracks at "
                    f"+-{half:g} m (track width {track_width_m:g} m)"
                    + ("" if reach == half else f" and the band |v| <= {reach:g} m")
                )
            n = int(np.floor((u1 - u0) / ds_m + 1e-9)) + 1
            if n < 3:
                raise FileFormatError(f"{p}: u range {u0:g}..{u1:g} m is shorter than 2 samples of {ds_m:g} m")
            u = u0 + ds_m * np.arange(n)
            cp = ds.create_contact_point()
            z_left = np.asarray(cp.uv_to_z_many(u, np.full(n, half)), dtype=np.float64)
            z_right = np.asarray(cp.uv_to_z_many(u, np.full(n, -half)), dtype=np.float64)
            if band_half_width_m is None:
                band = np.zeros((0, n))
            else:
                k = int(np.floor(band_half_width_m / ds_m + 1e-9))
                v = ds_m * np.arange(-k, k + 1)
                flat = cp.uv_to_z_many(np.tile(u, v.size), np.repeat(v, n))
                band = np.asarray(flat, dtype=np.float64).reshape(v.size, n)
    except pycrg.OpenCRGError as exc:
        raise FileFormatError(f"{p}: not a readable OpenCRG file: {exc}") from None
    if not np.all(np.isfinite(band)):
        raise FileFormatError(
            f"{p}: surface elevation is not finite inside |v| <= {reach:g} m; expected a complete surface"
        )
    for label, z in (("left", z_left), ("right", z_right)):
        bad = ~np.isfinite(z)
        if bad.any():
            i = int(np.argmax(bad))
            raise FileFormatError(
                f"{p}: {label} track elevation is not finite at u = {u[i]:g} m "
                f"({int(bad.sum())} samples); expected a complete surface"
            )
        if np.ptp(z) > 5.0:
            raise FileFormatError(
                f"{p}: {label} track elevation range {np.ptp(z):g} m is implausible for a road; "
                "check the file's units (expected metres)"
            )
    return z_left, z_right, band, float(u0), f"{p.name}: u {u0:g}..{u1:g} m, v = +-{half:g} m"


def mirror_extend(z: np.ndarray, n_out: int) -> np.ndarray:
    """Extend ``z`` to ``n_out`` samples by mirror-repeat (period 2(N-1), continuous)."""
    n = z.size
    if n < 2:
        raise ModelInputError(f"mirror_extend: {n} samples; expected at least 2")
    period = np.concatenate([z, z[-2:0:-1]])  # forwards then backwards without repeating ends
    reps = int(np.ceil(n_out / period.size))
    return np.tile(period, reps)[:n_out]


def _detrend(z: np.ndarray) -> np.ndarray:
    x = np.arange(z.size, dtype=np.float64)
    return z - np.polyval(np.polyfit(x, z, 1), x)


def belgian_block(
    length_m: float | None = None,
    *,
    path: str | os.PathLike[str] = DEFAULT_CRG_PATH,
    track_width_m: float = DEFAULT_TRACK_WIDTH_M,
    ds_m: float = 0.01,
    detrend: bool = True,
    lead_in_m: float = 0.0,
    fade_in_m: float = 1.0,
    extension: str = DEFAULT_EXTENSION,
    seed: int = DEFAULT_CONTINUATION_SEED,
) -> RoadProfile:
    """The measured Belgian block as a :class:`RoadProfile` of ``length_m`` [m].

    ``length_m`` None gives the measured length (10 m for the default file).
    ``lead_in_m`` prepends a flat approach; the block then fades in over
    ``fade_in_m`` (raised cosine on the elevation) so the car is not launched
    by a step at the start. ``extension`` "psd" | "stones" | "mirror" (module doc);
    ``seed`` is the continuation's random seed. Raises FileFormatError for a
    malformed file.
    """
    if not ds_m > 0:
        raise ModelInputError(f"belgian_block: ds_m = {ds_m!r}; expected a positive spacing [m]")
    if lead_in_m < 0 or fade_in_m < 0:
        raise ModelInputError(f"belgian_block: lead_in_m = {lead_in_m!r}, fade_in_m = {fade_in_m!r}; expected >= 0 [m]")
    if extension not in EXTENSIONS:
        raise ModelInputError(f"belgian_block: extension = {extension!r}; expected one of {list(EXTENSIONS)}")
    if length_m is None:  # the measured patch alone, as measured: nothing to extend or cut at a joint
        extension = "psd"
    band_half = max(JOINT_BAND_M, 0.5 * track_width_m) if extension == "stones" else None
    z_left, z_right, band, _u0, desc = read_crg_surface(path, track_width_m, ds_m, band_half)
    if detrend:
        z_left, z_right = _detrend(z_left), _detrend(z_right)
    measured_m = (z_left.size - 1) * ds_m
    block_m = measured_m if length_m is None else float(length_m) - lead_in_m
    if not block_m > ds_m:
        raise ModelInputError(
            f"belgian_block: length_m = {length_m!r} leaves {block_m:g} m after the lead-in; expected a longer road [m]"
        )
    n_block = int(round(block_m / ds_m)) + 1
    if extension == "mirror":
        zl, zr = mirror_extend(z_left, n_block), mirror_extend(z_right, n_block)
        how = f"mirror-repeat of {measured_m:g} m"
    elif extension == "stones":
        stones = stone_continuation(z_left, z_right, band, ds_m, n_block, seed=seed)
        zl, zr = stones.z_left_m, stones.z_right_m
        how = (
            f"measured {(stones.n_kept - 1) * ds_m:g} m, then its {stones.courses.joints.size - 1} courses "
            f"re-laid in random order with PSD-matched long waves (seed {seed})"
        )
    else:
        cont = psd_continuation(z_left, z_right, ds_m, n_block, seed=seed)
        zl, zr = cont.z_left_m, cont.z_right_m
        how = f"measured {measured_m:g} m, then PSD-matched continuation (seed {seed})"
    if lead_in_m > 0 or fade_in_m > 0:
        s = ds_m * np.arange(n_block)
        fade = np.where(s < fade_in_m, 0.5 - 0.5 * np.cos(np.pi * np.clip(s / max(fade_in_m, 1e-12), 0, 1)), 1.0)
        zl, zr = zl * fade, zr * fade
    n_lead = int(round(lead_in_m / ds_m))
    zl = np.concatenate([np.zeros(n_lead), zl])
    zr = np.concatenate([np.zeros(n_lead), zr])
    if not np.all(np.isfinite(zl)) or not np.all(np.isfinite(zr)):  # pragma: no cover - defensive
        raise DataError("belgian_block: non-finite elevation after extension")
    prov = (
        f"{desc}; detrend={detrend}; {how} to "
        f"{(zl.size - 1) * ds_m:g} m; lead-in {lead_in_m:g} m, fade-in {fade_in_m:g} m"
    )
    return RoadProfile(ds_m, zl, zr, "belgian_block", prov, 0.0, track_width_m)
