"""Logger CSV export -> rosbag2 (MCAP) bag with the sensor emulator's topics and messages.

CSV layout: UTF-8 text (a leading BOM is ignored), optional comment lines starting
with ``#``, one header line with the column names, then one line per sample (comma
separated, numbers only). The channel map (:mod:`baja_sim.bag.channel_map`) says
what each column is.

Checks (each a one-line DataError naming the file lines; nothing is dropped silently):
a path that is not a regular file (a FIFO, a device), line ends other than LF or CRLF (a bare
CR), a header of more than :data:`MAX_COLUMNS` columns, text that is not UTF-8, columns
in the file that the map neither maps nor ignores, mapped columns missing from the file,
rows with a wrong field count (a truncated file), cells that are not plain ASCII decimal
numbers (``1_0``, Arabic-Indic or full-width digits are refused, though Python's float() takes them), NaN/Inf/empty
cells, negative, duplicated or non-increasing time stamps, times a bag's header
stamp cannot hold (>= 2^31 s: int32 seconds), a measured sample rate more than
``RATE_TOLERANCE`` away from the map's ``sample_rate_hz`` (a wrong time unit), gaps
(a step above ``max_gap_factor`` sample periods), and SI values beyond any sensor of
the car (:data:`baja_sim.bag.channel_map.PLAUSIBLE_ABS`; this also catches
values that overflow to Inf through the unit conversion); a bag import needs at least
:data:`MIN_ROWS` rows.

The file is read and written in blocks (:data:`BLOCK_ROWS` rows): memory does not
grow with its length; the bag is written by :class:`baja_sim.bag.new_bag.NewBag`
(the recorder's writer in a temp folder: CRCs, metadata.yaml last, each topic with the QoS
the sensor emulator's publishers offer), so an import that fails or is interrupted leaves
no bag.

Bag contents (header stamp = the row's time; log time = the same):

- ``sensors/suspension``, ``sensors/accelerometers``, ``imu/data``, ``gyro/data``:
  exactly what the sensor emulator publishes (baja_control.nodes.convert.frame_to_msgs),
  for each topic whose channels the map carries (a topic is mapped whole or not at all);
- ``sensors/extra`` (sensor_msgs/JointState, documented reuse of a standard type): the
  channels without a sensor topic (body height [m], CVT secondary speed [rad/s],
  VBox speed [m/s]); ``name[i]`` is the channel name, ``position[i]`` its SI value;
  ``velocity`` and ``effort`` are empty;
- ``<bag>/import/``: a copy of the channel map and ``info.yaml`` (source file, its
  SHA-256, rows, time span, road spec when known).
"""

from __future__ import annotations

import csv
import hashlib
import math
import os
import re
import shutil
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from baja_control.errors import ConfigError, DataError, FileFormatError, missing_file
from baja_control.graph.topics import EXTRA
from baja_control.infile import open_regular
from baja_sim.bag.channel_map import CHANNELS, EXTRA_CHANNELS, PLAUSIBLE_ABS, TOPIC_FIELDS, ChannelMap, load_channel_map

