"""A bag's sensor topics -> one array per SensorFrame field, checked for replay.

Replay stops with a clear error (never a partial result) when the bag cannot be
read to its end (truncated or corrupt: FileFormatError, try ``baja bag recover``),
a needed topic is missing or has the wrong type, or the sample clock jumps (a step
of more than ``max_jump_periods`` median periods). Samples that lack one of the four
sensor topics, and holes of missing samples (a step above ``max_step_factor``
periods), also stop it unless ``allow_incomplete``: then they are left out and listed
(``skipped_ns``, ``holes_s``), never dropped silently.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import DataError, FileFormatError
from baja_sim.bag.importer import EXTRA_TOPIC, EXTRA_TYPE, SENSOR_TYPES
from baja_sim.bag.reader import check_layouts, open_reader

SENSOR_TOPICS = tuple(SENSOR_TYPES)
#: One message per logger sample with every channel (the car's and the emulator's default).
DAQ_TOPIC, DAQ_TYPE = "sensors/daq", "baja_msgs/msg/DaqSample"


def topic_name(topic: str, namespace: str = "") -> str:
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"{ns}/{topic}"


@dataclass(frozen=True)
class MeasuredDrive:
    """Sensor samples of a bag: ``frames[field]`` has a leading sample axis (SensorFrame fields)."""

    bag: Path
    time_s: np.ndarray
    stamps_ns: np.ndarray
    frames: dict[str, np.ndarray]
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    skipped_ns: tuple[int, ...] = ()  # incomplete samples left out (only with allow_incomplete)
    holes_s: tuple[tuple[float, float], ...] = ()  # (before, after) [s] around missing samples (allow_incomplete)

    def __len__(self) -> int:
        return int(self.time_s.size)


def _check_connections(bag: Path, connections, wanted: dict[str, str]) -> dict[str, int]:
    have = {c.topic: (c.msgtype, c.msgcount) for c in connections}
    missing = [t for t in wanted if t not in have]
    if missing:
        raise DataError(f"{bag}: topics {missing} missing; the bag has {sorted(have)}")
    wrong = [f"{t} is {have[t][0]} (expected {ty})" for t, ty in wanted.items() if have[t][0] != ty]
    if wrong:
        raise DataError(f"{bag}: wrong message types: {'; '.join(wrong)}")
    return {t: have[t][1] for t in wanted}


def check_topics(bag: str | Path, wanted: dict[str, str]) -> dict[str, int]:
    """Each of ``wanted`` (full topic -> type) is in the bag with that type; return counts."""
    reader = open_reader(bag)
    try:
        return _check_connections(Path(bag), reader.connections, wanted)
    finally:
        reader.close()


def _read_open(bag: Path, reader, topics: list[str]):
    conns = [c for c in reader.connections if c.topic in topics]
    out = []
    try:
        for conn, ts, raw in reader.messages(connections=conns):
            out.append((conn.topic, ts, bytes(raw), conn.msgtype))
    except Exception as exc:  # rosbags raises its own errors for a damaged chunk
        raise FileFormatError(
            f"{bag}: cannot read the bag to its end ({exc}); it may be truncated or corrupt: try 'baja bag recover'"
        ) from None
    expected = sum(c.msgcount for c in conns)
    if len(out) != expected:
        raise FileFormatError(
            f"{bag}: read {len(out)} messages of {topics}, the metadata lists {expected}; "
            f"the bag is truncated or inconsistent"
        )
    return out


def read_raw(bag: str | Path, topics: list[str]):
    """(topic, log time, raw bytes, msgtype) of ``topics``, reading the bag to its end or failing."""
    reader = open_reader(bag)
    try:
        return _read_open(Path(bag), reader, topics)
    finally:
        reader.close()


def sensor_topics(connections, namespace: str = "") -> dict[str, str]:
    """The sensor topics a bag's samples are read from (full name -> type): ``sensors/daq``
    when it holds messages and the four per-sensor topics hold none, else the four."""
    have = {c.topic: (c.msgtype, c.msgcount) for c in connections}
    daq = topic_name(DAQ_TOPIC, namespace)
    four = {topic_name(t, namespace): ty for t, ty in SENSOR_TYPES.items()}
    if have.get(daq, ("", 0))[1] > 0 and not any(have.get(t, ("", 0))[1] for t in four):
        return {daq: DAQ_TYPE}
    return four


def load_measured(
    bag: str | Path,
    namespace: str = "",
    max_step_factor: float = 1.5,
    max_jump_periods: float = 10.0,
    start_ns: int | None = None,
    allow_incomplete: bool = False,
    fast: bool = True,
) -> MeasuredDrive:
    """The bag's sensor samples (``sensors/daq``, or the four per-sensor topics; and
    ``sensors/extra`` if present) as arrays. The speed channels (``vbox_speed``,
    ``cvt_secondary_speed``) are in ``extras``, from ``sensors/extra`` or from the
    DaqSample fields (left out when the logger did not measure them: all NaN).

    ``allow_incomplete``: leave out samples that lack a sensor topic (e.g. a message
    the recorder lost) instead of failing; they are listed in ``skipped_ns``.
    ``fast``: decode fixed-layout topics all at once (baja_sim.bag.fixed_layout);
    the per-message path is the fallback and gives the same arrays.
    The bag is checked first (baja_sim.bag.integrity) and read by rosbags, whose errors are
    reported.
    """
    from baja_control.recording.typestore import typestore

    bag = Path(bag)
    extra_name = topic_name(EXTRA_TOPIC, namespace)
    reader = open_reader(bag)  # once: opening parses metadata.yaml
    try:
        connections = reader.connections
        full = sensor_topics(connections, namespace)
        _check_connections(bag, connections, full)
        has_extra = any(c.topic == extra_name and c.msgtype == EXTRA_TYPE for c in connections)
        names = list(full) + ([extra_name] if has_extra else [])
        check_layouts(bag, [c for c in connections if c.topic in names])
        rows = _read_open(bag, reader, names)
    finally:
        reader.close()
    store = typestore()
    try:
        decoded = _decode_all(rows, names, store) if fast else None
    except Exception:
        decoded = None
    by_stamp: dict[int, dict[str, object]] = {}  # stamp -> topic -> message (or row index when decoded)
    if decoded is not None:
        for topic in names:
            for i, ns in enumerate(decoded[topic]["stamp_ns"].tolist()):
                slot = by_stamp.setdefault(ns, {})
                if topic in slot:
                    raise DataError(f"{bag}: topic {topic} has two messages with stamp {ns * 1e-9:.9f} s")
                slot[topic] = i
    else:
        from baja_control.nodes.convert import to_nanoseconds

        for topic, ts, raw, msgtype in rows:
            try:
                msg: Any = store.deserialize_cdr(raw, msgtype)
            except Exception as exc:
                raise FileFormatError(
                    f"{bag}: topic {topic}: the message logged at {ts * 1e-9:.6f} s cannot be "
                    f"decoded as {msgtype} ({type(exc).__name__}); the bag is corrupt "
                    f"(a bag without CRCs cannot say where): try 'baja bag recover'"
                ) from None
            ns = to_nanoseconds(msg.header.stamp)
            slot = by_stamp.setdefault(ns, {})
            if topic in slot:
                raise DataError(f"{bag}: topic {topic} has two messages with stamp {ns * 1e-9:.9f} s")
            slot[topic] = msg
    stamps = np.array(sorted(by_stamp), dtype=np.int64)
    if start_ns is not None:
        stamps = stamps[stamps >= start_ns]
    if stamps.size < 2:
        raise DataError(f"{bag}: {stamps.size} sensor samples; expected at least 2")
    incomplete = [s for s in stamps.tolist() if any(t not in by_stamp[s] for t in full)]
    if incomplete and allow_incomplete:
        left_out = set(incomplete)
        stamps = np.array([s for s in stamps.tolist() if s not in left_out], dtype=np.int64)
    elif incomplete:
        shown = ", ".join(f"{s * 1e-9:.3f}" for s in incomplete[:10])
        raise DataError(
            f"{bag}: {len(incomplete)} sample stamps lack one of the sensor topics {list(full)} "
            f"(at {shown} s); every sample needs all four "
            "(allow_incomplete / --allow-incomplete leaves them out, listed)"
        )
    t = stamps * 1e-9
    dt = np.diff(t)
    period = float(np.median(dt))
    jumps = np.nonzero(dt > max_jump_periods * period)[0]
    if jumps.size:
        i = int(jumps[0])
        raise DataError(
            f"{bag}: sample clock jump at t = {t[i]:.3f} s: step {dt[i]:.4f} s, the median period is "
            f"{period:.4f} s ({jumps.size} steps > {max_jump_periods:g} periods); replay stops"
        )
    holes = np.nonzero(dt > max_step_factor * period)[0]
    if holes.size and not allow_incomplete:
        shown = ", ".join(f"{t[i]:.3f}-{t[i + 1]:.3f}" for i in holes[:10])
        raise DataError(
            f"{bag}: samples missing between {shown} s ({holes.size} holes > {max_step_factor} periods); "
            f"allow_incomplete / --allow-incomplete replays without them (listed)"
        )
    missing = [(float(t[i]), float(t[i + 1])) for i in holes]
    extras: dict[str, np.ndarray] = {}
    daq = len(full) == 1
    if decoded is not None:
        frames = (
            _frames_from_daq(decoded, by_stamp, stamps, next(iter(full)))
            if daq
            else _frames_from_arrays(decoded, by_stamp, stamps, list(full))
        )
        if has_extra and all(extra_name in by_stamp[s] for s in stamps.tolist()):
            idx = np.array([by_stamp[s][extra_name] for s in stamps.tolist()], dtype=int)
            pos = decoded[extra_name]["position"][idx]
            for j, name in enumerate(decoded[extra_name]["names"]):
                extras[name] = pos[:, j].copy()
    else:
        from baja_control.nodes.convert import daq_to_frame, msgs_to_frame
        from baja_sim.sensors.model import stack_frames

        frames = stack_frames(
            [
                daq_to_frame(by_stamp[s][next(iter(full))]) if daq else msgs_to_frame(*(by_stamp[s][n] for n in full))
                for s in stamps
            ]
        )
        if has_extra:
            ex: list[Any] = [by_stamp[s].get(extra_name) for s in stamps]
            if all(r is not None for r in ex):
                for j, name in enumerate(ex[0].name):
                    extras[name] = np.array([r.position[j] for r in ex], dtype=float)
    # The speed channels (VBox, CVT secondary) are extras, as in an imported bag: taken from
    # the DaqSample fields when the logger measured them (a column all NaN: not measured).
    from baja_control.nodes.convert import SPEED_FIELDS

    extra_sources = {n: (EXTRA_TOPIC, f"position[{n!r}]") for n in extras}
    for name, fld in SPEED_FIELDS.items():
        values = frames.pop(fld, None)
        if daq and values is not None and name not in extras and not np.all(np.isnan(values)):
            extras[name] = np.asarray(values, dtype=float)
            extra_sources[name] = (DAQ_TOPIC, fld)
    _check_plausible(bag, namespace, t, frames, extras, extra_sources)
    return MeasuredDrive(bag, t, stamps, frames, extras, tuple(incomplete) if allow_incomplete else (), tuple(missing))


#: SensorFrame field -> (topic, message field; per-index names for the body accelerometers).
_SOURCES = {
    "damper_pot_m": ("sensors/suspension", "damper_stroke_m"),
    "rack_pot_m": ("sensors/suspension", "steering_rack_m"),
    "body_accel_mps2": ("sensors/accelerometers", "front_middle|rear_left|rear_middle"),
    "wheel_accel_mps2": ("sensors/accelerometers", "wheel_vertical_mps2"),
    "gyro_radps": ("gyro/data", "angular_velocity"),
    "imu_euler_rad": ("imu/data", "orientation"),
    "imu_rate_radps": ("imu/data", "angular_velocity"),
    "imu_accel_mps2": ("imu/data", "linear_acceleration"),
}


def _check_plausible(
    bag: Path,
    namespace: str,
    t: np.ndarray,
    frames: dict[str, np.ndarray],
    extras: dict[str, np.ndarray],
    extra_sources: dict[str, tuple[str, str]],
) -> None:
    """Every sample finite and within PLAUSIBLE_BY_FIELD (baja_sim.bag.channel_map); else a
    DataError naming topic, field and stamp (NaN or 1e300 would give NaN metrics, not an answer)."""
    from baja_sim.bag.channel_map import PLAUSIBLE_BY_FIELD

    items = [(f, frames[f], *_SOURCES[f]) for f in _SOURCES if f in frames]
    items += [(n, v, *extra_sources[n]) for n, v in extras.items() if n in PLAUSIBLE_BY_FIELD]
    for key, values, topic, fld in items:
        limit, why = PLAUSIBLE_BY_FIELD[key]
        flat = np.asarray(values, dtype=float).reshape(len(t), -1)
        bad = ~(np.abs(flat) <= limit)
        if not bad.any():
            continue
        rows = np.nonzero(bad.any(axis=1))[0]
        k = int(rows[0])
        col = int(np.nonzero(bad[k])[0][0])
        if "|" in fld:  # body accelerometers: (location, axis)
            fld = f"{fld.split('|')[col // 3]}.{'xyz'[col % 3]}"
        elif flat.shape[1] > 1:
            fld = f"{fld}[{col}]"
        raise DataError(
            f"{bag}: topic {topic_name(topic, namespace)} field {fld} at stamp {t[k]:.3f} s: value "
            f"{float(flat[k, col])!r}; expected a finite |value| <= {limit:g} ({why}); {rows.size} such samples "
            f"of {len(t)}"
        )


def _decode_all(rows, names: list[str], store) -> dict[str, dict] | None:
    """Every topic decoded at once, or None when one of them is not of a fixed layout."""
    from baja_sim.bag.fixed_layout import decode_fixed

    out = {}
    for topic in names:
        raws = [r[2] for r in rows if r[0] == topic]
        if not raws:
            return None
        msgtype = next(r[3] for r in rows if r[0] == topic)
        dec: dict[str, Any] | None = decode_fixed(raws, msgtype, store)
        if dec is None:
            return None
        if msgtype == EXTRA_TYPE:
            dec["names"] = list(store.deserialize_cdr(raws[0], msgtype).name)
        out[topic] = dec
    return out


def _quat_to_euler(x: np.ndarray, y: np.ndarray, z: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Vectorised baja_control.nodes.convert.euler_from_quaternion (ZYX roll, pitch, yaw) [rad]."""
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=1)


