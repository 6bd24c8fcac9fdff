"""Write a small text file atomically: a reader sees the old state or the whole new file, never a part."""

from __future__ import annotations

import os
from pathlib import Path


def temp_name(name: str) -> str:
    """The name of the temporary file :func:`atomic_write_text` writes beside ``name`` (left by a crash)."""
    return f".{name}.tmp"


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through a temp file in the same folder, fsync, rename.

    The folder is fsynced too, so after a power cut the rename is either there or not.
    """
    path = Path(path)
    tmp = path.with_name(temp_name(path.name))
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
