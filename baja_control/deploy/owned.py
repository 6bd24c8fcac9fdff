"""Write files that this tool owns, and only those.

Every file written starts with a marker line holding the SHA-256 of the rest of the file.
A file is replaced only when its marker is there and still matches its text, i.e. it is
exactly what this tool wrote last time; a file without the marker (someone else's unit)
or with a changed text (a hand edit) is refused unless ``force``. Writes are atomic (a
temporary file beside the target, then a rename).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from baja_control.atomic import write_text_atomic
from baja_control.errors import ConfigError

MARK = "# written by baja-deploy; edit the template or deploy.yaml and run it again. sha256="


def digest(body: str) -> str:
    return hashlib.sha256(body.encode("utf-8")).hexdigest()


def marked(body: str) -> str:
    """``body`` with the ownership marker line in front."""
    return f"{MARK}{digest(body)}\n{body}"


def owner_state(path: Path) -> str:
    """'absent', 'ours' (marker matches the text), 'edited' (marker, text changed) or 'foreign'."""
    if not path.exists():
        return "absent"
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return "foreign"
    first, _, body = text.partition("\n")
    if not first.startswith(MARK):
        return "foreign"
    return "ours" if first[len(MARK) :] == digest(body) else "edited"


@dataclass(frozen=True)
class Planned:
    path: Path
    action: str  # 'create', 'replace', 'unchanged', 'force-replace'


def plan(path: Path, body: str, force: bool) -> Planned:
    """What writing ``body`` to ``path`` would do; ConfigError if it may not."""
    state = owner_state(path)
    if state == "absent":
        return Planned(path, "create")
    if state == "ours":
        current = path.read_text(encoding="utf-8")
        return Planned(path, "unchanged" if current == marked(body) else "replace")
    if force:
        return Planned(path, "force-replace")
    why = "was not written by baja-deploy" if state == "foreign" else "was edited since baja-deploy wrote it"
    raise ConfigError(f"'{path}' {why}; nothing written. Expected a file of baja-deploy's, or --force to replace it")


def write(planned: Planned, body: str) -> None:
    if planned.action == "unchanged":
        return
    write_text_atomic(planned.path, marked(body), force=planned.action != "create", option="unit")
