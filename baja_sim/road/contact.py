"""The road a tyre's centre sees: the chosen contact preprocessing of a RoadProfile.

The vehicle kernel samples one (2, N) height array per run at the wheel-centre
distance (``height_kernel`` / ``slope_kernel``); what the tyre does with
the unevenness between is decided here, once, before the run:

- ``"rigid_disc"``: :func:`baja_sim.road.envelope.envelope`, the contact height
  of a rigid disc of the unloaded radius (single touching point; kinks where
  it jumps from one cobble to the next);
- ``"tandem_cam"``: :func:`baja_sim.road.tandem_cam.tandem_cam`, two elliptical
  cams over the static contact length (a flexible tyre's enveloping and
  contact-patch averaging).

Both are evaluated on the profile's own grid and returned as a RoadProfile.

The tandem cams depend on the tyre's load (their spacing is a fraction of the
static contact length), so the front and rear axles of a car with unequal axle
loads see different effective roads: :func:`wheel_roads` gives one track per
wheel, (4, N) in the corner order [FL, FR, RL, RR], from each axle's static
load; the vehicle kernel reads row i for corner i of a (4, N) road (row i % 2 of
a (2, N) one).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from baja_control.errors import ModelInputError
from baja_sim.road.profile import CONTACTS, RoadProfile


def effective_profile(
    profile: RoadProfile,
    radius_m: float,
    vertical_stiffness_npm: float,
    static_load_n: float,
    contact: str | None = None,
    cam_overrides: Mapping[str, float] | None = None,
) -> RoadProfile:
    """``profile`` as seen by tyres of unloaded radius ``radius_m`` [m], vertical stiffness
    ``vertical_stiffness_npm`` [N/m] at ``static_load_n`` [N] (tandem cam: the contact length);
    ``contact`` defaults to ``profile.contact``; ``cam_overrides`` are TandemCamParams fields
    (e.g. a .tir file's [CONTACT_PATCH], :func:`baja_sim.road.tandem_cam.contact_patch_from_tir`)."""
    how = profile.contact if contact is None else contact
    if how == "rigid_disc":
        from baja_sim.road.envelope import envelope

        return envelope(profile, radius_m)
    if how == "tandem_cam":
        from baja_sim.road.tandem_cam import TandemCamParams, static_contact_length, tandem_cam

        params = TandemCamParams(
            unloaded_radius_m=float(radius_m),
            contact_length_m=static_contact_length(
                float(radius_m), float(vertical_stiffness_npm), float(static_load_n)
            ),
            **dict(cam_overrides or {}),
        )
        return tandem_cam(profile, params)
    raise ModelInputError(f"effective_profile: contact = {how!r}; expected one of {list(CONTACTS)}")


def wheel_roads(
    profile: RoadProfile,
    radius_m: float,
    vertical_stiffness_npm: float,
    axle_loads_n: Sequence[float],
    contact: str | None = None,
    cam_overrides: Mapping[str, float] | None = None,
) -> np.ndarray:
    """(4, N) effective heights [m] of ``profile`` under each wheel, rows [FL, FR, RL, RR]:
    the left and right tracks of :func:`effective_profile` for the front axle's static tyre
    load ``axle_loads_n[0]`` [N per tyre] and the rear's ``axle_loads_n[1]`` (tandem cam: the
    cam spacing is ELLIPS_SHIFT x the static contact length at that load; the rigid disc
    does not depend on the load). Equal loads give equal front and rear rows."""
    loads = [float(x) for x in axle_loads_n]
    if len(loads) != 2 or not all(np.isfinite(x) and x >= 0 for x in loads):
        raise ModelInputError(
            f"wheel_roads: axle_loads_n = {list(axle_loads_n)!r}; expected (front, rear) static tyre loads >= 0 [N]"
        )
    how = profile.contact if contact is None else contact
    front = effective_profile(profile, radius_m, vertical_stiffness_npm, loads[0], how, cam_overrides)
    if how == "rigid_disc" or loads[1] == loads[0]:
        rear = front
    else:
        rear = effective_profile(profile, radius_m, vertical_stiffness_npm, loads[1], how, cam_overrides)
    return np.ascontiguousarray(np.vstack([front.stacked(), rear.stacked()]))
