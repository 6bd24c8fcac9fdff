"""Checks shared by the calibration's YAML tables (``parameters:`` and ``targets:``): a
top-level list of mappings with a fixed set of keys, and finite numbers. Every error
names the file, the entry and what was expected (ConfigError, one line)."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

from baja_control.errors import ConfigError


def table_entries(data: Any, origin: str, table: str, keys: Sequence[str]) -> Iterator[tuple[int, Mapping]]:
    """(index, entry) of the non-empty list ``data[table]``, each entry checked to have
    exactly ``keys``."""
    if not isinstance(data, Mapping) or table not in data:
        raise ConfigError(f"{origin}: expected a mapping with a '{table}' list at the top level")
    rows = data[table]
    if not isinstance(rows, list) or not rows:
        raise ConfigError(f"{origin}: '{table}' = {rows!r}; expected a non-empty list of entries")
    for i, row in enumerate(rows):
        where = f"{origin}: {table}[{i}]"
        if not isinstance(row, Mapping):
            raise ConfigError(f"{where}: value {row!r}; expected a mapping with keys {list(keys)}")
        extra = sorted(set(row) - set(keys))
        missing = [k for k in keys if k not in row]
        if extra or missing:
            raise ConfigError(
                f"{where}: {'unknown key ' + repr(extra[0]) if extra else 'missing key ' + repr(missing[0])}; "
                f"expected keys {list(keys)}"
            )
        yield i, row


def finite_number(v: Any, where: str, name: str) -> float:
    """``v`` as a float if it is a finite int or float (not a bool), else ConfigError."""
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise ConfigError(f"{where}: '{name}' = {v!r}; expected a finite number")
    return float(v)
