"""Tyre-radius envelope: the profile a rigid disc's centre follows.

A point follower drops into every narrow dip and climbs every sharp edge
vertically; a tyre of radius R touches a sharp bump edge ahead of its centre
and bridges gaps narrower than its footprint. The rigid-disc envelope
captures that geometric filtering::

    z_eff(s) = max_{|u| <= R} [ z(s + u) + sqrt(R^2 - u^2) ] - R

i.e. the height of the centre of a disc resting on the profile, minus R, so
that z_eff = z on a flat or gently curved road (curvature below 1/R). It is
evaluated on the profile's own grid (u = j ds, |j| <= R/ds; beyond the ends
the end values are held). The tyre's own deflection is not part of it: the
vehicle model applies its vertical stiffness to (z_eff - (centre - R)).
"""

from __future__ import annotations

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.profile import RoadProfile


def envelope_track(z: np.ndarray, ds_m: float, radius_m: float) -> np.ndarray:
    """Rigid-disc envelope of one track (see module doc)."""
    if not radius_m > 0:
        raise ModelInputError(f"envelope: radius_m = {radius_m!r}; expected a positive tyre radius [m]")
    z = np.asarray(z, dtype=np.float64)
    m = int(np.floor(radius_m / ds_m + 1e-9))
    padded = np.concatenate([np.full(m, z[0]), z, np.full(m, z[-1])])
    n = z.size
    out = np.full(n, -np.inf)
    for j in range(-m, m + 1):
        lift = np.sqrt(max(radius_m**2 - (j * ds_m) ** 2, 0.0)) - radius_m
        np.maximum(out, padded[m + j : m + j + n] + lift, out=out)
    return out


def envelope(profile: RoadProfile, radius_m: float) -> RoadProfile:
    """Effective two-track profile for a tyre of (unloaded) radius ``radius_m`` [m]."""
    zl = envelope_track(profile.z_left_m, profile.ds_m, radius_m)
    zr = envelope_track(profile.z_right_m, profile.ds_m, radius_m)
    return RoadProfile(
        profile.ds_m,
        zl,
        zr,
        profile.name,
        f"{profile.provenance}; rigid-disc envelope R = {radius_m:g} m",
        profile.s0_m,
        profile.track_width_m,
        profile.contact,
    )
