"""Roads as two tracks (elevation vs distance along the path) for the simulators.

Public API (SI units; s is distance along the road [m], z elevation, up positive [m])::

    from baja_sim.road import (RoadProfile, LEFT, RIGHT, DEFAULT_TRACK_WIDTH_M,
                               flat_road, belgian_block, iso8608_road,
                               bump_road, envelope, road_from_spec)

    @dataclass(frozen=True)
    class RoadProfile:
        ds_m: float                 # uniform spacing [m]
        z_left_m: np.ndarray        # (N,) left-track elevation at s = s0_m + i*ds_m [m]
        z_right_m: np.ndarray       # (N,) right-track elevation [m]
        name: str
        provenance: str             # how it was made (file, seed, parameters)
        s0_m: float = 0.0           # distance of sample 0 [m]
        track_width_m: float = 1.35 # lateral distance between the tracks [m]
        contact: str = "tandem_cam" # tyre-contact preprocessing: "tandem_cam" | "rigid_disc"
        length_m -> float           # property: (N-1)*ds_m
        height(s_m, track: int) -> np.ndarray | float   # linear interp., clamped at the ends
        heights(s_m) -> (z_left, z_right)
        stacked() -> np.ndarray     # (2, N) [left, right] float64, C-contiguous for numba
    LEFT = 0, RIGHT = 1

    flat_road(length_m: float = 100.0, ds_m: float = 0.01, track_width_m=1.35) -> RoadProfile
    belgian_block(length_m: float | None = None, *, path=DEFAULT_CRG_PATH,
                  track_width_m=1.35, ds_m=0.01, detrend=True, lead_in_m=0.0,
                  fade_in_m=1.0, extension="psd", seed=0) -> RoadProfile
        # measured OpenCRG surface read with pycrg, tracks at v = +-track_width/2,
        # kept as is and continued by a PSD-matched random road ("psd", continuation.py),
        # by its own courses of setts re-laid at random ("stones", cobbles.py)
        # or mirror-repeated ("mirror"); FileFormatError if malformed.
    iso8608_road(road_class: str = "C", length_m: float = 200.0, *, seed: int | None = 0,
                 ds_m: float = 0.01, track_width_m=1.35, n_min=0.011, n_max=2.83 (None: 0.25/ds),
                 waviness=2.0, rng: np.random.Generator | None = None) -> RoadProfile
        # random-phase cosines on the FFT grid (periodic with period length_m); the
        # right track has the isotropic-surface coherence rho(n) = x K1(x), x = 2 pi n b.
    bump_road(height_m=0.075, length_m=0.5, shape="haversine", positions_m=(10.0,),
              road_length_m=30.0, ds_m=0.005, tracks="both", track_width_m=1.35,
              ramp_fraction=0.25) -> RoadProfile
        # shapes "haversine" | "trapezoid" | "triangle" | "rectangle"; assumed geometry
    envelope(profile: RoadProfile, radius_m: float) -> RoadProfile
        # effective profile followed by the centre of a rigid disc of radius_m,
        # expressed as the contact height (centre height minus radius); one track:
        # baja_sim.road.envelope.envelope_track(z, ds_m, radius_m).
    baja_sim.road.tandem_cam.tandem_cam(profile, TandemCamParams) -> RoadProfile
        # flexible-tyre effective height (two elliptical cams, Schmeitz type); one track:
        # tandem_cam_track(z, ds_m, params) -> (height w, effective slope beta).
    baja_sim.road.contact.effective_profile(profile, radius_m, kz_npm, static_load_n)
        # the profile's contact model applied at one static tyre load.
    baja_sim.road.contact.wheel_roads(profile, radius_m, kz_npm, (front_n, rear_n)) -> (4, N)
        # one effective track per wheel [FL, FR, RL, RR] from each axle's static tyre
        # load (what the vehicle simulator samples).
    road_from_spec(spec: str, length_m: float, seed: int | None = 0, ds_m: float = 0.01) -> RoadProfile
        # "flat" | "belgian_block[:psd|stones|mirror]" | "iso8608:C" | "bump", each with an
        # optional ",tandem_cam" | ",rigid_disc" (spec.py; CLI helper). A road is
        # never extrapolated: beyond its end height() holds the last value, so
        # build it at least as long as the run (speed x duration + margin).

    from baja_sim.road.kernels import height_kernel, slope_kernel   # @njit(cache=True)
    z = height_kernel(track: float64[:], s0_m, ds_m, s_m)  # e.g. profile.stacked()[LEFT]
    dzds = slope_kernel(track, s0_m, ds_m, s_m)
    Tyre contact: build effective_profile(...) (tandem cam or rigid disc) once, then
    look it up with height_kernel at the wheel-centre distance.

    iso8608.psd_gd(n_cpm, road_class) -> Gd(n) [m^3]; iso8608.GD_N0[class] -> Gd(n0) [m^3]
    iso8608.elevation_variance(road_class, n_min, n_max) -> closed-form variance [m^2]
    spectrum.band_spectrum(z_left, z_right, ds_m) -> octave-band PSD levels and coherence
    spectrum.iso8608_fit(band_spectrum) -> ISO 8608 class, fitted Gd(n0)
"""

from baja_sim.road.bumps import bump_road
from baja_sim.road.crg import DEFAULT_CRG_PATH, belgian_block
from baja_sim.road.envelope import envelope
from baja_sim.road.iso8608 import iso8608_road
from baja_sim.road.profile import CONTACTS, DEFAULT_CONTACT, DEFAULT_TRACK_WIDTH_M, LEFT, RIGHT, RoadProfile, flat_road
from baja_sim.road.spec import road_from_spec

__all__ = [
    "DEFAULT_CRG_PATH",
    "DEFAULT_TRACK_WIDTH_M",
    "CONTACTS",
    "DEFAULT_CONTACT",
    "LEFT",
    "RIGHT",
    "RoadProfile",
    "flat_road",
    "belgian_block",
    "iso8608_road",
    "bump_road",
    "envelope",
    "road_from_spec",
]