EXTRA_TOPIC = EXTRA.name  # the sensor emulator's per-sensor output uses the same topic and type
EXTRA_TYPE = EXTRA.msgtype
SENSOR_TYPES = {
    "sensors/suspension": "baja_msgs/msg/SuspensionSensors",
    "sensors/accelerometers": "baja_msgs/msg/Accelerometers",
    "imu/data": "sensor_msgs/msg/Imu",
    "gyro/data": "sensor_msgs/msg/Imu",
}
_MAX_LISTED = 10
#: Rows per block of the streaming reader (memory ~ block x columns x ~100 bytes).
BLOCK_ROWS = 5_000
#: Longest accepted line [bytes]: a file without newlines is refused before it fills memory.
MAX_LINE_BYTES = 1 << 20
#: Most columns a header may have: a logger export has tens; the checks below are linear in it,
#: and a header of 10^5 names is refused before it is compared with the channel map.
MAX_COLUMNS = 4096
#: Fewest samples a bag import accepts (a table read for other uses may be shorter): the
#: sample rate is measured from two steps, and the validation replay's figures (peaks, RMS,
#: correlation, lag) need three samples.
MIN_ROWS = 3
#: builtin_interfaces/Time has an int32 ``sec``: stamps must stay below 2^31 s.
STAMP_LIMIT_S = 2.0**31
#: Accepted relative difference between the measured and the declared sample rate [1]: a
#: logger's clock is good to far better than this, a wrong time unit is off by 10^3.
RATE_TOLERANCE = 0.05
# One number cell: optional sign, ASCII digits with an optional point and exponent, or
# nan/inf (reported as non-finite), or empty (reported as empty); spaces/tabs around.
# Python's float() also takes '1_0', non-ASCII digits, 'infinity' spellings in any script.
_NUM = r"[ \t]*(?:[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|[+-]?(?i:nan|inf|infinity))?[ \t]*"
_CELL_RE = re.compile(_NUM)


@dataclass(frozen=True)
class MeasuredTable:
    """The converted CSV (or one block of it): time [s] and each mapped channel in SI units, one value per row."""

    time_s: np.ndarray
    channels: dict[str, np.ndarray]
    lines: np.ndarray  # file line number (1-based) of each row

    def __len__(self) -> int:
        return int(self.time_s.size)


def _names(items: list[str], limit: int = 40) -> str:
    """A list of column names for a message: all of a short list, the first ``limit`` of a long one."""
    if len(items) <= limit:
        return repr(items)
    return f"{items[:limit]!r} ... ({len(items)} in all)"


def _lines(items: list[int]) -> str:
    shown = ", ".join(map(str, items[:_MAX_LISTED]))
    return shown + (f" ... ({len(items)} in all)" if len(items) > _MAX_LISTED else "")


class _Findings:
    """Problems found while streaming, per kind: the first few entries and the count."""

    def __init__(self) -> None:
        self.items: dict[str, list] = {}
        self.count: dict[str, int] = {}

    def add(self, kind: str, entries: list) -> None:
        if entries:
            self.items.setdefault(kind, []).extend(entries[: _MAX_LISTED - len(self.items.get(kind, []))])
            self.count[kind] = self.count.get(kind, 0) + len(entries)

    def listed(self, kind: str) -> str:
        shown = self.items[kind]
        n = self.count[kind]
        return ", ".join(map(str, shown)) + (f" ... ({n} in all)" if n > len(shown) else "")

    def __bool__(self) -> bool:
        return bool(self.count)


def _line_blocks(fh, path: Path, piece_bytes: int = 1 << 18) -> Iterator[tuple[int, list[str]]]:
    """(number of the first line, lines) of the file, a few MB at a time: UTF-8, a leading BOM
    dropped, line ends (LF or CRLF) removed, each line at most MAX_LINE_BYTES."""
    carry, first_line, first = b"", 1, True
    while True:
        data = fh.read(piece_bytes)
        if not data and not carry:
            return
        data = carry + data
        cut = data.rfind(b"\n") if data else -1
        if cut < 0:
            if len(data) > MAX_LINE_BYTES:
                raise DataError(
                    f"{path}: line {first_line}: longer than {MAX_LINE_BYTES} bytes; expected one sample per line"
                )
            more = fh.read(piece_bytes)
            if more:
                carry = data + more
                continue
            piece, carry = data, b""  # the last line, without a line end
        else:
            piece, carry = data[: cut + 1], data[cut + 1 :]
        if first and piece.startswith(b"\xef\xbb\xbf"):
            piece = piece[3:]
        first = False
        try:
            text = piece.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = first_line + piece.count(b"\n", 0, exc.start)
            col = exc.start - (piece.rfind(b"\n", 0, exc.start) + 1) + 1
            raise DataError(
                f"{path}: line {line}, column {col}: byte 0x{piece[exc.start]:02x} is not UTF-8 text; "
                f"expected a UTF-8 (or ASCII) CSV export"
            ) from None
        lines = text.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        if "\r" in text:
            lines = [ln[:-1] if ln.endswith("\r") else ln for ln in lines]
            bare = next((k for k, ln in enumerate(lines) if "\r" in ln), None)
            if bare is not None:  # classic Mac OS line ends: the file would be read as one line
                raise DataError(
                    f"{path}: line {first_line + bare}: a carriage return without a line feed; "
                    f'expected LF or CRLF line ends (convert the file, e.g. with \'tr "\\r" "\\n"\')'
                )
        long_line = (
            next((k for k, ln in enumerate(lines) if len(ln) > MAX_LINE_BYTES), None)
            if len(piece) > MAX_LINE_BYTES
            else None
        )
        if long_line is not None:
            raise DataError(
                f"{path}: line {first_line + long_line}: longer than {MAX_LINE_BYTES} bytes; "
                f"expected one sample per line"
            )
        yield first_line, lines
        first_line += len(lines)


