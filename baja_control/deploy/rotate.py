"""Keep the ROS logs and the bags of the vehicle computer within their budgets.

Bags: only a bag the project's recorder created is ever removed. The recorder
(:class:`baja_control.recording.mcap_bag.BagWriter`) makes a new directory ``<name>`` holding
``<name>.mcap`` (whose MCAP header names the writer library
``baja_control.recording.mcap_bag``, written when the bag starts, so even a killed
recording carries it) and, once closed, ``metadata.yaml``. A directory with anything else
in it, or whose MCAP header names another writer, is not a recorder bag: it is kept and
reported. The newest bag (possibly being recorded) and any bag changed in the last
``min_age_s`` are never removed. The oldest bags go first while the total size or count
is over budget.

Logs: the files and launch directories under the ROS log directory (``ROS_LOG_DIR``, the
service's own); the oldest go first while over the byte budget, and any older than the
age limit.
"""

from __future__ import annotations

import shutil
import struct
import time
from dataclasses import dataclass, field
from pathlib import Path

from baja_control.deploy.params import DeployParams

RECORDER_LIBRARY = "baja_control.recording.mcap_bag"
MCAP_MAGIC = b"\x89MCAP0\r\n"
_HEADER_OPCODE = 0x01
RECORDER_FILES = ("metadata.yaml",)  # beside <name>.mcap
MIN_AGE_S = 60.0


def mcap_library(path: Path) -> str | None:
    """The library field of an MCAP file's Header record, None if not an MCAP file."""
    try:
        with path.open("rb") as fh:
            head = fh.read(8 + 9 + 4096)
    except OSError:
        return None
    if not head.startswith(MCAP_MAGIC) or len(head) < 17 or head[8] != _HEADER_OPCODE:
        return None
    (length,) = struct.unpack_from("<Q", head, 9)
    body = head[17 : 17 + min(length, 4096)]
    try:
        (n_profile,) = struct.unpack_from("<I", body, 0)
        (n_library,) = struct.unpack_from("<I", body, 4 + n_profile)
        raw = body[8 + n_profile : 8 + n_profile + n_library]
    except struct.error:
        return None
    if len(raw) != n_library:
        return None
    return raw.decode("utf-8", errors="replace")


def recorder_bag_problem(path: Path) -> str | None:
    """None if ``path`` is a bag the recorder created, else why it is not."""
    if not path.is_dir() or path.is_symlink():
        return "not a directory"
    mcap = path / f"{path.name}.mcap"
    library = mcap_library(mcap)
    if library is None:
        return f"no MCAP file {mcap.name}"
    if library != RECORDER_LIBRARY:
        return f"{mcap.name} was written by '{library}', not the recorder"
    extra = sorted(p.name for p in path.iterdir() if p.name not in (mcap.name, *RECORDER_FILES))
    if extra:
        return f"holds files the recorder does not write: {extra[:5]}"
    return None


def tree_size(path: Path) -> int:
    if path.is_file() or path.is_symlink():
        return path.lstat().st_size
    return sum(p.lstat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def newest_mtime(path: Path) -> float:
    times = [path.lstat().st_mtime]
    if path.is_dir():
        times += [p.lstat().st_mtime for p in path.rglob("*")]
    return max(times)


@dataclass
class Rotation:
    removed: list[str] = field(default_factory=list)
    kept_foreign: list[str] = field(default_factory=list)  # "path: why"
    bag_bytes: int = 0
    bag_count: int = 0
    log_bytes: int = 0


def _remove(path: Path, dry_run: bool, out: Rotation) -> None:
    out.removed.append(str(path))
    if dry_run:
        return
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def rotate_bags(
    bag_dir: Path,
    max_bytes: int,
    max_count: int,
    now: float,
    dry_run: bool = False,
    out: Rotation | None = None,
    min_age_s: float = MIN_AGE_S,
) -> Rotation:
    out = out or Rotation()
    if not bag_dir.is_dir():
        return out
    bags: list[tuple[float, Path, int]] = []
    for entry in sorted(bag_dir.iterdir()):
        problem = recorder_bag_problem(entry)
        if problem is not None:
            out.kept_foreign.append(f"{entry}: {problem}")
            continue
        bags.append((newest_mtime(entry), entry, tree_size(entry)))
    bags.sort()
    total, count = sum(b[2] for b in bags), len(bags)
    for mtime, path, size in bags[:-1]:  # never the newest
        if total <= max_bytes and count <= max_count:
            break
        if now - mtime < min_age_s:
            continue
        _remove(path, dry_run, out)
        total, count = total - size, count - 1
    out.bag_bytes, out.bag_count = total, count
    return out


def rotate_logs(
    log_dir: Path,
    max_bytes: int,
    max_age_s: float,
    now: float,
    dry_run: bool = False,
    out: Rotation | None = None,
    min_age_s: float = MIN_AGE_S,
) -> Rotation:
    out = out or Rotation()
    if not log_dir.is_dir():
        return out
    entries = sorted((newest_mtime(p), p, tree_size(p)) for p in log_dir.iterdir() if not p.is_symlink())
    total = sum(e[2] for e in entries)
    for mtime, path, size in entries:
        if now - mtime < min_age_s:
            continue  # a log being written
        if total > max_bytes or now - mtime > max_age_s:
            _remove(path, dry_run, out)
            total -= size
    out.log_bytes = total
    return out


def rotate(params: DeployParams, dry_run: bool = False, now: float | None = None) -> Rotation:
    now = time.time() if now is None else now
    out = rotate_bags(params.bag_dir, params.bag_budget_bytes, params.bag_budget_count, now, dry_run)
    return rotate_logs(params.ros_log_dir, params.log_budget_bytes, params.log_max_age_s, now, dry_run, out)
