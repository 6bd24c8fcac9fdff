"""Loading a DBC file and checking the messages a driver needs (shared by the damper board's
and the sensor logger's frame codecs).

Every problem is one :class:`FileFormatError` (or :class:`ConfigError` for a missing file)
naming the file and the message or signal, never a traceback.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, FileFormatError, missing_file

#: Every frame of the project's DBC files: classic CAN, 8 data bytes, 11-bit id.
FRAME_LENGTH = 8


def load_dbc(path: str | Path) -> Any:
    """The CAN database of ``path`` (cantools, strict: overlapping signals are an error)."""
    import cantools

    from baja_control.infile import require_regular

    if Path(path).exists():  # cantools opens it by name: no FIFO, device, folder
        require_regular(path, origin=f"{path}: DBC file")
    try:
        db = cantools.database.load_file(str(path), database_format="dbc", strict=True)
    except FileNotFoundError:
        raise ConfigError(missing_file("DBC file", path)) from None
    except Exception as exc:
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise FileFormatError(f"{path}: not a readable DBC file: {first}") from None
    if not isinstance(db, cantools.database.can.Database):  # database_format="dbc" gives a CAN database
        raise FileFormatError(f"{path}: not a CAN database; expected a DBC file")
    return db


def required_message(
    db: Any, path: str | Path, name: str, signals: Sequence[str], needed: Mapping[str, Any], owner: str
) -> Any:
    """Message ``name`` of ``db`` with every one of ``signals``, an 8-byte standard frame.
    ``needed``: every message the caller needs, ``owner`` whose they are ("the board's"),
    both named in the error."""
    try:
        msg = db.get_message_by_name(name)
    except KeyError:
        raise FileFormatError(f"{path}: message '{name}' missing; expected {owner} messages {sorted(needed)}") from None
    have = {s.name for s in msg.signals}
    missing = [s for s in signals if s not in have]
    if missing:
        raise FileFormatError(f"{path}: message '{name}' lacks signals {missing}")
    if msg.length != FRAME_LENGTH or msg.is_extended_frame:
        raise FileFormatError(
            f"{path}: message '{name}' is {msg.length} bytes"
            f"{' extended' if msg.is_extended_frame else ''}; expected an 8-byte "
            "standard (11-bit) frame"
        )
    return msg
