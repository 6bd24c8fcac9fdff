"""Build a road from a short command-line spec.

Grammar: ``NAME[:OPTION[,OPTION...]]``

- NAME ``flat`` | ``belgian_block`` | ``iso8608`` (first option: the class A..H) | ``bump``;
- ``mirror`` | ``psd`` | ``stones``: how the measured Belgian block is extended beyond its
  10 m (belgian_block only; see :mod:`baja_sim.road.crg`), default
  :data:`baja_sim.road.crg.DEFAULT_EXTENSION`;
- ``rigid_disc`` | ``tandem_cam``: the tyre-contact preprocessing the vehicle
  simulator applies (any road; see :mod:`baja_sim.road.contact`), default
  :data:`baja_sim.road.profile.DEFAULT_CONTACT`. Simulators that take the
  road under the wheel as it is (the quarter car) ignore it.

Examples: ``belgian_block``, ``belgian_block:stones,tandem_cam``, ``iso8608:C``,
``iso8608:D,tandem_cam``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from baja_control.errors import ModelInputError
from baja_control.names import ROADS, Road
from baja_sim.road.profile import CONTACTS, DEFAULT_CONTACT, RoadProfile, flat_road

ROAD_SPECS = (
    "flat",
    "belgian_block[:mirror|psd|stones][,rigid_disc|tandem_cam]",
    "iso8608:A..H[,rigid_disc|tandem_cam]",
    "bump[:rigid_disc|tandem_cam]",
)
_BELGIAN = ("belgian_block", "belgian", "belgian_paving")


@dataclass(frozen=True)
class RoadSpec:
    """A parsed road spec: base road, its class (iso8608), extension and contact."""

    name: str
    road_class: str = ""
    extension: str = ""  # "" = the road's default
    contact: str = DEFAULT_CONTACT


def parse_road_spec(spec: str) -> RoadSpec:
    """Parse ``spec`` (module doc); ModelInputError naming the spec and the bad part."""
    from baja_sim.road.crg import DEFAULT_EXTENSION, EXTENSIONS

    text = str(spec).strip().lower()
    name, _, rest = text.partition(":")
    opts = [o.strip() for o in rest.split(",")] if rest else []
    if any(not o for o in opts):
        raise ModelInputError(f"road spec {spec!r}: empty option; expected one of {list(ROAD_SPECS)}")
    out = RoadSpec(name="belgian_block" if name in _BELGIAN else name)
    if out.name == Road.ISO8608:
        if not opts or len(opts[0]) != 1 or opts[0].upper() not in "ABCDEFGH":
            raise ModelInputError(f"road spec {spec!r}: ISO 8608 class missing or unknown; expected iso8608:A..H")
        out = replace(out, road_class=opts.pop(0).upper())
    elif out.name not in ROADS:
        raise ModelInputError(f"road spec {spec!r}; expected one of {list(ROAD_SPECS)}")
    if out.name == Road.BELGIAN_BLOCK:
        out = replace(out, extension=DEFAULT_EXTENSION)
    for o in opts:
        if o in CONTACTS:
            out = replace(out, contact=o)
        elif o in EXTENSIONS and out.name == Road.BELGIAN_BLOCK:
            out = replace(out, extension=o)
        else:
            allowed = list(CONTACTS) + (list(EXTENSIONS) if out.name == Road.BELGIAN_BLOCK else [])
            raise ModelInputError(f"road spec {spec!r}: option {o!r}; expected one of {allowed}")
    return out


def canonical_road_spec(spec: str) -> str:
    """``spec`` with every default spelled out (e.g. ``belgian_block:psd,tandem_cam``), so a
    stored result names the road it was computed on even after a default changes."""
    rs = parse_road_spec(spec)
    opts = [o for o in (rs.road_class, rs.extension, rs.contact) if o]
    return f"{rs.name}:{','.join(opts)}"


def road_from_spec(spec: str, length_m: float, seed: int | None = 0, ds_m: float = 0.01) -> RoadProfile:
    """Road named by ``spec`` covering at least ``length_m`` [m] (see ROAD_SPECS).

    ``seed`` drives the random roads: the ISO 8608 synthesis and the Belgian
    block's continuations (None there means the continuations' default seed).
    """
    rs = parse_road_spec(spec)
    if rs.name == Road.FLAT:
        road = flat_road(length_m, ds_m)
    elif rs.name == Road.BELGIAN_BLOCK:
        from baja_sim.road.continuation import DEFAULT_CONTINUATION_SEED
        from baja_sim.road.crg import belgian_block

        road = belgian_block(
            length_m, ds_m=ds_m, extension=rs.extension, seed=DEFAULT_CONTINUATION_SEED if seed is None else int(seed)
        )
    elif rs.name == Road.ISO8608:
        from baja_sim.road.iso8608 import iso8608_road

        road = iso8608_road(rs.road_class, length_m, seed=seed, ds_m=ds_m)
    else:
        from baja_sim.road.bumps import bump_road

        road = bump_road(road_length_m=max(length_m, 12.0), ds_m=min(ds_m, 0.005))
    return replace(road, contact=rs.contact) if rs.contact != road.contact else road
