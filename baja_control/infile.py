"""Open an input file only when it is a regular file.

Every file the tools read (bag files and their metadata.yaml, CSV exports, YAML
parameter files, .tir, .crg, DBC) comes through here first. A FIFO given as a file
would block the reader forever (an ``open`` for reading waits for a writer), a
character device such as ``/dev/zero`` never ends, and a directory is no file: each
is refused with a one-line error naming the path and what it is.

:func:`open_regular` opens without blocking (``O_NONBLOCK``, which a FIFO honours) and
checks the opened descriptor, so the check and the read see the same file even when
the name is replaced in between. :func:`require_regular` checks a path by ``stat``
(which never blocks) for readers that open the file themselves (rosbags, cantools,
pycrg).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

from baja_control.errors import BajaError, FileFormatError, missing_file


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _refuse(origin: str, mode: int, error: type[BajaError]) -> BajaError:
    return error(f"{origin}: is {_kind(mode)}; expected a regular file")


def require_regular(
    path: str | Path, what: str = "file", error: type[BajaError] = FileFormatError, origin: str | None = None
) -> Path:
    """``path`` when it names a regular file (symlinks followed); else ``error``, one line starting
    with ``origin`` (default ``<what> '<path>'``)."""
    path = Path(path)
    origin = origin if origin is not None else f"{what} '{path}'"
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise error(missing_file(what, path)) from None
    except OSError as exc:  # permission denied, ...
        raise error(f"{origin}: cannot read {what}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        raise _refuse(origin, mode, error)
    return path


def open_regular(
    path: str | Path, what: str = "file", error: type[BajaError] = FileFormatError, origin: str | None = None
) -> BinaryIO:
    """``path`` opened for binary reading when it is a regular file; else ``error``, one line starting
    with ``origin`` (default ``<what> '<path>'``). The open never blocks (a FIFO without a writer
    would block a plain ``open``)."""
    path = Path(path)
    origin = origin if origin is not None else f"{what} '{path}'"
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise error(missing_file(what, path)) from None
    except OSError as exc:  # permission denied, ...
        raise error(f"{origin}: cannot read {what}: {exc.strerror or exc}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise _refuse(origin, mode, error)
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_regular_text(
    path: str | Path,
    what: str = "file",
    error: type[BajaError] = FileFormatError,
    origin: str | None = None,
    errors: str = "strict",
) -> str:
    """The UTF-8 text of the regular file ``path`` (:func:`open_regular`); read errors are ``error`` too."""
    origin = origin if origin is not None else f"{what} '{path}'"
    with open_regular(path, what, error, origin) as fh:
        try:
            data = fh.read()
        except OSError as exc:
            raise error(f"{origin}: cannot read {what}: {exc.strerror or exc}") from None
    return data.decode("utf-8", errors=errors)
