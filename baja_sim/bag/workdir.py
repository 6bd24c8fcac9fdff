"""Work directories a tool may clear: only its own entries, never a user's files or a bag.

A work directory created by a tool holds a marker file (:data:`MARKER`) listing the entries
the tool writes there. Preparing it again removes exactly those entries; anything else in
it (a user's notes) stays. An existing directory without the marker is refused, unless
``force``: then it is used as it is, provided none of the tool's entries already exists
there (they could be the user's), and nothing in it is removed. A directory that is,
contains or lies inside a protected path (the bag being replayed) is always refused.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Iterable
from pathlib import Path

from baja_control.errors import ConfigError

MARKER = ".baja-work"


def _overlaps(a: Path, b: Path) -> bool:
    return a == b or a in b.parents or b in a.parents


def _marked_entries(work: Path) -> set[str] | None:
    marker = work / MARKER
    if not marker.is_file():
        return None
    try:
        data = json.loads(marker.read_text(encoding="utf-8"))
        return {str(e) for e in data["entries"] if "/" not in str(e) and str(e) not in ("", ".", "..")}
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(
            f"work directory '{work}': marker {MARKER} is unreadable; "
            "expected a directory created by this tool (remove it yourself)"
        ) from None


def prepare_work_dir(
    work: str | Path,
    entries: Iterable[str],
    protected: Iterable[str | Path] = (),
    force: bool = False,
    own_default: bool = False,
    option: str = "--work",
) -> Path:
    """Make ``work`` ready for a tool that writes ``entries`` (top-level names) into it.

    ``own_default``: ``work`` is the path the tool derives by itself (e.g. ``.<bag>.replay``),
    so its ``entries`` are the tool's even without a marker (directories from older versions).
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
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{option}: '{work}' exists and is not a directory; expected a new or a work directory")
    if path.is_dir():
        present = set(os.listdir(path)) - {MARKER}
        mine = _marked_entries(path)
        if mine is None and own_default:
            mine = set(entries)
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
    (path / MARKER).write_text(json.dumps({"entries": entries}) + "\n", encoding="utf-8")
    return path
