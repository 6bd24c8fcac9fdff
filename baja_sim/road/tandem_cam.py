"""Flexible-tyre effective road: the tandem-cam enveloping model (Schmeitz type).

A rigid disc (:mod:`baja_sim.road.envelope`) touches the road at one point:
its effective profile follows every cobble edge with the disc's curvature
and has kinks wherever the touching point jumps. A real tyre envelops an
obstacle over its contact length: the effective height rises earlier and
more gently, and short unevenness is averaged out. The tandem-cam model
(Schmeitz 2004, "A semi-empirical three-dimensional model of the pneumatic
tyre rolling over arbitrarily uneven road surfaces", TU Delft; the
enveloping model of MF-Swift, Pacejka "Tire and Vehicle Dynamics" ch. 10)
represents that with two elliptical cams, a distance l_s apart, sliding over
the road:

- cam shape: super-ellipse (|u|/a_e)^c_e + (|y|/b_e)^c_e = 1; its lower
  boundary lies c(u) = b_e (1 - (1 - |u/a_e|^c_e)^(1/c_e)) above its lowest
  point, for |u| <= a_e;
- cam height at x (height of its lowest point resting on the road)::

      h(x) = max_{|u| <= a_e} [ z(x + u) - c(u) ]

- effective height and slope of the tyre at x (wheel-centre distance)::

      w(x)    = (h(x - l_s/2) + h(x + l_s/2)) / 2
      beta(x) = (h(x + l_s/2) - h(x - l_s/2)) / l_s

With a_e = b_e = R, c_e = 2 and l_s = 0 this is the rigid-disc envelope
exactly. On a smooth road the cams follow the surface (h = z up to
O(a_e slope^2)), so a sine of wavelength lambda comes out scaled by
cos(pi l_s / lambda): long waves pass unchanged, waves near 2 l_s cancel.

The kernel reads heights only and takes the slope as d w / ds of the
interpolated heights (``slope_kernel``); ``beta`` is returned beside ``w``
for models that tilt the tyre force with the effective slope.

Per axle: the cams' size scales with the unloaded radius (a_e = ELLIPS_LENGTH R,
b_e = ELLIPS_HEIGHT R) and their spacing with the static contact length at the
axle's static tyre load (l_s = ELLIPS_SHIFT 2a(Fz)), so a front axle carrying
880 N per tyre and a rear carrying 590 N (config/vehicle.yaml) get cams 0.121 m
and 0.100 m apart (:func:`baja_sim.road.contact.wheel_roads`, one effective
track per wheel). The load is the static one: the spacing does not follow the
dynamic load during a run.

Not modelled: ELLIPS_MAX_STEP (the limit on the step height the cams'
basic functions are tuned for) and ENV_C1 / ENV_C2 (height attenuation with
load).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_control.errors import ModelInputError
from baja_control.params import Params, param
from baja_sim.road.profile import RoadProfile

_SWIFT = (
    "assumed: MF-Swift default .tir [CONTACT_PATCH] value; config/baja_razr.tir "
    "(PAC89, seed Appendix B) has no enveloping parameters"
)
_TIR = "config/baja_razr.tir [DIMENSION] UNLOADED_RADIUS (seed Appendix B)"


@dataclass(frozen=True)
class TandemCamParams(Params):
    """Tandem-cam enveloping parameters (see module doc); lengths in m."""

    unloaded_radius_m: float = param(0.267, unit="m", lo=0.05, hi=2.0, source=_TIR + ": 267 mm")
    ellips_length: float = param(1.0, unit="1", lo=0.1, hi=3.0, source="ELLIPS_LENGTH, a_e / R; " + _SWIFT + " (1.0)")
    ellips_height: float = param(1.0, unit="1", lo=0.1, hi=3.0, source="ELLIPS_HEIGHT, b_e / R; " + _SWIFT + " (1.0)")
    ellips_order: float = param(1.8, unit="1", lo=1.0, hi=10.0, source="ELLIPS_ORDER, c_e; " + _SWIFT + " (1.8)")
    ellips_shift: float = param(
        0.8,
        unit="1",
        lo=0.0,
        hi=2.0,
        source="ELLIPS_SHIFT, l_s / (static contact length 2a); "
        + _SWIFT
        + " (0.8); reading it as a fraction of 2a is an assumption",
    )
    contact_length_m: float = param(
        0.14,
        unit="m",
        lo=0.0,
        hi=1.0,
        source="static contact length 2a = 2 sqrt(2 R rho - rho^2), rho = Fz_static / k_z: derived, "
        "see tandem_cam_params(); default for Fz = 735 N (car mean), k_z = 80 N/mm",
    )

    @property
    def semi_length_m(self) -> float:
        """a_e [m]."""
        return self.ellips_length * self.unloaded_radius_m

    @property
    def semi_height_m(self) -> float:
        """b_e [m]."""
        return self.ellips_height * self.unloaded_radius_m

    @property
    def cam_spacing_m(self) -> float:
        """l_s [m]."""
        return self.ellips_shift * self.contact_length_m


def static_contact_length(radius_m: float, stiffness_npm: float, load_n: float) -> float:
    """Geometric contact length 2 sqrt(2 R rho - rho^2) [m] of a tyre pressed rho = Fz/k_z."""
    if not (radius_m > 0 and stiffness_npm > 0 and load_n >= 0):
        raise ModelInputError(
            f"static_contact_length: radius_m = {radius_m!r}, stiffness_npm = {stiffness_npm!r}, "
            f"load_n = {load_n!r}; expected R > 0, k_z > 0, Fz >= 0"
        )
    rho = min(load_n / stiffness_npm, radius_m)
    return 2.0 * math.sqrt(max(2.0 * radius_m * rho - rho * rho, 0.0))


#: [CONTACT_PATCH] keys of an MF-Swift .tir file -> TandemCamParams fields.
_TIR_KEYS = {
    "ELLIPS_SHIFT": "ellips_shift",
    "ELLIPS_LENGTH": "ellips_length",
    "ELLIPS_HEIGHT": "ellips_height",
    "ELLIPS_ORDER": "ellips_order",
}


def contact_patch_from_tir(path) -> dict[str, float]:
    """The enveloping parameters a .tir file gives in [CONTACT_PATCH] (MF-Swift), as
    TandemCamParams fields; {} when it has none (PAC89 files, config/baja_razr.tir).

    FileFormatError (file:line, key) for an unreadable file or a non-numeric or
    out-of-range value.
    """
    from pathlib import Path

    from baja_control.errors import ConfigError, FileFormatError
    from baja_control.infile import read_regular_text
    from baja_sim.tyre.tir import parse_tir_text

    p = Path(path)
    text = read_regular_text(p, "tyre property file", origin=str(p), errors="replace")  # no FIFO, device, folder
    sec = parse_tir_text(text, str(p)).get("CONTACT_PATCH")
    out: dict[str, float] = {}
    if sec is None:
        return out
    for key, name in _TIR_KEYS.items():
        entry = sec.keys.get(key)
        if entry is None:
            continue
        if not isinstance(entry.value, float):
            raise FileFormatError(
                f"{p}:{entry.line}: [CONTACT_PATCH] key {key!r}: value {entry.value!r}; expected a number"
            )
        try:
            TandemCamParams(**{name: entry.value})
        except ConfigError as exc:
            raise FileFormatError(f"{p}:{entry.line}: [CONTACT_PATCH] key {key!r}: {exc}") from None
        out[name] = entry.value
    return out


def tandem_cam_params(tir, static_load_n: float, **overrides) -> TandemCamParams:
    """Parameters for a tyre of :class:`~baja_sim.tyre.tir.TirProperties` ``tir`` at ``static_load_n`` [N]:
    radius and vertical stiffness from the file, ELLIPS_* from its [CONTACT_PATCH] where it has
    one (else the defaults), then ``overrides``."""
    from pathlib import Path

    r0 = float(tir.unloaded_radius_m)
    two_a = static_contact_length(r0, float(tir.vertical_stiffness_npm), float(static_load_n))
    from_file = contact_patch_from_tir(tir.source_file) if tir.source_file and Path(tir.source_file).is_file() else {}
    return TandemCamParams(unloaded_radius_m=r0, contact_length_m=two_a, **from_file).replace(**overrides)


def cam_lowering(u_m: np.ndarray, a_m: float, b_m: float, order: float) -> np.ndarray:
    """c(u) [m]: height of the cam boundary above its lowest point at offset u (|u| <= a)."""
    x = np.clip(np.abs(np.asarray(u_m, dtype=np.float64)) / a_m, 0.0, 1.0)
    return b_m * (1.0 - (1.0 - x**order) ** (1.0 / order))


def cam_height_track(z: np.ndarray, ds_m: float, a_m: float, b_m: float, order: float) -> np.ndarray:
    """h(x) on the track's grid: one cam resting on the road (ends held beyond the record)."""
    if not (a_m > 0 and b_m > 0 and order >= 1.0):
        raise ModelInputError(
            f"cam_height_track: a = {a_m!r} m, b = {b_m!r} m, order = {order!r}; expected a, b > 0, order >= 1"
        )
    z = np.asarray(z, dtype=np.float64)
    m = int(np.floor(a_m / ds_m + 1e-9))
    padded = np.concatenate([np.full(m, z[0]), z, np.full(m, z[-1])])
    n = z.size
    out = np.full(n, -np.inf)
    lowering = cam_lowering(ds_m * np.arange(-m, m + 1), a_m, b_m, order)
    for j in range(-m, m + 1):
        np.maximum(out, padded[m + j : m + j + n] - lowering[j + m], out=out)
    return out