def _rows(path: Path, fh) -> Iterator[tuple[int, list[str]]]:
    """(line number, cells) of every line that is not blank or a # comment."""
    for first, lines in _line_blocks(fh, path):
        for k, ln in enumerate(lines):
            if not ln or ln.lstrip().startswith("#") or not ln.strip():
                continue
            if '"' in ln:  # quoted cells: the csv module's rules (one line per record)
                try:
                    cells = next(csv.reader([ln]))
                except csv.Error as exc:
                    raise DataError(f"{path}: line {first + k}: not CSV ({exc})") from None
            else:
                cells = ln.split(",")
            yield first + k, cells


def _header(path: Path, rows: Iterator[tuple[int, list[str]]], cmap: ChannelMap) -> tuple[int, list[str], list[int]]:
    first = next(rows, None)
    if first is None:
        raise DataError(f"{path}: no header line; expected the column names, then one line per sample")
    header_line, cells = first
    if len(cells) > MAX_COLUMNS:
        raise DataError(
            f"{path}: line {header_line}: a header of {len(cells)} columns; expected at most {MAX_COLUMNS} "
            f"(a logger export names tens of channels)"
        )
    header = [h.strip() for h in cells]
    seen: dict[str, int] = {}
    for h in header:  # one pass (a list.count per name is quadratic in the columns)
        seen[h] = seen.get(h, 0) + 1
    dup = sorted(h for h, n in seen.items() if n > 1)
    if dup:
        raise DataError(f"{path}: line {header_line}: duplicated column names {_names(dup)}")
    mapped = [cmap.time, *cmap.columns]
    missing = [c.column for c in mapped if c.column not in seen]
    if missing:
        raise DataError(
            f"{path}: columns {_names(missing)} of channel map '{cmap.name}' are not in the file "
            f"(header line {header_line} has {_names(header)})"
        )
    known = {c.column for c in mapped} | set(cmap.ignore)
    unknown = [h for h in header if h not in known]
    if unknown:
        raise DataError(
            f"{path}: unknown columns {_names(unknown)} (neither mapped nor listed under 'ignore' in "
            f"channel map '{cmap.name}'); nothing is dropped silently"
        )
    idx = {h: i for i, h in enumerate(header)}
    return header_line, header, [idx[c.column] for c in mapped]


