"""The bag of one recorder start: the configured path, or its next part when a recorder bag is there.

A recorder that respawns is started again with the same ``bag_path``. Each start writes a
bag of its own: ``<bag>`` if it does not exist, else ``<bag>.1``, ``<bag>.2``, ... (the first
number not taken), provided ``<bag>`` is a bag the recorder made. Every part is a complete
bag folder in its own right (``<bag>.N/<bag>.N.mcap``), so bag rotation and ``ros2 bag``
see each as one recorder bag. Nothing that exists is written into or removed: a ``<bag>``
that is not a recorder bag (another writer's MCAP, foreign files, a symlink, a file) is
refused with one line saying why.

A recorder bag: a directory (not a symlink) ``<name>`` holding ``<name>.mcap`` whose MCAP
header names :data:`WRITER_LIBRARY` (written when the bag starts, so a killed recording
carries it too) and besides it only what the recorder writes (metadata.yaml,
recorder_report.yaml and their temporary files).
"""

from __future__ import annotations

import io
import os
from pathlib import Path

from baja_control.atomic import is_temp_of
from baja_control.errors import ConfigError
from baja_control.recording.mcap_bag import METADATA_NAME, WRITER_LIBRARY
from baja_control.recording.report import REPORT_NAME

#: What the recorder writes beside ``<name>.mcap``; besides them only their temporary files
#: (:func:`recorder_file`: left if it died mid-write, or, for the report's, the room kept for it
#: while the bag is written).
RECORDER_FILES = (METADATA_NAME, REPORT_NAME)
MAX_PARTS = 999  # parts per configured bag path: a recorder respawning without end is stopped here


def recorder_file(name: str) -> bool:
    """Whether a file named ``name`` beside a bag's ``.mcap`` is one the recorder writes."""
    return name in RECORDER_FILES or any(is_temp_of(name, own) for own in RECORDER_FILES)


def mcap_library(path: Path) -> str | None:
    """The library field of an MCAP file's Header record; None if not a regular MCAP file (a
    symlink, a directory, unreadable)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError:
        return None
    with os.fdopen(fd, "rb") as fh:
        try:
            return header_library(fh.read(8 + 9 + 4096))
        except OSError:  # a directory opens but does not read
            return None


def header_library(head: bytes) -> str | None:
    """The library field of the Header record at the start of an MCAP file's bytes ``head`` (read
    by the mcap library); None unless ``head`` starts with the magic and a whole Header record."""
    from mcap.records import Header
    from mcap.stream_reader import StreamReader

    try:
        record = next(iter(StreamReader(io.BytesIO(head)).records))
    except Exception:  # not MCAP, a truncated or malformed record: whatever the library raises, no header
        return None
    return record.library if isinstance(record, Header) else None


def not_a_recorder_bag(path: Path) -> str | None:
    """None if ``path`` is a bag the recorder made, else why not (a phrase)."""
    if path.is_symlink() or not path.is_dir():
        return "is not a directory"
    mcap = path / f"{path.name}.mcap"
    library = mcap_library(mcap)
    if library is None:
        return f"holds no MCAP file {mcap.name}"
    if library != WRITER_LIBRARY:
        return f"holds {mcap.name} written by '{library}', not the recorder"
    extra = sorted(p.name for p in path.iterdir() if p.name != mcap.name and not recorder_file(p.name))
    if extra:
        return f"holds files the recorder does not write: {', '.join(extra[:5])}"
    return None


def bag_for_this_start(path: str | Path) -> Path:
    """``path`` if it does not exist; else the first free part ``<path>.N`` when ``path`` is a
    recorder bag; else ConfigError (one line naming the path and why)."""
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return path
    problem = not_a_recorder_bag(path)
    if problem is not None:
        raise ConfigError(
            f"bag path '{path}' already exists and {problem}; expected a new path or a bag the recorder made"
        )
    for n in range(1, MAX_PARTS + 1):
        part = path.with_name(f"{path.name}.{n}")
        if not part.exists() and not part.is_symlink():
            return part
    raise ConfigError(f"bag path '{path}': parts .1 to .{MAX_PARTS} all exist; expected a new bag path")
