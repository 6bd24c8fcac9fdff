"""Two-track road profile on a uniform distance grid, and the flat road."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError

#: Lateral distance between the wheel tracks: seed Ch. 4.4.2 (bumps 1.35 m apart = track width).
DEFAULT_TRACK_WIDTH_M = 1.35
LEFT, RIGHT = 0, 1
#: How a tyre meets the road (preprocessing before the kernel, see baja_sim.road.contact).
#: Default tandem cam: on 1 cm cobbles a rigid disc touches one cobble edge at a time
#: (kinks in the effective profile, tyre force peaks of 9-13 kN on the Belgian block);
#: a flexible tyre averages over its ~0.14 m contact length (peaks 6-8 kN).
CONTACTS = ("rigid_disc", "tandem_cam")
DEFAULT_CONTACT = "tandem_cam"


@dataclass(frozen=True, eq=False)  # arrays: identity comparison, hashable
class RoadProfile:
    """Elevation of the left and right wheel tracks vs distance along the path.

    Sample i lies at s = s0_m + i * ds_m [m]; z is up positive [m]. Outside
    the sampled range :meth:`height` holds the end values (no extrapolation).
    Arrays are stored read-only, float64, C-contiguous. ``contact`` names the
    tyre-contact preprocessing a simulator applies before sampling the road
    under a wheel (one of CONTACTS; see :mod:`baja_sim.road.contact`).
    """

    ds_m: float
    z_left_m: np.ndarray
    z_right_m: np.ndarray
    name: str
    provenance: str
    s0_m: float = 0.0
    track_width_m: float = DEFAULT_TRACK_WIDTH_M
    contact: str = DEFAULT_CONTACT

    def __post_init__(self) -> None:
        if self.contact not in CONTACTS:
            raise ModelInputError(f"RoadProfile: contact = {self.contact!r}; expected one of {list(CONTACTS)}")
        if not (isinstance(self.ds_m, (int, float)) and np.isfinite(self.ds_m) and self.ds_m > 0):
            raise ModelInputError(f"RoadProfile: ds_m = {self.ds_m!r}; expected a positive spacing [m]")
        if not (np.isfinite(self.track_width_m) and self.track_width_m > 0):
            raise ModelInputError(f"RoadProfile: track_width_m = {self.track_width_m!r}; expected a positive width [m]")
        arrays = []
        for label in ("z_left_m", "z_right_m"):
            z = np.ascontiguousarray(getattr(self, label), dtype=np.float64)
            if z.ndim != 1 or z.size < 2:
                raise ModelInputError(f"RoadProfile: {label} has shape {z.shape}; expected a 1-D array of >= 2 samples")
            if not np.all(np.isfinite(z)):
                raise ModelInputError(f"RoadProfile: {label} contains NaN or inf; expected finite elevations [m]")
            z = z.copy()
            z.setflags(write=False)
            arrays.append(z)
        if arrays[0].shape != arrays[1].shape:
            raise ModelInputError(
                f"RoadProfile: z_left_m has {arrays[0].size} samples, z_right_m {arrays[1].size}; "
                "expected equal lengths"
            )
        object.__setattr__(self, "z_left_m", arrays[0])
        object.__setattr__(self, "z_right_m", arrays[1])
        object.__setattr__(self, "ds_m", float(self.ds_m))
        object.__setattr__(self, "s0_m", float(self.s0_m))

    @property
    def n_samples(self) -> int:
        return int(self.z_left_m.size)

    @property
    def length_m(self) -> float:
        """Distance covered by the samples [m]."""
        return (self.n_samples - 1) * self.ds_m

    @property
    def s_m(self) -> np.ndarray:
        """Distance of every sample [m]."""
        return self.s0_m + self.ds_m * np.arange(self.n_samples)

    def track(self, track: int) -> np.ndarray:
        if track == LEFT:
            return self.z_left_m
        if track == RIGHT:
            return self.z_right_m
        raise ModelInputError(f"RoadProfile.track: track = {track!r}; expected LEFT (0) or RIGHT (1)")

    def height(self, s_m, track: int):
        """Elevation [m] of ``track`` at distance(s) ``s_m`` [m], linear interpolation."""
        z = self.track(track)
        s = np.asarray(s_m, dtype=np.float64)
        x = (s - self.s0_m) / self.ds_m
        i = np.clip(np.floor(x), 0, self.n_samples - 2).astype(np.int64)
        w = np.clip(x - i, 0.0, 1.0)
        out = z[i] * (1.0 - w) + z[i + 1] * w
        return float(out) if out.ndim == 0 else out

    def heights(self, s_m) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) elevations at ``s_m`` [m]."""
        return self.height(s_m, LEFT), self.height(s_m, RIGHT)

    def stacked(self) -> np.ndarray:
        """(2, N) array [left, right] for jitted lookups (see :func:`height_kernel`)."""
        return np.ascontiguousarray(np.vstack([self.z_left_m, self.z_right_m]))


def height_at(z: np.ndarray, s0_m: float, ds_m: float, s_m: float) -> float:
    """Scalar linear interpolation on one track, clamped at the ends.

    Pure-Python twin of :func:`baja_sim.road.kernels.height_kernel` (numba).
    """
    x = (s_m - s0_m) / ds_m
    n = z.size
    if x <= 0.0:
        return float(z[0])
    if x >= n - 1:
        return float(z[n - 1])
    i = int(x)
    w = x - i
    return float(z[i] * (1.0 - w) + z[i + 1] * w)


def flat_road(length_m: float = 100.0, ds_m: float = 0.01, track_width_m: float = DEFAULT_TRACK_WIDTH_M) -> RoadProfile:
    """A level road of ``length_m`` [m] (z = 0 on both tracks)."""
    if not length_m > ds_m:
        raise ModelInputError(f"flat_road: length_m = {length_m!r}; expected > ds_m = {ds_m!r} [m]")
    n = int(round(length_m / ds_m)) + 1
    z = np.zeros(n)
    return RoadProfile(ds_m, z, z, "flat", f"flat road, {length_m:g} m", 0.0, track_width_m)