def _parse_column(cells: tuple[str, ...], lines: list[int], name: str, found: _Findings) -> np.ndarray:
    """Cells of one column -> float64 (NaN for empty cells); cells outside the ASCII number grammar are listed.

    Fast path: a column that is ASCII without '_' and that float() takes whole is in the
    grammar (float() then differs from it only on whitespace and inf/nan spellings);
    anything else is checked cell by cell against the grammar.
    """
    joined = "".join(cells)
    if joined.isascii() and "_" not in joined:
        try:
            return np.array(cells, dtype=np.float64)
        except ValueError:
            pass
    bad = [k for k, c in enumerate(cells) if _CELL_RE.fullmatch(c) is None]
    if bad:
        found.add("not_number", [f"line {lines[k]} column {name!r} = {cells[k]!r}" for k in bad])
        return np.full(len(cells), np.nan)
    return np.array([float(c) if c.strip() else math.nan for c in cells])  # empty cells: NaN, reported later


def iter_csv(
    path: str | Path, cmap: ChannelMap, block_rows: int = BLOCK_ROWS, progress: Callable[[int, int], None] | None = None
) -> Iterator[MeasuredTable]:
    """Parse and check the CSV export in blocks of ``block_rows`` rows (see the module docstring).

    Memory is bounded by the block size. A block is yielded only while the file has shown
    no problem; after the first one the rest is still read (to list every problem of
    its kind) and one DataError names them; so a consumer that writes the blocks must
    write them somewhere temporary until the generator is exhausted.
    """
    path = Path(path)
    if not path.exists():
        raise DataError(missing_file("CSV file", path))
    with open_regular(path, origin=str(path), error=DataError) as fh:  # a FIFO or a device is refused, not read
        size = os.fstat(fh.fileno()).st_size
        rows = _rows(path, fh)
        _hl, header, use = _header(path, rows, cmap)
        mapped = [cmap.time, *cmap.columns]
        found = _Findings()
        state = {"prev_t": None, "prev_line": None, "rows": 0, "rate_checked": False}
        buf: list[tuple[int, list[str]]] = []
        for item in rows:
            buf.append(item)
            if len(buf) >= block_rows:
                block = _block(path, buf, header, use, mapped, cmap, found, state)
                buf = []
                if progress is not None:
                    progress(fh.tell(), size)
                if block is not None:
                    yield block
        if buf:
            block = _block(path, buf, header, use, mapped, cmap, found, state)
            if block is not None:
                yield block
        if progress is not None:
            progress(size, size)
    if state["rows"] == 0:
        raise DataError(f"{path}: header only, no samples")
    _raise_findings(path, found, len(header), state, cmap)


def _block(path, buf, header, use, mapped, cmap, found, state) -> MeasuredTable | None:
    n_fields = len(header)
    state["rows"] += len(buf)
    state["last_line"] = buf[-1][0]
    short = [n for n, r in buf if len(r) != n_fields]
    found.add("field_count", short)
    if short:
        state["last_short"] = short[-1]
        return None
    lines = [n for n, _r in buf]
    values = np.empty((len(buf), len(use)))
    columns = list(zip(*(r for _n, r in buf)))  # transposed at C speed
    for j, i in enumerate(use):
        values[:, j] = _parse_column(columns[i], lines, header[i], found)
    if found:
        return None
    larr = np.array(lines)
    bad = ~np.isfinite(values)
    if bad.any():
        found.add("non_finite", larr[bad.any(axis=1)].tolist())
        found.items.setdefault("non_finite_cols", [])
        for j in np.nonzero(bad.any(axis=0))[0].tolist():
            if mapped[j].column not in found.items["non_finite_cols"]:
                found.items["non_finite_cols"].append(mapped[j].column)
        return None
    t = cmap.time.to_si(values[:, 0])
    if state["prev_t"] is None and t[0] < 0:
        raise DataError(f"{path}: line {lines[0]}: time {float(t[0])!r} s; expected time stamps >= 0")
    late = np.nonzero(~(t < STAMP_LIMIT_S))[0]
    if late.size:
        k = int(late[0])
        raise DataError(
            f"{path}: line {lines[k]} column {cmap.time.column!r}: time {float(t[k])!r} s; expected at most "
            f"2147483647.999999999 s (a bag's header stamp has an int32 'sec' field)"
        )
    full_t = t if state["prev_t"] is None else np.concatenate(([state["prev_t"]], t))
    full_l = larr if state["prev_t"] is None else np.concatenate(([state["prev_line"]], larr))
    dt = np.diff(full_t)
    if not state["rate_checked"] and dt.size:
        _check_rate(path, dt, full_l, cmap)
        state["rate_checked"] = True
    found.add("duplicated", full_l[1:][dt == 0].tolist())
    found.add("backwards", full_l[1:][dt < 0].tolist())
    limit = cmap.max_gap_factor / cmap.sample_rate_hz
    gaps = np.nonzero(dt > limit * (1 + 1e-9))[0]
    found.add("gaps", [f"line {full_l[i + 1]} ({dt[i] * 1e3:.1f} ms)" for i in gaps])
    state["prev_t"], state["prev_line"] = float(t[-1]), int(larr[-1])
    channels = {}
    for j, c in enumerate(cmap.columns):
        si = c.to_si(values[:, j + 1])
        limit_abs = PLAUSIBLE_ABS[c.channel][0]
        wrong = np.nonzero(~(np.abs(si) <= limit_abs))[0]
        if wrong.size:
            found.add(
                "implausible",
                [
                    f"line {lines[k]} column {c.column!r} = {buf[k][1][use[j + 1]].strip()!r} "
                    f"({si[k]:.6g} {CHANNELS[c.channel].si_unit}; expected |value| <= "
                    f"{limit_abs:g} {CHANNELS[c.channel].si_unit})"
                    for k in wrong
                ],
            )
        channels[c.channel] = si
    if found:
        return None
    return MeasuredTable(t, channels, larr)


