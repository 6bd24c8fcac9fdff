"""Write a file whole or not at all, and never over one that exists unless asked.

The text goes to a temporary file beside the target, is flushed to disk, then takes the
target's name in one step: a reader (or an interrupted run) sees the old file or the new
one, never half of either. Without ``force`` the name is taken with a hard link, which fails
when the target exists, so even a file created meanwhile is not replaced. The file gets the
mode a plain ``open()`` would give it (0666 less the umask), not the 0600 of a temporary file;
an OSError (a full disk) names the target.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from baja_control.errors import ConfigError, naming_path


def current_umask() -> int:
    """The process's file mode creation mask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def chmod_as_open(fd_or_path: int | str | Path) -> None:
    """Give a temporary file (``mkstemp`` makes 0600) the mode ``open()`` would: 0666 & ~umask."""
    mode = 0o666 & ~current_umask()
    if isinstance(fd_or_path, int):
        os.fchmod(fd_or_path, mode)
    else:
        os.chmod(fd_or_path, mode)


def write_text_atomic(path: str | Path, text: str, force: bool = False, option: str = "--out") -> Path:
    """Write ``text`` (UTF-8) to ``path``; ConfigError if it exists and not ``force``."""
    path = Path(path)
    if path.exists() and (not force or path.is_dir()):
        kind = "a directory" if path.is_dir() else "a file"
        raise ConfigError(
            f"{option}: '{path}' already exists ({kind} this command did not write); "
            "expected a new file name, or --force to replace the file"
        )
    with naming_path(path):
        return _write(path, text, force, option)


def _write(path: Path, text: str, force: bool, option: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        chmod_as_open(fd)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        if force:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise ConfigError(f"{option}: '{path}' appeared while writing; nothing replaced") from None
            except OSError:  # no hard links on this file system: the check above stands
                os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