def _frames_from_daq(decoded, by_stamp, stamps, topic: str) -> dict[str, np.ndarray]:
    """SensorFrame field arrays (as stack_frames of daq_to_frame) from decoded DaqSample messages."""
    idx = np.array([by_stamp[s][topic] for s in stamps.tolist()], dtype=int)
    d = {k: v[idx] for k, v in decoded[topic].items() if k != "names"}
    return {
        "time_s": d["stamp_ns"] * 1e-9,
        "body_accel_mps2": d["body_accel_mps2"].reshape(-1, 3, 3),
        "wheel_accel_mps2": d["wheel_accel_mps2"],
        "damper_pot_m": d["damper_stroke_m"],
        "rack_pot_m": d["steering_rack_m"],
        "gyro_radps": d["gyro_radps"],
        "imu_euler_rad": d["imu_euler_rad"],
        "imu_rate_radps": d["imu_rate_radps"],
        "imu_accel_mps2": d["imu_accel_mps2"],
        "vbox_speed_mps": d["vbox_speed_mps"],
        "cvt_secondary_speed_radps": d["cvt_secondary_speed_radps"],
    }


def _frames_from_arrays(decoded, by_stamp, stamps, topics: list[str]) -> dict[str, np.ndarray]:
    """SensorFrame field arrays (as stack_frames of msgs_to_frame) from the decoded topics."""
    susp_t, acc_t, imu_t, gyro_t = topics  # SENSOR_TYPES order
    d = {}
    for t in topics:
        idx = np.array([by_stamp[s][t] for s in stamps.tolist()], dtype=int)  # once per topic, not per field
        d[t] = {k: v[idx] for k, v in decoded[t].items() if k != "names"}

    def vec(t: str, name: str) -> np.ndarray:
        return np.stack([d[t][f"{name}.{a}"] for a in "xyz"], axis=1)

    imu = d[imu_t]
    return {
        "time_s": d[susp_t]["stamp_ns"] * 1e-9,
        "body_accel_mps2": np.stack([vec(acc_t, n) for n in ("front_middle", "rear_left", "rear_middle")], axis=1),
        "wheel_accel_mps2": d[acc_t]["wheel_vertical_mps2"],
        "damper_pot_m": d[susp_t]["damper_stroke_m"],
        "rack_pot_m": d[susp_t]["steering_rack_m"],
        "gyro_radps": vec(gyro_t, "angular_velocity"),
        "imu_euler_rad": _quat_to_euler(*(imu[f"orientation.{a}"] for a in "xyzw")),
        "imu_rate_radps": vec(imu_t, "angular_velocity"),
        "imu_accel_mps2": vec(imu_t, "linear_acceleration"),
    }
