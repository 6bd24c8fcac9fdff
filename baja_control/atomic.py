"""Write a file whole or not at all, and never over one that exists unless asked.

The one atomic writer of both sides (the tools' outputs, the units, the recorder's metadata
and report). The text goes to a temporary file beside the target, is flushed to disk, then
takes the target's name in one step, and the folder is flushed too: a reader, an interrupted
run or a power cut leaves the old file or the new one, never half of either. Without
``force`` the name is taken with a hard link, which fails when the target exists, so even a
file created meanwhile is not replaced. The file gets the
mode a plain ``open()`` would give it (0666 less the umask), not the 0600 of a temporary file;
an OSError (a full disk) names the target.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from baja_control.errors import ConfigError, naming_path

TEMP_SUFFIX = ".tmp"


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


def is_temp_of(candidate: str, name: str) -> bool:
    """Whether the file name ``candidate`` is a temporary file of a write to ``name`` (what an
    interrupted :func:`write_text_atomic` leaves: ``.<name>.<random>.tmp``)."""
    return candidate.startswith(f".{name}.") and candidate.endswith(TEMP_SUFFIX)


def write_text_atomic(
    path: str | Path,
    text: str,
    force: bool = False,
    option: str = "--out",
    check: Callable[[Path], None] | None = None,
) -> Path:
    """Write ``text`` (UTF-8) to ``path``; ConfigError (naming ``option``) if it exists and not
    ``force``. ``check(temporary file)`` may validate the written file before it takes the
    name (if it raises, the target is untouched)."""
    path = Path(path)
    if path.exists() and (not force or path.is_dir()):
        kind = "a directory" if path.is_dir() else "a file"
        raise ConfigError(
            f"{option}: '{path}' already exists ({kind}); expected a new file name, or --force to replace the file"
        )
    with naming_path(path):
        return _write(path, text, force, option, check)


def _write(path: Path, text: str, force: bool, option: str, check: Callable[[Path], None] | None) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMP_SUFFIX, dir=path.parent)
    try:
        chmod_as_open(fd)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        if check is not None:
            check(Path(tmp))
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
    fsync_dir(path.parent)  # the new name survives a power cut
    return path


def fsync_dir(folder: str | Path) -> None:
    """Flush a folder's entries (a rename or link in it) to disk."""
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
