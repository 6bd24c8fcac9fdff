"""Values that reach a systemd unit: checked as hostile input, then quoted as systemd reads them.

A value from deploy.yaml or the command line ends up in a unit line (``User=``,
``Environment=``, an ``ExecStartPre=`` argument) and, through it, in a program's argv.
Two lines of defence:

1. :func:`check_path` and :func:`check_name` refuse anything outside a small alphabet
   (letters, digits, ``. _ - + /``; names without ``/``): no ``$`` (systemd's variable
   expansion, the shell's command substitution), no quotes or backslash (systemd's and
   the shell's quoting), no ``%`` (systemd's specifiers), no whitespace, newline or control
   character (systemd splits words and lines on them), no relative path where a path is
   expected and no ``..`` component. The error is one line naming the key, the value
   and what is expected.
2. :func:`exec_word` and :func:`environment` quote what they are given the way
   systemd.service(5) reads an ``Exec*=`` word and systemd.exec(5) an ``Environment=``
   assignment: double quotes around anything outside the plain alphabet, ``\\`` and ``"``
   escaped, ``%`` as ``%%`` (specifiers), ``$`` as ``$$`` (variables). A checked value
   needs none of it, so the units read plainly; the quoting keeps a future value that
   bypasses a check from becoming syntax.

No value is ever put inside a ``bash -c`` script: the scripts of the units are constant
text, and values reach them as positional arguments (``bash -c 'script' name arg...``),
which the shell never parses.
"""

from __future__ import annotations

import re
from pathlib import PurePosixPath

from baja_control.errors import ConfigError, brief

# \Z, not $: "$" also matches before a final newline
_PLAIN = re.compile(r"^[A-Za-z0-9._+/-]+\Z")
_NAME = re.compile(r"^[A-Za-z0-9._+-]+\Z")
_PATH_WHAT = "an absolute path of letters, digits and '._+-/' without '..' components"
_REL_WHAT = "a relative path of letters, digits and '._+-/' without '..' components"


def _bad_chars(value: str, allowed: re.Pattern[str]) -> str:
    """The characters of ``value`` outside ``allowed``, each once, as a readable list."""
    seen: list[str] = []
    for ch in value:
        if not allowed.match(ch) and ch not in seen:
            seen.append(ch)
    return ", ".join(repr(c) for c in seen[:8])


def check_path(where: str, value: object, *, relative: bool = False) -> str:
    """``value`` if it is a plain path (absolute, or relative when ``relative``); ConfigError otherwise.

    ``where`` names the origin and key, e.g. ``"deploy.yaml: key 'state_dir'"``.
    """
    what = _REL_WHAT if relative else _PATH_WHAT
    if not isinstance(value, str) or not value:
        raise ConfigError(f"{where}: value {brief(value)} is not a path; expected {what}")
    if not _PLAIN.match(value):
        raise ConfigError(
            f"{where}: value {brief(value)} holds {_bad_chars(value, _PLAIN)}, which systemd or a shell would "
            f"interpret; expected {what}"
        )
    path = PurePosixPath(value)
    if path.is_absolute() == relative:
        kind = "absolute" if relative else "relative"
        raise ConfigError(f"{where}: value {brief(value)} is {kind}; expected {what}")
    if ".." in path.parts:
        raise ConfigError(f"{where}: value {brief(value)} has a '..' component; expected {what}")
    return value


def check_name(where: str, value: object, pattern: re.Pattern[str] = _NAME, what: str = "") -> str:
    """``value`` if it is a plain name matching ``pattern``; ConfigError otherwise."""
    what = what or "a name of letters, digits and '._+-'"
    if not isinstance(value, str) or not pattern.match(value) or not _NAME.match(value):
        raise ConfigError(f"{where}: value {brief(value)} is not a plain name; expected {what}")
    return value


def _refuse_lines(value: str) -> None:
    if any(ord(c) < 0x20 or ord(c) == 0x7F for c in value):
        raise ConfigError(f"unit value {brief(value)} holds a newline or control character; expected one line")


def exec_word(value: str) -> str:
    """``value`` as one word of an ``Exec*=`` line (systemd.service(5) "Command lines")."""
    _refuse_lines(value)
    if _PLAIN.match(value):
        return value
    inner = value.replace("\\", "\\\\").replace('"', '\\"').replace("%", "%%").replace("$", "$$")
    return f'"{inner}"'


def environment(name: str, value: str) -> str:
    """The right-hand side of ``Environment=`` setting ``name`` to ``value`` (systemd.exec(5))."""
    if not re.fullmatch(r"[A-Z_][A-Z0-9_]*", name):
        raise ConfigError(f"environment variable name {brief(name)}; expected [A-Z_][A-Z0-9_]*")
    _refuse_lines(value)
    if _PLAIN.match(value):
        return f"{name}={value}"
    # Environment= expands specifiers but not variables; '$' stays as it is.
    inner = value.replace("\\", "\\\\").replace('"', '\\"').replace("%", "%%")
    return f'"{name}={inner}"'