def tandem_cam_track(z: np.ndarray, ds_m: float, p: TandemCamParams) -> tuple[np.ndarray, np.ndarray]:
    """(w, beta): effective height [m] and effective slope [1] of one track (module doc)."""
    h = cam_height_track(z, ds_m, p.semi_length_m, p.semi_height_m, p.ellips_order)
    half = 0.5 * p.cam_spacing_m
    if half == 0.0:
        dh = np.gradient(h, ds_m) if h.size > 1 else np.zeros_like(h)
        return h, dh
    x = ds_m * np.arange(h.size)
    rear = np.interp(x - half, x, h)  # np.interp holds the end values outside
    front = np.interp(x + half, x, h)
    return 0.5 * (rear + front), (front - rear) / p.cam_spacing_m


def tandem_cam(profile: RoadProfile, p: TandemCamParams) -> RoadProfile:
    """Effective two-track profile (heights w) of ``profile`` for tandem-cam tyres ``p``."""
    zl, _ = tandem_cam_track(profile.z_left_m, profile.ds_m, p)
    zr, _ = tandem_cam_track(profile.z_right_m, profile.ds_m, p)
    return RoadProfile(
        profile.ds_m,
        zl,
        zr,
        profile.name,
        f"{profile.provenance}; tandem-cam envelope R = {p.unloaded_radius_m:g} m, "
        f"a_e = {p.semi_length_m:.4g} m, b_e = {p.semi_height_m:.4g} m, c_e = {p.ellips_order:g}, "
        f"l_s = {p.cam_spacing_m:.4g} m",
        profile.s0_m,
        profile.track_width_m,
        profile.contact,
    )
