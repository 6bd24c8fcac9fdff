"""Channel map of a data logger's CSV export: column -> channel, unit, scale, offset, sign.

A map is a YAML file (see config/channels/seed_edaq.yaml)::

    channel_map:
      name: seed_edaq
      sample_rate_hz: 100.0          # nominal logger rate [Hz]
      max_gap_factor: 1.5            # a step > factor / rate is a gap (DataError)
      time: {column: Time, unit: s}
      columns:
        - {column: MRD_FL, channel: damper_stroke_fl, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
      ignore: [Spare_1]              # columns present in the file, deliberately not imported
      cvt_reduction_ratio: 8.0       # CVT secondary speed / rear axle speed [1] (optional)
      road: bump                     # road spec of the drive when known (optional)

Conversion of one cell ``raw`` to the channel's SI value::

    si = sign * factor(unit) * (scale * raw + offset)

``scale`` and ``offset`` turn the logged number into engineering units ``unit``
(e.g. a volt reading into mm); ``factor`` converts ``unit`` to SI (mm -> m,
g -> m/s^2 with g = 9.80665, deg/s -> rad/s, rpm -> rad/s, km/h -> m/s); ``sign``
(+1 or -1) flips a sensor mounted against the REP-103 / baja_msgs conventions
(x forward, y left, z up; damper stroke positive in EXTENSION; rack positive left).

Channels (the vocabulary, their SI unit and where they go) are listed in
:data:`CHANNELS`: the Table 4-2 channels of the seed's instrumentation (Ch. 4.4.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, brief, missing_file
from baja_control.safe_yaml import load_file

G0 = 9.80665  # standard gravity [m/s^2] (ISO 80000-3), the unit "g"

#: unit -> (SI unit, factor to SI)
UNITS: dict[str, tuple[str, float]] = {
    "m": ("m", 1.0),
    "cm": ("m", 1e-2),
    "mm": ("m", 1e-3),
    "m/s^2": ("m/s^2", 1.0),
    "g": ("m/s^2", G0),
    "rad/s": ("rad/s", 1.0),
    "deg/s": ("rad/s", math.pi / 180.0),
    "rpm": ("rad/s", 2.0 * math.pi / 60.0),
    "rad": ("rad", 1.0),
    "deg": ("rad", math.pi / 180.0),
    "m/s": ("m/s", 1.0),
    "km/h": ("m/s", 1.0 / 3.6),
    "s": ("s", 1.0),
    "ms": ("s", 1e-3),
}


@dataclass(frozen=True)
class Channel:
    """One channel of the vocabulary: SI unit, destination (SensorFrame field and index, or extra)."""

    name: str
    si_unit: str
    field: str  # SensorFrame field, or "extra" for channels without a sensor topic
    index: tuple[int, ...]  # position inside the field (() for a scalar)
    doc: str


def _build_channels() -> dict[str, Channel]:
    out: list[Channel] = []
    corners = ("fl", "fr", "rl", "rr")
    for i, c in enumerate(corners):
        out.append(
            Channel(
                f"damper_stroke_{c}", "m", "damper_pot_m", (i,), f"string pot at the {c.upper()} MR damper, extension +"
            )
        )
    out.append(Channel("steering_rack", "m", "rack_pot_m", (), "steering rack string pot, positive left"))
    for j, loc in enumerate(("front_middle", "rear_left", "rear_middle")):
        for k, ax in enumerate("xyz"):
            out.append(
                Channel(
                    f"body_accel_{loc}_{ax}",
                    "m/s^2",
                    "body_accel_mps2",
                    (j, k),
                    f"body accelerometer {loc}, {ax} (specific force, base_link)",
                )
            )
    for i, c in enumerate(corners):
        out.append(
            Channel(
                f"wheel_accel_{c}", "m/s^2", "wheel_accel_mps2", (i,), f"{c.upper()} upright, vertical specific force"
            )
        )
    for k, ax in enumerate(("roll", "pitch", "yaw")):
        out.append(Channel(f"gyro_{ax}_rate", "rad/s", "gyro_radps", (k,), f"roof gyroscope {ax} rate"))
    for k, ax in enumerate(("roll", "pitch", "yaw")):
        out.append(Channel(f"imu_{ax}", "rad", "imu_euler_rad", (k,), f"IMU {ax} angle (ZYX Euler)"))
    for k, ax in enumerate(("roll", "pitch", "yaw")):
        out.append(Channel(f"imu_{ax}_rate", "rad/s", "imu_rate_radps", (k,), f"IMU {ax} rate"))
    for k, ax in enumerate("xyz"):
        out.append(Channel(f"imu_accel_{ax}", "m/s^2", "imu_accel_mps2", (k,), f"IMU specific force {ax}"))
    out.append(Channel("body_height", "m", "extra", (), "laser: body height above ground [m]"))
    out.append(Channel("cvt_secondary_speed", "rad/s", "extra", (), "optical sensor: CVT secondary shaft speed"))
    out.append(Channel("vbox_speed", "m/s", "extra", (), "VBox: vehicle absolute speed"))
    return {c.name: c for c in out}


#: Every channel an import can carry, by name.
CHANNELS: dict[str, Channel] = _build_channels()
#: Channels without a sensor topic: carried on ``sensors/extra`` (see importer).
EXTRA_CHANNELS: tuple[str, ...] = tuple(n for n, c in CHANNELS.items() if c.field == "extra")
#: Largest magnitude a sample of each SensorFrame field (or extra channel) can have on the
#: car [SI unit], and why. Stated assumptions, each far beyond the sensor ranges of the
#: seed's instrumentation (Table 4-2) and the car's travel: a value beyond it is a
#: corrupt file, a wrong unit or an overflow, never a measurement.
PLAUSIBLE_BY_FIELD: dict[str, tuple[float, str]] = {
    "damper_pot_m": (0.5, "m: twice a Baja damper's whole stroke"),
    "rack_pot_m": (0.5, "m: several times the steering rack's travel"),
    "body_accel_mps2": (1000.0, "m/s^2: ~100 g, above the accelerometers' range"),
    "wheel_accel_mps2": (1000.0, "m/s^2: ~100 g, above the accelerometers' range"),
    "imu_accel_mps2": (1000.0, "m/s^2: ~100 g, above the IMU's range"),
    "gyro_radps": (100.0, "rad/s: ~5700 deg/s, above any gyroscope's range"),
    "imu_rate_radps": (100.0, "rad/s: ~5700 deg/s, above the IMU's range"),
    "imu_euler_rad": (1000.0, "rad: ~160 turns (an unwrapped yaw may exceed one turn)"),
    "body_height": (10.0, "m: the laser's range is below 1 m"),
    "cvt_secondary_speed": (2000.0, "rad/s: ~19000 rpm, above the CVT's speed"),
    "vbox_speed": (100.0, "m/s: 360 km/h"),
}
#: The same bound per channel of the vocabulary: (limit [SI unit], why).
PLAUSIBLE_ABS: dict[str, tuple[float, str]] = {
    n: PLAUSIBLE_BY_FIELD[c.field if c.field != "extra" else n] for n, c in CHANNELS.items()
}
#: The SensorFrame fields each sensor topic needs, complete.
TOPIC_FIELDS: dict[str, tuple[str, ...]] = {
    "sensors/suspension": ("damper_pot_m", "rack_pot_m"),
    "sensors/accelerometers": ("body_accel_mps2", "wheel_accel_mps2"),
    "imu/data": ("imu_euler_rad", "imu_rate_radps", "imu_accel_mps2"),
    "gyro/data": ("gyro_radps",),
}


@dataclass(frozen=True)
class ColumnSpec:
    column: str
    channel: str
    unit: str
    scale: float = 1.0
    offset: float = 0.0
    sign: int = 1

    @property
    def factor(self) -> float:
        """Multiplier from the raw cell to SI (offset apart): sign * factor(unit) * scale."""
        return self.sign * UNITS[self.unit][1] * self.scale

    def to_si(self, raw: Any) -> Any:
        return self.sign * UNITS[self.unit][1] * (self.scale * raw + self.offset)


@dataclass(frozen=True)
class ChannelMap:
    name: str
    sample_rate_hz: float
    max_gap_factor: float
    time: ColumnSpec
    columns: tuple[ColumnSpec, ...]
    ignore: tuple[str, ...] = ()
    cvt_reduction_ratio: float | None = None
    road: str | None = None
    description: str = ""

    def by_channel(self) -> dict[str, ColumnSpec]:
        return {c.channel: c for c in self.columns}

    def fields_present(self) -> set[str]:
        return {CHANNELS[c.channel].field for c in self.columns}


def _num(where: str, key: str, value: Any, lo: float, hi: float) -> float:
    # compared before float(): an int beyond the float range (10**400) is simply out of range
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (lo <= value <= hi):
        raise ConfigError(f"{where}: key '{key}': value {brief(value)}; expected a number in [{lo}, {hi}]")
    return float(value)


def _column(where: str, raw: Any, time: bool = False) -> ColumnSpec:
    if not isinstance(raw, dict):
        raise ConfigError(
            f"{where}: value {brief(raw)}; expected a mapping with column, channel, unit[, scale, offset, sign]"
        )
    allowed = {"column", "unit", "scale", "offset", "sign"} | (set() if time else {"channel"})
    unknown = set(raw) - allowed
    if unknown:
        raise ConfigError(f"{where}: unknown keys {brief(sorted(map(str, unknown)))}; expected only {sorted(allowed)}")
    column = raw.get("column")
    if not isinstance(column, str) or not column:
        raise ConfigError(f"{where}: key 'column': value {brief(column)}; expected a non-empty column name")
    channel = "time" if time else raw.get("channel")
    if not isinstance(channel, str) or (not time and channel not in CHANNELS):
        raise ConfigError(
            f"{where} (column {brief(column)}): key 'channel': value {brief(channel)}; "
            f"expected one of {sorted(CHANNELS)}"
        )
    unit = raw.get("unit")
    if not isinstance(unit, str) or unit not in UNITS:
        raise ConfigError(
            f"{where} (column {brief(column)}): key 'unit': value {brief(unit)}; expected one of {sorted(UNITS)}"
        )
    want = "s" if time else CHANNELS[channel].si_unit
    if UNITS[unit][0] != want:
        raise ConfigError(
            f"{where} (column {brief(column)}): key 'unit': value {brief(unit)} is a {UNITS[unit][0]} unit; "
            f"channel {brief(channel)} needs a {want} unit"
        )
    sign = raw.get("sign", 1)
    if sign not in (1, -1) or isinstance(sign, bool):
        raise ConfigError(f"{where} (column {brief(column)}): key 'sign': value {brief(sign)}; expected 1 or -1")
    scale = _num(f"{where} (column {brief(column)})", "scale", raw.get("scale", 1.0), -1e12, 1e12)
    if scale == 0.0:
        raise ConfigError(f"{where} (column {brief(column)}): key 'scale': value 0; expected a non-zero factor")
    offset = _num(f"{where} (column {brief(column)})", "offset", raw.get("offset", 0.0), -1e12, 1e12)
    if time and (sign != 1 or scale <= 0):
        raise ConfigError(f"{where}: the time column must have sign 1 and scale > 0")
    return ColumnSpec(column, channel, unit, scale, offset, int(sign))


def parse_channel_map(data: Any, where: str = "channel map") -> ChannelMap:
    """Validate the mapping under ``channel_map`` (see the module docstring)."""
    if not isinstance(data, dict) or not isinstance(data.get("channel_map"), dict):
        raise ConfigError(f"{where}: expected a top-level mapping 'channel_map:'")
    body = data["channel_map"]
    allowed = {
        "name",
        "description",
        "sample_rate_hz",
        "max_gap_factor",
        "time",
        "columns",
        "ignore",
        "cvt_reduction_ratio",
        "road",
    }
    unknown = set(body) - allowed
    if unknown:
        raise ConfigError(
            f"{where}: unknown keys {brief(sorted(map(str, unknown)))} under channel_map; "
            f"expected only {sorted(allowed)}"
        )
    rate = _num(where, "sample_rate_hz", body.get("sample_rate_hz"), 0.1, 1e5)
    gap = _num(where, "max_gap_factor", body.get("max_gap_factor", 1.5), 1.0, 1e3)
    if "time" not in body:
        raise ConfigError(f"{where}: key 'time' missing; expected {{column: <name>, unit: s}}")
    time = _column(f"{where}: time", body["time"], time=True)
    raw_cols = body.get("columns")
    if not isinstance(raw_cols, list) or not raw_cols:
        raise ConfigError(f"{where}: key 'columns': value {brief(raw_cols)}; expected a non-empty list")
    cols = tuple(_column(f"{where}: columns[{i}]", c) for i, c in enumerate(raw_cols))
    names = [time.column] + [c.column for c in cols]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"{where}: columns {dup} mapped more than once; expected each column once")
    chans = [c.channel for c in cols]
    dup = sorted({n for n in chans if chans.count(n) > 1})
    if dup:
        raise ConfigError(f"{where}: channels {dup} mapped from more than one column; expected each channel once")
    ignore = body.get("ignore", []) or []
    if not isinstance(ignore, list) or not all(isinstance(s, str) for s in ignore):
        raise ConfigError(f"{where}: key 'ignore': value {brief(ignore)}; expected a list of column names")
    both = sorted(set(ignore) & set(names))
    if both:
        raise ConfigError(f"{where}: columns {both} are both mapped and ignored")
    ratio = body.get("cvt_reduction_ratio")
    ratio = None if ratio is None else _num(where, "cvt_reduction_ratio", ratio, 1e-3, 1e3)
    road = body.get("road")
    if road is not None and not isinstance(road, str):
        raise ConfigError(f"{where}: key 'road': value {brief(road)}; expected a road spec string (e.g. 'bump')")
    for key in ("name", "description"):
        if not isinstance(body.get(key, ""), str):
            raise ConfigError(f"{where}: key '{key}': value {brief(body[key])}; expected a string")
    cmap = ChannelMap(
        str(body.get("name", "unnamed")),
        rate,
        gap,
        time,
        cols,
        tuple(ignore),
        ratio,
        road,
        str(body.get("description", "")),
    )
    _check_topics_complete(cmap, where)
    return cmap


def _check_topics_complete(cmap: ChannelMap, where: str) -> None:
    """A sensor topic is written only whole: every channel of its fields, or none."""
    have = set(cmap.by_channel())
    for topic, flds in TOPIC_FIELDS.items():
        need = [n for n, c in CHANNELS.items() if c.field in flds]
        got = [n for n in need if n in have]
        if got and len(got) != len(need):
            missing = [n for n in need if n not in have]
            raise ConfigError(
                f"{where}: topic '{topic}' is partly mapped; channels {missing} missing (map all of {need} or none)"
            )


def load_channel_map(path: str | Path) -> ChannelMap:
    path = Path(path)
    if not path.exists():  # a FIFO, a device or a folder: load_file says what it is
        raise ConfigError(missing_file("channel map", path))
    data = load_file(path, what="channel map")
    return parse_channel_map(data, where=f"channel map '{path}'")
