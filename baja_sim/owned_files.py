"""Files a tool writes into a directory it shares with the user (plots beside a sweep, the
validation figures): the tool replaces only files it wrote there itself.

Each tool keeps its own list in the directory (``.baja-<tool>-files``, JSON). Before a file is
written, :func:`claim` refuses a name that exists and is not on that list (a user's PNG, another
tool's figure), whatever ``--force`` says, and a directory inside a bag; then it adds the name.
"""

from __future__ import annotations

import json
from pathlib import Path

from baja_control.errors import ConfigError


def list_name(tool: str) -> str:
    """The file that lists what ``tool`` wrote in a directory."""
    return f".baja-{tool}-files"


def _listed(directory: Path, tool: str) -> set[str]:
    path = directory / list_name(tool)
    if not path.is_file():
        return set()
    try:
        names = json.loads(path.read_text(encoding="utf-8"))["files"]
        return {str(n) for n in names}
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(f"'{path}' is unreadable; expected the list of files baja {tool} wrote there") from None


def claim(path: str | Path, tool: str, option: str = "--plot") -> Path:
    """Make ``path`` writable for ``tool``: ConfigError if it exists and ``tool`` did not write it,
    or if its directory is (inside) a bag; else record it as ``tool``'s and return it."""
    from baja_control.atomic import write_text_atomic
    from baja_sim.bag.workdir import refuse_inside_bag

    path = Path(path)
    directory = path.parent
    refuse_inside_bag(directory, option)
    directory.mkdir(parents=True, exist_ok=True)
    listed = _listed(directory, tool)
    if path.name in listed:
        return path
    if path.exists() or path.is_symlink():
        raise ConfigError(
            f"{option}: '{path}' exists and was not written by baja {tool}; expected a directory without it "
            "(a file the tool did not write is never replaced)"
        )
    body = json.dumps({"files": sorted(listed | {path.name})}) + "\n"
    write_text_atomic(directory / list_name(tool), body, force=True, option=option)
    return path