def _check_rate(path: Path, dt: np.ndarray, lines: np.ndarray, cmap: ChannelMap) -> None:
    """The median step of the first block against the map's sample_rate_hz (a wrong time unit shows here)."""
    step = float(np.median(dt))
    if step <= 0:
        return  # duplicated / backwards stamps: reported with their lines
    rate = 1.0 / step
    if abs(rate / cmap.sample_rate_hz - 1.0) > RATE_TOLERANCE:
        raise DataError(
            f"{path}: lines {lines[0]}-{lines[-1]}: measured sample rate {rate:.6g} Hz (median step "
            f"{step:.6g} s with time unit '{cmap.time.unit}') differs from the channel map's "
            f"sample_rate_hz {cmap.sample_rate_hz:g} Hz by more than {RATE_TOLERANCE:.0%}; "
            f"check the map's time unit and rate"
        )


def _raise_findings(path: Path, found: _Findings, n_fields: int, state: dict, cmap: ChannelMap) -> None:
    if not found:
        return
    if "field_count" in found.count:
        hint = " (the last line is short: truncated file?)" if state.get("last_short") == state["last_line"] else ""
        raise DataError(
            f"{path}: lines {found.listed('field_count')} have a field count other than the header's {n_fields}{hint}"
        )
    if "not_number" in found.count:
        raise DataError(
            f"{path}: cells that are not numbers (expected ASCII decimals such as -1.25e-3): "
            f"{'; '.join(found.items['not_number'])}"
            + (f" ... ({found.count['not_number']} in all)" if found.count["not_number"] > _MAX_LISTED else "")
        )
    if "non_finite" in found.count:
        raise DataError(
            f"{path}: NaN, Inf or empty cells on lines {found.listed('non_finite')} "
            f"(columns {sorted(found.items.get('non_finite_cols', []))})"
        )
    if "duplicated" in found.count or "backwards" in found.count:
        dupl = found.listed("duplicated") if "duplicated" in found.count else "none"
        back = found.listed("backwards") if "backwards" in found.count else "none"
        raise DataError(
            f"{path}: non-increasing time stamps: duplicated on lines {dupl}; going backwards on lines {back}"
        )
    if "gaps" in found.count:
        limit = cmap.max_gap_factor / cmap.sample_rate_hz
        raise DataError(
            f"{path}: {found.count['gaps']} gaps longer than {limit * 1e3:.1f} ms "
            f"({cmap.max_gap_factor} x the {cmap.sample_rate_hz:g} Hz period): {found.listed('gaps')}"
        )
    if "implausible" in found.count:
        raise DataError(
            f"{path}: values no sensor of the car can read (or overflowing in SI units): "
            f"{'; '.join(found.items['implausible'])}"
            + (f" ... ({found.count['implausible']} in all)" if found.count["implausible"] > _MAX_LISTED else "")
        )


