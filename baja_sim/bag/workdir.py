"""Work directories a tool may clear: only its own entries, never a user's files or a bag.

A work directory created by a tool holds that tool's marker file (:func:`marker`, one per
tool: ``.baja-work-hil``, ``.baja-work-replay``) listing the entries the tool writes there.
Preparing it again removes exactly the entries its own marker lists; anything else in it (a
user's notes, another tool's entries) stays. An existing directory without this tool's marker
is refused, unless ``force``: then it is used as it is, provided none of the tool's entries
already exists there (they could be the user's), and nothing in it is removed. A directory
that is, contains or lies inside a protected path (the bag being replayed), or lies inside
any existing bag, is always refused.

A tool's default work directory is in the state directory (:func:`state_dir`), never beside
the bag: a bag in the repository (``bags/samples``) or on a read-only medium stays untouched.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from collections.abc import Iterable
from pathlib import Path

from baja_control.errors import ConfigError

#: Prefix of a tool's work-directory marker: ``.baja-work-<tool>``.
MARKER_PREFIX = ".baja-work-"
#: Environment variable naming the state directory (default ``$XDG_STATE_HOME/baja``, else
#: ``~/.local/state/baja``).
STATE_ENV = "BAJA_STATE_DIR"


def marker(tool: str) -> str:
    """The file name of ``tool``'s marker."""
    return f"{MARKER_PREFIX}{tool}"


def state_dir() -> Path:
    """Where the tools keep their default work directories (``$BAJA_STATE_DIR``, else the XDG state home)."""
    env = os.environ.get(STATE_ENV, "").strip()
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_STATE_HOME", "").strip()
    return (Path(xdg) if xdg else Path.home() / ".local" / "state") / "baja"


def default_work_dir(bag: str | Path, tool: str) -> Path:
    """``tool``'s default work directory for ``bag``: in :func:`state_dir`, one per bag path."""
    bag = Path(bag).resolve()
    tag = hashlib.sha1(str(bag).encode()).hexdigest()[:10]
    return state_dir() / "work" / f"{bag.name}-{tag}.{tool}"


def is_bag(directory: Path) -> bool:
    """A rosbag2 bag directory: it holds metadata.yaml or an MCAP file."""
    try:
        return directory.is_dir() and (
            (directory / "metadata.yaml").is_file() or any(p.suffix == ".mcap" for p in directory.iterdir())
        )
    except OSError:
        return False


def refuse_inside_bag(path: str | Path, option: str) -> None:
    """ConfigError if ``path`` is an existing bag or lies inside one (nothing is written into a bag)."""
    p = Path(path).expanduser().resolve()
    for d in (p, *p.parents):
        if is_bag(d):
            raise ConfigError(
                f"{option}: '{path}' is or lies inside the bag '{d}'; expected a path outside every bag "
                "(a bag is never written into)"
            )


def _overlaps(a: Path, b: Path) -> bool:
    return a == b or a in b.parents or b in a.parents


def _marked_entries(work: Path, tool: str) -> set[str] | None:
    mark = work / marker(tool)
    if not mark.is_file():
        return None
    try:
        data = json.loads(mark.read_text(encoding="utf-8"))
        return {str(e) for e in data["entries"] if "/" not in str(e) and str(e) not in ("", ".", "..")}
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(
            f"work directory '{work}': marker {marker(tool)} is unreadable; "
            "expected a directory created by this tool (remove it yourself)"
        ) from None


def prepare_work_dir(
    work: str | Path,
    entries: Iterable[str],
    tool: str,
    protected: Iterable[str | Path] = (),
    force: bool = False,
    option: str = "--work",
) -> Path:
    """Make ``work`` ready for ``tool``, which writes ``entries`` (top-level names) into it.

    Raises ConfigError naming the directory and what to do; returns the resolved path.
    """
    entries = sorted(set(entries))
    path = Path(work).expanduser().resolve()
    for p in protected:
        guarded = Path(p).resolve()
        if _overlaps(path, guarded):
            raise ConfigError(
                f"{option}: '{work}' is, contains or lies inside the bag '{p}'; "
                "expected a work directory apart from the bag (the bag is never touched)"
            )
    refuse_inside_bag(path, option)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{option}: '{work}' exists and is not a directory; expected a new or a work directory")
    if path.is_dir():
        present = set(os.listdir(path)) - {marker(tool)}
        mine = _marked_entries(path, tool)
        if mine is not None:
            for name in sorted(mine & present):
                target = path / name
                if target.is_dir() and not target.is_symlink():
                    shutil.rmtree(target)
                else:
                    target.unlink()
        elif present and not force:
            raise ConfigError(
                f"{option}: '{work}' exists, is not empty and was not created by this tool "
                f"(it holds {sorted(present)[:5]}); expected a new directory, or --force to use it "
                "(nothing in it is deleted)"
            )
        elif present:
            clash = sorted(set(entries) & present)
            if clash:
                raise ConfigError(
                    f"{option}: '{work}' already holds {clash}, which this tool would write; "
                    "expected another directory (files the tool did not create are never replaced)"
                )
    path.mkdir(parents=True, exist_ok=True)
    (path / marker(tool)).write_text(json.dumps({"entries": entries}) + "\n", encoding="utf-8")
    return path
