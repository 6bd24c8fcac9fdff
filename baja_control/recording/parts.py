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

import struct
from pathlib import Path

from baja_control.errors import ConfigError

WRITER_LIBRARY = "baja_control.recording.mcap_bag"  # the MCAP header's library field (mcap_bag.BagWriter)
RECORDER_FILES = ("metadata.yaml", "recorder_report.yaml", ".metadata.yaml.tmp", ".recorder_report.yaml.tmp")
MAX_PARTS = 999  # parts per configured bag path: a recorder respawning without end is stopped here
_MCAP_MAGIC = b"\x89MCAP0\r\n"


def _library(mcap: Path) -> str | None:
    """The library field of the MCAP Header record of ``mcap``; None if unreadable or not MCAP."""
    if mcap.is_symlink() or not mcap.is_file():
        return None
    try:
        with mcap.open("rb") as fh:
            head = fh.read(8 + 9 + 4096)
    except OSError:
        return None
    if not head.startswith(_MCAP_MAGIC) or len(head) < 17 or head[8] != 0x01:
        return None
    try:
        (n_profile,) = struct.unpack_from("<I", head, 17)
        (n_library,) = struct.unpack_from("<I", head, 21 + n_profile)
    except struct.error:
        return None
    raw = head[25 + n_profile : 25 + n_profile + n_library]
    return raw.decode("utf-8", errors="replace") if len(raw) == n_library else None


def not_a_recorder_bag(path: Path) -> str | None:
    """None if ``path`` is a bag the recorder made, else why not (a phrase)."""
    if path.is_symlink() or not path.is_dir():
        return "is not a directory"
    mcap = path / f"{path.name}.mcap"
    library = _library(mcap)
    if library is None:
        return f"holds no MCAP file {mcap.name}"
    if library != WRITER_LIBRARY:
        return f"holds {mcap.name} written by '{library}', not the recorder"
    extra = sorted(p.name for p in path.iterdir() if p.name not in (mcap.name, *RECORDER_FILES))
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