def read_csv(path: str | Path, cmap: ChannelMap) -> MeasuredTable:
    """The whole CSV export as one table (see :func:`iter_csv`; for large files stream with it instead)."""
    blocks = list(iter_csv(path, cmap))
    return MeasuredTable(
        np.concatenate([b.time_s for b in blocks]),
        {c: np.concatenate([b.channels[c] for b in blocks]) for c in blocks[0].channels},
        np.concatenate([b.lines for b in blocks]),
    )


def table_frames(table: MeasuredTable) -> dict[str, np.ndarray]:
    """The SensorFrame fields as arrays with a leading time axis (unmapped fields are zero)."""
    n = len(table)
    shapes = {
        "body_accel_mps2": (3, 3),
        "wheel_accel_mps2": (4,),
        "damper_pot_m": (4,),
        "rack_pot_m": (),
        "gyro_radps": (3,),
        "imu_euler_rad": (3,),
        "imu_rate_radps": (3,),
        "imu_accel_mps2": (3,),
    }
    out = {f: np.zeros((n, *s)) for f, s in shapes.items()}
    for name, values in table.channels.items():
        ch = CHANNELS[name]
        if ch.field != "extra":
            index: tuple[Any, ...] = (slice(None), *ch.index)
            out[ch.field][index] = values
    out["time_s"] = table.time_s
    return out


def topics_of(cmap: ChannelMap) -> list[str]:
    """Sensor topics the map fills (complete), plus the extra topic when it has extras."""
    present = cmap.fields_present()
    topics = [t for t, flds in TOPIC_FIELDS.items() if set(flds) <= present]
    if "extra" in present:
        topics.append(EXTRA_TOPIC)
    return topics


#: The float64 leaves of each sensor message the importer fills (the others keep the template's values).
_LEAVES = {
    "sensors/suspension": ["damper_stroke_m", "steering_rack_m"],
    "sensors/accelerometers": [f"{loc}.{a}" for loc in ("front_middle", "rear_left", "rear_middle") for a in "xyz"]
    + ["wheel_vertical_mps2"],
    "imu/data": [f"orientation.{a}" for a in "xyzw"]
    + [f"angular_velocity.{a}" for a in "xyz"]
    + [f"linear_acceleration.{a}" for a in "xyz"],
    "gyro/data": [f"angular_velocity.{a}" for a in "xyz"],
}


def _quaternions(euler: np.ndarray) -> np.ndarray:
    """(N, 3) ZYX Euler [rad] -> (N, 4) quaternion (x, y, z, w): baja_control.nodes.convert.quaternion_from_euler."""
    cr, sr = np.cos(euler[:, 0] / 2), np.sin(euler[:, 0] / 2)
    cp, sp = np.cos(euler[:, 1] / 2), np.sin(euler[:, 1] / 2)
    cy, sy = np.cos(euler[:, 2] / 2), np.sin(euler[:, 2] / 2)
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=1,
    )


