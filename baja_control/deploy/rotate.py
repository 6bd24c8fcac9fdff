"""Keep the ROS logs and the bags of the vehicle computer within their budgets, removing only their own.

Bags (``<state_dir>/bags``). A recorder bag is a directory ``<name>`` (not a symlink) holding
``<name>.mcap``, a regular file whose MCAP header names the recorder's writer
(:data:`~baja_control.recording.mcap_bag.WRITER_LIBRARY`, written when the bag starts, so a
killed recording carries it too), and besides it at most the files the recorder writes:
``metadata.yaml`` (at close), ``recorder_report.yaml`` (after it) and the temporary file of
each (a crash between the write and the rename). Anything else, a symlink among them
included, makes the directory foreign: kept and reported. While the total size or count of
the recorder bags is over budget, the oldest (newest change of any of its files) is removed,
file by file, then its directory, never following a symlink.

The active bag (being recorded) is never removed. Three witnesses, any one suffices:
the recorder's writer holds an exclusive ``flock(2)`` on its ``.mcap`` while the bag is open
(the kernel drops it at close or at the process's death, even by SIGKILL), so a bag whose
``.mcap`` cannot be share-locked is active; a bag changed within ``min_age_s`` (60 s) is
active (a running recorder flushes at least every 0.5 s, and writes its report right after
it released the lock with metadata.yaml; this rule alone covers a file system without
locks); and the newest bag is kept whatever its state (the last run is the one a team
looks at first).

Logs (``<log_dir>/ros``, the service's ``ROS_LOG_DIR``). Only what the stack writes is
removed: rcl's log files ``<executable>_<pid>_<ms since epoch>.log`` and launch's
directories ``<YYYY-MM-DD-HH-MM-SS-ffffff>-<host>-<pid>`` holding only ``*.log`` files
(``launch.log``, ``<process>.log``, ``<process>-stdout.log``, ...), each owned by the user
rotation runs as (the service user). A log changed within ``min_age_s``, or whose writer's
pid (in its name) is alive, is being written and is kept. Anything else (another name, owner
or kind, a symlink) is kept and reported. The oldest go first while the total is over the byte
budget, and every one older than the age limit.

The directories are opened once without following a symlink (``O_NOFOLLOW``) and every
operation below them is relative to that descriptor, so a directory swapped for a symlink
meanwhile cannot redirect a removal.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import stat
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from baja_control.deploy.params import DeployParams
from baja_control.recording.mcap_bag import WRITER_LIBRARY
from baja_control.recording.parts import header_library, recorder_file

RECORDER_LIBRARY = WRITER_LIBRARY
MIN_AGE_S = 60.0
RCL_LOG = re.compile(r"^(?P<exe>[A-Za-z0-9_.+-]+)_(?P<pid>[0-9]+)_[0-9]{10,}\.log\Z")
LAUNCH_DIR = re.compile(r"^[0-9]{4}(-[0-9]{2}){5}-[0-9]{6}-[A-Za-z0-9._-]+-(?P<pid>[0-9]+)\Z")
LAUNCH_FILE = re.compile(r"^[A-Za-z0-9_.+-]+\.log\Z")
_DIR_FLAGS = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC


@dataclass
class Rotation:
    """What one rotation did; paths as text."""

    removed: list[str] = field(default_factory=list)
    kept_foreign: list[str] = field(default_factory=list)  # "path: why" (not the recorder's / the stack's)
    kept_active: list[str] = field(default_factory=list)  # "path: why" (being written)
    errors: list[str] = field(default_factory=list)  # "path: why" (a removal that failed)
    bag_bytes: int = 0
    bag_count: int = 0
    log_bytes: int = 0


@dataclass(frozen=True)
class Entry:
    """A removable bag or log: its name in the rotated directory, size [B], newest change [s, epoch]."""

    name: str
    size: int
    mtime: float
    files: tuple[str, ...]  # for a directory: the files inside, removed one by one; () for a file
    active: str = ""  # why it is being written, '' if not


@contextmanager
def _dir(name: str | Path, dir_fd: int | None = None) -> Iterator[int]:
    """A descriptor of directory ``name`` (OSError ELOOP/ENOTDIR if a symlink or not a directory)."""
    fd = os.open(name, _DIR_FLAGS, dir_fd=dir_fd)
    try:
        yield fd
    finally:
        os.close(fd)


def _lstat(name: str, dir_fd: int) -> os.stat_result:
    return os.stat(name, dir_fd=dir_fd, follow_symlinks=False)


def _read_mcap(name: str, dir_fd: int) -> tuple[str | None, bool]:
    """(library, locked by a writer) of the MCAP file ``name`` in ``dir_fd``."""
    fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC, dir_fd=dir_fd)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
            locked = False
            fcntl.flock(fd, fcntl.LOCK_UN)
        except BlockingIOError:
            locked = True
        except OSError:  # no flock on this file system: the age and newest rules decide
            locked = False
        return header_library(os.read(fd, 8 + 9 + 4096)), locked
    finally:
        os.close(fd)


def classify_bag(name: str, root_fd: int, now: float, min_age_s: float = MIN_AGE_S) -> Entry | str:
    """The recorder bag ``name`` in directory ``root_fd`` as an Entry, or why it is not one."""
    st = _lstat(name, root_fd)
    if stat.S_ISLNK(st.st_mode):
        return "a symlink (not followed)"
    if not stat.S_ISDIR(st.st_mode):
        return "not a directory"
    mcap = f"{name}.mcap"
    try:
        with _dir(name, root_fd) as fd:
            names = sorted(os.listdir(fd))
            if mcap not in names:
                return f"no MCAP file {mcap}"
            extra = [n for n in names if n != mcap and not recorder_file(n)]
            if extra:
                return f"holds files the recorder does not write: {extra[:5]}"
            stats = {n: _lstat(n, fd) for n in names}
            odd = [n for n, s in stats.items() if not stat.S_ISREG(s.st_mode)]
            if odd:
                return f"{odd[:5]} not regular files (a symlink is never followed)"
            library, locked = _read_mcap(mcap, fd)
    except OSError as exc:
        return f"unreadable ({exc.strerror or exc})"
    if library is None:
        return f"{mcap} is not an MCAP file"
    if library != RECORDER_LIBRARY:
        return f"{mcap} was written by '{library}', not the recorder"
    mtime = max([st.st_mtime, *(s.st_mtime for s in stats.values())])
    active = ""
    if locked:
        active = f"{mcap} is locked by its writer (being recorded)"
    elif now - mtime < min_age_s:
        active = f"changed {now - mtime:.0f} s ago (< {min_age_s:.0f} s)"
    return Entry(name, sum(s.st_size for s in stats.values()), mtime, tuple(names), active)


def _remove(root: Path, root_fd: int, entry: Entry, dry_run: bool, out: Rotation) -> bool:
    """Remove ``entry`` (its files, then its directory) below ``root_fd``; False and an error if not."""
    path = root / entry.name
    if dry_run:
        out.removed.append(str(path))
        return True
    try:
        if entry.files:
            with _dir(entry.name, root_fd) as fd:
                for name in entry.files:
                    os.unlink(name, dir_fd=fd)
            os.rmdir(entry.name, dir_fd=root_fd)  # ENOTEMPTY if a file appeared since: kept
        else:
            os.unlink(entry.name, dir_fd=root_fd)
    except OSError as exc:
        out.errors.append(f"{path}: not removed ({exc.strerror or exc})")
        return False
    out.removed.append(str(path))
    return True


def _open_root(path: Path, out: Rotation) -> int | None:
    try:
        return os.open(path, _DIR_FLAGS)
    except FileNotFoundError:
        return None
    except OSError as exc:
        why = "a symlink (not followed)" if exc.errno in (errno.ELOOP, errno.ENOTDIR) else exc.strerror
        out.kept_foreign.append(f"{path}: {why}; nothing below it rotated")
        return None


def rotate_bags(
    bag_dir: Path,
    max_bytes: int,
    max_count: int,
    now: float,
    dry_run: bool = False,
    out: Rotation | None = None,
    min_age_s: float = MIN_AGE_S,
) -> Rotation:
    """Remove the oldest recorder bags of ``bag_dir`` until within ``max_bytes`` [B] and ``max_count``."""
    out = out if out is not None else Rotation()
    root_fd = _open_root(bag_dir, out)
    if root_fd is None:
        return out
    try:
        bags: list[Entry] = []
        for name in sorted(os.listdir(root_fd)):
            entry = classify_bag(name, root_fd, now, min_age_s)
            if isinstance(entry, str):
                out.kept_foreign.append(f"{bag_dir / name}: {entry}")
            else:
                bags.append(entry)
        bags.sort(key=lambda e: (e.mtime, e.name))
        total, count = sum(b.size for b in bags), len(bags)
        for i, bag in enumerate(bags):
            if total <= max_bytes and count <= max_count:
                break
            newest = i == len(bags) - 1
            if bag.active or newest:
                out.kept_active.append(f"{bag_dir / bag.name}: {bag.active or 'the newest bag'}")
                continue
            if _remove(bag_dir, root_fd, bag, dry_run, out):
                total, count = total - bag.size, count - 1
        out.bag_bytes, out.bag_count = total, count
    finally:
        os.close(root_fd)
    return out


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    return pid > 0


def classify_log(
    name: str,
    root_fd: int,
    now: float,
    uid: int,
    min_age_s: float = MIN_AGE_S,
    alive: Callable[[int], bool] = _pid_alive,
) -> Entry | str:
    """The stack's log ``name`` in directory ``root_fd`` as an Entry, or why it is not one."""
    st = _lstat(name, root_fd)
    if stat.S_ISLNK(st.st_mode):
        return "a symlink (not followed)"
    rcl = RCL_LOG.match(name)
    launch = LAUNCH_DIR.match(name)
    if st.st_uid != uid:
        return f"owned by uid {st.st_uid}, not this user ({uid})"
    files: tuple[str, ...] = ()
    mtime, size = st.st_mtime, st.st_size
    if stat.S_ISREG(st.st_mode) and rcl:
        pid = int(rcl.group("pid"))
    elif stat.S_ISDIR(st.st_mode) and launch:
        pid = int(launch.group("pid"))
        try:
            with _dir(name, root_fd) as fd:
                names = sorted(os.listdir(fd))
                stats = {n: _lstat(n, fd) for n in names}
        except OSError as exc:
            return f"unreadable ({exc.strerror or exc})"
        odd = [n for n, s in stats.items() if not (stat.S_ISREG(s.st_mode) and LAUNCH_FILE.match(n))]
        if odd:
            return f"a launch log directory holding what launch does not write: {odd[:5]}"
        other = [n for n, s in stats.items() if s.st_uid != uid]
        if other:
            return f"holds files of another user: {other[:5]}"
        files = tuple(names)
        size = sum(s.st_size for s in stats.values())
        mtime = max([mtime, *(s.st_mtime for s in stats.values())])
    else:
        return "not a log file or launch directory of the stack (name or kind)"
    active = ""
    if now - mtime < min_age_s:
        active = f"changed {now - mtime:.0f} s ago (< {min_age_s:.0f} s)"
    elif alive(pid):
        active = f"its writer (pid {pid}) is running"
    return Entry(name, size, mtime, files, active)


