"""Project exceptions.

Every input check raises one of these (never ``assert``), so callers can catch
the project's errors without swallowing programming errors. Each subclasses
the builtin a caller would expect (``ValueError`` / ``TypeError``).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager


class BajaError(Exception):
    """Base of every error raised on purpose by the baja packages."""


class ConfigError(BajaError, ValueError):
    """A configuration file or parameter value is malformed or out of range.

    The message names the file (or origin), the key, the offending value and
    what was expected.
    """


class ConfigTypeError(ConfigError, TypeError):
    """A configuration value has the wrong type (e.g. a string for a float)."""


class DataError(BajaError, ValueError):
    """Measured or generated data cannot be used (NaN, non-increasing time,
    too few samples, missing channels, ...)."""


class ModelInputError(BajaError, ValueError):
    """A model was called with inputs outside its domain (shape, sign, range)."""


class FileFormatError(BajaError, ValueError):
    """A file (.tir, .crg, bag, CSV) does not follow its format."""


#: Longest text of one value quoted in an error message [characters].
BRIEF_CHARS = 80


def brief(value: object, limit: int = BRIEF_CHARS) -> str:
    """``repr(value)`` capped in depth, items and length, for error messages.

    A value from a hostile file can be huge (a YAML alias bomb shares one list a billion
    times) or deeply nested; a plain ``repr`` would then take minutes and gigabytes. This
    looks at most a few levels and items deep and cuts the text at ``limit`` characters.
    """
    import reprlib

    r = reprlib.Repr()
    r.maxlevel, r.maxdict, r.maxlist, r.maxtuple, r.maxset = 3, 4, 6, 6, 6
    r.maxstring, r.maxother, r.maxlong = limit, limit, 40
    text = r.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def missing_file(what: object, path: object, expected: str | None = None, kind: str = "file") -> str:
    """The one wording of an input that is not there, for every command and loader:
    ``<what>: '<path>': no such file[; <expected>]``. ``what``: the option or field that named
    it (``--vehicle``, ``graph.vehicle_file``) or, where none did, the kind of file (``bag``);
    ``kind``: ``directory`` for a missing directory."""
    return f"{what}: '{path}': no such {kind}" + (f"; {expected}" if expected else "")


def os_error_line(exc: OSError) -> str:
    """One line for an operating-system error: the path(s), the reason and the errno name,
    e.g. ``'/media/usb/drive1.mcap': No space left on device (ENOSPC)``."""
    import errno as errno_names

    name = errno_names.errorcode.get(exc.errno or 0, "")
    reason = exc.strerror or str(exc) or type(exc).__name__
    code = f" ({name})" if name else ""
    if exc.filename is None:
        return f"{reason}{code}"
    where = f"'{exc.filename}'" + ("" if exc.filename2 is None else f" -> '{exc.filename2}'")
    return f"{where}: {reason}{code}"


@contextmanager
def naming_path(path: object) -> Iterator[None]:
    """``with naming_path(path): ...``: an OSError raised inside without a file name (a
    ``write`` on an open file, a ``flush`` or ``fsync`` on a full disk) leaves with ``path``
    as its ``filename``, so the error the user sees names the file that failed."""
    try:
        yield
    except OSError as exc:
        if exc.filename is None:
            exc.filename = str(path)
        raise


class CanFrameError(DataError):
    """A CAN frame cannot be used: wrong length, checksum, counter or a value out of range.

    ``kind`` says which check failed (``"length"``, ``"checksum"``, ``"counter"``,
    ``"range"``) so a receiver can count each kind.
    """

    def __init__(self, message: str, kind: str) -> None:
        super().__init__(message)
        self.kind = kind