def _leaf_values(topic: str, f: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A block's SensorFrame field arrays -> the message leaves of ``topic`` (as frame_to_msgs fills them)."""
    if topic == "sensors/suspension":
        return {"damper_stroke_m": f["damper_pot_m"], "steering_rack_m": f["rack_pot_m"]}
    if topic == "sensors/accelerometers":
        out = {
            f"{loc}.{a}": f["body_accel_mps2"][:, j, k]
            for j, loc in enumerate(("front_middle", "rear_left", "rear_middle"))
            for k, a in enumerate("xyz")
        }
        return {**out, "wheel_vertical_mps2": f["wheel_accel_mps2"]}
    if topic == "imu/data":
        q = _quaternions(f["imu_euler_rad"])
        return {
            **{f"orientation.{a}": q[:, k] for k, a in enumerate("xyzw")},
            **{f"angular_velocity.{a}": f["imu_rate_radps"][:, k] for k, a in enumerate("xyz")},
            **{f"linear_acceleration.{a}": f["imu_accel_mps2"][:, k] for k, a in enumerate("xyz")},
        }
    return {f"angular_velocity.{a}": f["gyro_radps"][:, k] for k, a in enumerate("xyz")}


class _Encoder:
    """The messages of a block, all topics, as (N, L) byte matrices (baja_sim.bag.fixed_layout)."""

    def __init__(self, topics: list[str], extras: list[str]) -> None:
        from rclpy.serialization import serialize_message

        from baja_control.nodes.convert import frame_to_msgs
        from baja_control.recording.typestore import typestore
        from baja_sim.bag.fixed_layout import FixedLayout
        from baja_sim.sensors.model import SensorFrame

        store = typestore()
        fields: dict[str, Any] = {k: (0.0 if v.ndim == 1 else v[0]) for k, v in _zero_frames(1).items()}
        zero = SensorFrame(**fields)
        msgs = dict(zip(TOPIC_FIELDS, frame_to_msgs(zero, 0.0)))
        self.layouts = {}
        for t in topics:
            if t == EXTRA_TOPIC:  # rosbags' own CDR: rclpy pads empty trailing sequences differently
                js, hdr, tm = (
                    store.types[n] for n in (EXTRA_TYPE, "std_msgs/msg/Header", "builtin_interfaces/msg/Time")
                )
                raw = store.serialize_cdr(
                    js(
                        header=hdr(stamp=tm(sec=0, nanosec=0), frame_id="base_link"),
                        name=list(extras),
                        position=np.zeros(len(extras)),
                        velocity=np.zeros(0),
                        effort=np.zeros(0),
                    ),
                    EXTRA_TYPE,
                )
                self.layouts[t] = FixedLayout(bytes(raw), EXTRA_TYPE, store, ["position"])
            else:
                self.layouts[t] = FixedLayout(bytes(serialize_message(msgs[t])), SENSOR_TYPES[t], store, _LEAVES[t])
        self.extras = extras

    def encode(self, block: MeasuredTable) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Stamps [ns] (N,) and per topic the (N, L) message bytes."""
        stamps = np.rint(block.time_s * 1e9).astype(np.int64)
        frames = table_frames(block)
        out = {}
        for t, layout in self.layouts.items():
            if t == EXTRA_TOPIC:
                values = {"position": np.stack([block.channels[n] for n in self.extras], axis=1)}
            else:
                values = _leaf_values(t, frames)
            out[t] = layout.encode(stamps, values)
        return stamps, out


def _zero_frames(n: int) -> dict[str, np.ndarray]:
    shapes = {
        "body_accel_mps2": (3, 3),
        "wheel_accel_mps2": (4,),
        "damper_pot_m": (4,),
        "rack_pot_m": (),
        "gyro_radps": (3,),
        "imu_euler_rad": (3,),
        "imu_rate_radps": (3,),
        "imu_accel_mps2": (3,),
    }
    return {**{f: np.zeros((n, *s)) for f, s in shapes.items()}, "time_s": np.zeros(n)}


def import_csv(
    csv_path: str | Path,
    map_path: str | Path,
    out: str | Path,
    road: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """``baja bag import``: CSV + channel map -> bag; returns a report.

    Streams: the CSV is read in blocks and each block written at once, so memory does
    not grow with the file. The bag is whole or absent (baja_sim.bag.new_bag):
    any problem found in the file, or an interrupt, leaves no bag. ``progress(bytes
    read, file size)`` is called after each block.
    """
    from baja_sim.bag.new_bag import NewBag

    cmap = load_channel_map(map_path)
    out = Path(out)
    if out.exists() or out.is_symlink():
        raise ConfigError(f"--out: '{out}' already exists; expected a new bag directory (nothing is overwritten)")
    topics = topics_of(cmap)
    if not topics:
        raise ConfigError(f"channel map '{cmap.name}': maps no complete sensor topic and no extra channel")
    extras = [n for n in EXTRA_CHANNELS if n in cmap.by_channel()]
    encoder = _Encoder(topics, extras)
    rows, start, end = 0, None, None
    with NewBag(out) as bag:
        conns = [bag.writer.add_topic("/" + t, SENSOR_TYPES.get(t, EXTRA_TYPE), [_offered_qos(t)]) for t in topics]
        write = bag.writer.write
        for block in iter_csv(csv_path, cmap, progress=progress):
            stamps, mats = encoder.encode(block)
            blobs = [(cid, mats[t].tobytes(), mats[t].shape[1]) for cid, t in zip(conns, topics)]
            for k, stamp in enumerate(stamps.tolist()):  # row by row: the file is in time order
                for cid, blob, size in blobs:
                    write(cid, stamp, blob[k * size : (k + 1) * size])
            rows += len(block)
            start = float(block.time_s[0]) if start is None else start
            end = float(block.time_s[-1])
        if rows < MIN_ROWS:  # leaving the block removes the partial bag
            raise DataError(
                f"{csv_path}: {rows} sample rows; expected at least {MIN_ROWS} for a bag (the sample rate is "
                f"measured from two steps, the validation's figures need three samples)"
            )
        info_dir = bag.folder / "import"
        info_dir.mkdir()
        shutil.copyfile(map_path, info_dir / "channel_map.yaml")
        info = {
            "source": str(csv_path),
            "sha256": _sha256(Path(csv_path)),
            "channel_map": cmap.name,
            "rows": rows,
            "start_s": start,
            "end_s": end,
            "road": road if road is not None else cmap.road,
            "cvt_reduction_ratio": cmap.cvt_reduction_ratio,
            "channels": sorted(c.channel for c in cmap.columns),
        }
        (info_dir / "info.yaml").write_text(yaml.safe_dump(info, sort_keys=False))
        bag.commit()
        counts = {t: bag.writer.message_counts()["/" + t] for t in topics}
    return {
        "bag": str(out),
        "rows": rows,
        "topics": counts,
        "channels": len(cmap.columns),
        "start_s": start,
        "end_s": end,
        "road": info["road"],
    }


def _offered_qos(topic: str) -> dict[str, Any]:
    """The QoS the sensor emulator's publishers of ``topic`` offer, as rosbag2 records it (so
    ``ros2 bag play`` of an imported bag offers what a live run does)."""
    from baja_control.graph.topics import ALL_TOPICS
    from baja_control.nodes.qos import qos_for
    from baja_control.nodes.recorder import offered_qos_dict

    return offered_qos_dict(qos_for(next(t for t in ALL_TOPICS if t.name == topic)))


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open_regular(path, origin=str(path), error=DataError) as fh:
        for piece in iter(lambda: fh.read(1 << 20), b""):
            digest.update(piece)
    return digest.hexdigest()


def import_info(bag: str | Path) -> dict:
    """The ``import/info.yaml`` of an imported bag ({} for other bags)."""
    path = Path(bag) / "import" / "info.yaml"
    if not path.is_file():
        return {}
    from baja_control.safe_yaml import load_file

    info = load_file(path, what="import record", error=FileFormatError)
    if not isinstance(info, dict):
        raise FileFormatError(f"import record '{path}': expected a mapping")
    return info
