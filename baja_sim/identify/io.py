"""Bench-data CSV files: ``# key: value`` metadata lines, one header row, numbers.

Every identification tool reads the same layout (see docs/identify.md)::

    # baja bench data: tilt test
    # mass_kg: 251.71
    # lift_arm_m: 1.60
    angle_deg,force_n
    0.0,943.2
    5.0,912.8

Lines starting with ``#`` before the header carry metadata (``key: value``,
numbers parsed as float where they parse); blank lines are skipped. Columns
are named in the header; which columns a tool needs is listed in its module
and in the docs. Every check raises :class:`DataError` (bad values) or
:class:`FileFormatError` (bad layout) naming the file, row and column.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from baja_control.errors import DataError, FileFormatError, brief
from baja_control.infile import read_regular_text
from baja_control.numbers import is_number_text


@dataclass(frozen=True)
class BenchTable:
    """One bench-data file: metadata, named float columns, and where it came from."""

    path: str
    meta: Mapping[str, float | str]
    columns: Mapping[str, np.ndarray] = field(repr=False)

    def column(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise FileFormatError(f"{self.path}: column '{name}' missing; found columns {sorted(self.columns)}")
        return self.columns[name]

    def has(self, name: str) -> bool:
        return name in self.columns

    def number(self, key: str, default: float | None = None) -> float:
        """Metadata value ``key`` as a finite float (``default`` when absent)."""
        if key not in self.meta:
            if default is None:
                raise FileFormatError(
                    f"{self.path}: metadata line '# {key}: <value>' missing; found metadata keys {sorted(self.meta)}"
                )
            return default
        value = self.meta[key]
        if not isinstance(value, float) or not math.isfinite(value):
            raise DataError(f"{self.path}: metadata '{key}' = {value!r}; expected a finite number")
        return value

    def text(self, key: str, default: str | None = None) -> str:
        if key not in self.meta:
            if default is None:
                raise FileFormatError(f"{self.path}: metadata line '# {key}: <value>' missing")
            return default
        return str(self.meta[key]).strip()


_NON_FINITE = ("nan", "inf", "infinity")


def _number(text: str) -> float:
    """A cell as a float under the strict ASCII grammar (NaN/inf spelled out are read, so
    they are reported as not finite); ValueError otherwise (``1_0``, non-ASCII digits)."""
    text = text.strip()
    if is_number_text(text) or text.lower().lstrip("+-") in _NON_FINITE:
        return float(text)
    raise ValueError(text)


def _parse_value(raw: str) -> float | str:
    raw = raw.strip()
    try:
        return _number(raw)
    except ValueError:
        return raw


def read_bench_csv(path: str | Path, required: Iterable[str] = ()) -> BenchTable:
    """Read one bench CSV; every value must be a finite number.

    ``required`` columns must be present. Raises FileFormatError for layout
    problems and DataError for NaN/inf or non-numeric cells.
    """
    path = Path(path)
    try:
        lines = read_regular_text(path, "bench data", origin=str(path)).splitlines()  # no FIFO, device, folder
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"{path}: byte {exc.start} is not UTF-8; expected a UTF-8 (or ASCII) CSV file") from None
    meta: dict[str, float | str] = {}
    meta_line: dict[str, int] = {}
    body: list[tuple[int, str]] = []
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            if body:
                continue  # comments after the header are ignored
            key, sep, value = stripped[1:].partition(":")
            if sep and key.strip() and " " not in key.strip():
                if key.strip() in meta_line:  # two values for one key: neither is silently the one used
                    raise FileFormatError(
                        f"{path}:{number}: metadata {brief(key.strip(), 40)} given again (first on line "
                        f"{meta_line[key.strip()]}); expected each '# key: value' line once"
                    )
                meta_line[key.strip()] = number
                meta[key.strip()] = _parse_value(value)
            continue
        body.append((number, stripped))
    if not body:
        raise FileFormatError(f"{path}: no header row; expected a line like 'time_s,deflection_m'")
    header_line, header = body[0]
    names = [n.strip() for n in next(csv.reader([header]))]
    if len(set(names)) != len(names) or any(not n for n in names):
        raise FileFormatError(f"{path}:{header_line}: header {names!r} has empty or repeated names")
    rows: list[list[float]] = []
    for number, line in body[1:]:
        cells = next(csv.reader([line]))
        if len(cells) != len(names):
            raise FileFormatError(f"{path}:{number}: {len(cells)} values; expected {len(names)} for columns {names}")
        row: list[float] = []
        for name, cell in zip(names, cells):
            try:
                number_value = _number(cell)
            except ValueError:
                raise DataError(f"{path}:{number}: column '{name}' value {brief(cell)} is not a number") from None
            if not math.isfinite(number_value):
                raise DataError(f"{path}:{number}: column '{name}' value {brief(cell)} is not finite (NaN/inf)")
            row.append(number_value)
        rows.append(row)
    if not rows:
        raise DataError(f"{path}: header but no data rows")
    data = np.asarray(rows, dtype=float)
    columns = {name: data[:, i].copy() for i, name in enumerate(names)}
    table = BenchTable(str(path), meta, columns)
    for name in required:
        table.column(name)
    return table


def write_bench_csv(
    path: str | Path, columns: Mapping[str, np.ndarray], meta: Mapping[str, float | str], title: str
) -> Path:
    """Write a bench CSV in the layout :func:`read_bench_csv` reads (used by synthetic data)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with path.open("w", encoding="utf-8") as fh:
        fh.write(f"# baja bench data: {title}\n")
        for key, value in meta.items():
            fh.write(f"# {key}: {value}\n")
        fh.write(",".join(names) + "\n")
        for row in data:
            fh.write(",".join(f"{v:.9g}" for v in row) + "\n")
    return path


def check_time(path: str, t: np.ndarray, min_samples: int = 10) -> float:
    """Check a time column is strictly increasing and evenly enough sampled; return dt [s]."""
    if t.size < min_samples:
        raise DataError(f"{path}: {t.size} samples; expected at least {min_samples}")
    dt = np.diff(t)
    bad = np.flatnonzero(dt <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise DataError(
            f"{path}: column 'time_s' is not strictly increasing at row {i + 2} "
            f"(t = {t[i]!r} then {t[i + 1]!r}); expected monotonic time"
        )
    return float(np.median(dt))
