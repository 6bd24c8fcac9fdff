"""Discrete bumps on one or both tracks (bump test, seed Ch. 4.4.2).

The seed drives straight over "two parallel bumps 1.35 m apart" (one under
each wheel track) but gives no bump geometry. Assumed default: a haversine
(1 - cos) bump 75 mm high and 0.5 m long at 10 m on both tracks, a typical
Baja-scale obstacle (a log/speed-bump size the 0.18 m suspension stroke can
absorb), placed after 10 m of flat road so the car settles first.

Shapes, with x = (s - start) / length in [0, 1]:
- ``haversine``: h (1 - cos 2 pi x) / 2 (smooth rise and fall);
- ``trapezoid``: linear ramps over ``ramp_fraction`` of the length each side,
  flat top between;
- ``triangle``: linear up to the middle, linear down;
- ``rectangle``: sharp edges (a kerb-like block; use with :func:`envelope`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.profile import DEFAULT_TRACK_WIDTH_M, RoadProfile

SHAPES = ("haversine", "trapezoid", "triangle", "rectangle")
DEFAULT_BUMP_HEIGHT_M = 0.075
DEFAULT_BUMP_LENGTH_M = 0.5
DEFAULT_BUMP_POSITION_M = 10.0


def bump_shape(x: np.ndarray, shape: str, ramp_fraction: float = 0.25) -> np.ndarray:
    """Unit-height bump profile at normalised position x (0 outside [0, 1])."""
    x = np.asarray(x, dtype=np.float64)
    inside = (x >= 0.0) & (x <= 1.0)
    if shape == "haversine":
        y = 0.5 * (1.0 - np.cos(2.0 * np.pi * x))
    elif shape == "trapezoid":
        if not 0.0 < ramp_fraction <= 0.5:
            raise ModelInputError(f"bump_shape: ramp_fraction = {ramp_fraction!r}; expected 0 < f <= 0.5")
        y = np.minimum(1.0, np.minimum(x, 1.0 - x) / ramp_fraction)
    elif shape == "triangle":
        y = 1.0 - np.abs(2.0 * x - 1.0)
    elif shape == "rectangle":
        y = np.ones_like(x)
        inside = (x >= 0.0) & (x < 1.0)
    else:
        raise ModelInputError(f"bump_shape: shape {shape!r}; expected one of {list(SHAPES)}")
    return np.where(inside, y, 0.0)


def bump_road(
    height_m: float = DEFAULT_BUMP_HEIGHT_M,
    length_m: float = DEFAULT_BUMP_LENGTH_M,
    shape: str = "haversine",
    positions_m: Sequence[float] = (DEFAULT_BUMP_POSITION_M,),
    road_length_m: float = 30.0,
    ds_m: float = 0.005,
    tracks: str = "both",
    track_width_m: float = DEFAULT_TRACK_WIDTH_M,
    ramp_fraction: float = 0.25,
) -> RoadProfile:
    """Flat road with bumps starting at ``positions_m`` [m] on ``tracks`` ('both'|'left'|'right').

    ``height_m`` may be negative (a pothole). Bumps may not overlap the road ends.
    """
    if tracks not in ("both", "left", "right"):
        raise ModelInputError(f"bump_road: tracks = {tracks!r}; expected 'both', 'left' or 'right'")
    if not (length_m > 0 and ds_m > 0 and road_length_m > 0):
        raise ModelInputError(
            f"bump_road: length_m = {length_m!r}, ds_m = {ds_m!r}, road_length_m = {road_length_m!r}; "
            "expected positive values [m]"
        )
    if not np.isfinite(height_m) or abs(height_m) > 1.0:
        raise ModelInputError(f"bump_road: height_m = {height_m!r}; expected |h| <= 1 m")
    n = int(round(road_length_m / ds_m)) + 1
    s = ds_m * np.arange(n)
    z = np.zeros(n)
    for p in positions_m:
        if not (0.0 <= p and p + length_m <= road_length_m):
            raise ModelInputError(
                f"bump_road: bump at {p!r} m of length {length_m!r} m does not fit on a {road_length_m!r} m road"
            )
        z = z + height_m * bump_shape((s - p) / length_m, shape, ramp_fraction)
    zero = np.zeros(n)
    zl = z if tracks in ("both", "left") else zero
    zr = z if tracks in ("both", "right") else zero
    prov = (
        f"{shape} bump(s) {height_m * 1e3:g} mm x {length_m:g} m at {list(positions_m)} m on "
        f"{tracks} track(s) (assumed geometry; seed Ch. 4.4.2 gives only the 1.35 m spacing)"
    )
    return RoadProfile(ds_m, zl, zr, "bump", prov, 0.0, track_width_m)