def rotate_logs(
    log_dir: Path,
    max_bytes: int,
    max_age_s: float,
    now: float,
    dry_run: bool = False,
    out: Rotation | None = None,
    min_age_s: float = MIN_AGE_S,
    uid: int | None = None,
    alive: Callable[[int], bool] = _pid_alive,
) -> Rotation:
    """Remove the stack's oldest logs of ``log_dir`` down to ``max_bytes`` [B], and any older than ``max_age_s``."""
    out = out if out is not None else Rotation()
    uid = os.geteuid() if uid is None else uid
    root_fd = _open_root(log_dir, out)
    if root_fd is None:
        return out
    try:
        logs: list[Entry] = []
        for name in sorted(os.listdir(root_fd)):
            entry = classify_log(name, root_fd, now, uid, min_age_s, alive)
            if isinstance(entry, str):
                out.kept_foreign.append(f"{log_dir / name}: {entry}")
            else:
                logs.append(entry)
        logs.sort(key=lambda e: (e.mtime, e.name))
        total = sum(e.size for e in logs)
        for log in logs:
            if not (total > max_bytes or now - log.mtime > max_age_s):
                continue
            if log.active:
                out.kept_active.append(f"{log_dir / log.name}: {log.active}")
                continue
            if _remove(log_dir, root_fd, log, dry_run, out):
                total -= log.size
        out.log_bytes = total
    finally:
        os.close(root_fd)
    return out


def rotate(params: DeployParams, dry_run: bool = False, now: float | None = None) -> Rotation:
    now = time.time() if now is None else now
    out = rotate_bags(params.bag_dir, params.bag_budget_bytes, params.bag_budget_count, now, dry_run)
    return rotate_logs(params.ros_log_dir, params.log_budget_bytes, params.log_max_age_s, now, dry_run, out)
