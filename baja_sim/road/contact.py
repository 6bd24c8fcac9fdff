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
"""

from __future__ import annotations

from collections.abc import Mapping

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
