"""A step of the car computer's own system clock in the rehearsal (tests and benchmarks only).

On the vehicle computer, chrony/NTP or a GPS fix steps the system clock (CLOCK_REALTIME: ROS
time, the middleware's source times, SocketCAN's frame timestamps); the steady clock
(CLOCK_MONOTONIC) does not move. This machine's clock is never touched: with
:func:`faketime_env`, the processes of a rehearsal that stand for the car computer (the car
graph's processes, and the rig, whose CAN hub stands for the computer's SocketCAN and stamps
each frame on the system clock; the rig's simulated board and logger are devices with their
own clocks and read only the monotonic one) start with libfaketime preloaded (the PyPI package
``libfaketime``, a test dependency; its thread-safe variant, built from its sources:
:func:`library_path`): ``DONT_FAKE_MONOTONIC=1``, and the offset read from a file
at every read of the system clock (``FAKETIME_NO_CACHE=1``). :func:`set_offset` rewrites that
file atomically, so the system clock of every one of those processes steps at once.

Offsets are >= 0 s: with a negative offset, libfaketime 3.0.1 stalls a fastrtps subscriber's
deliveries for seconds (measured here with two rclpy processes), which the same step back from
a positive offset (+2 s -> +0 s) does not; a step back is therefore taken from a positive offset.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import tempfile
from pathlib import Path

from baja_control.atomic import write_text_atomic
from baja_control.errors import ConfigError

#: The offset file's one line: ``+SECONDS`` (libfaketime's relative offset), >= 0.
OFFSET_RE = re.compile(r"\+[0-9]{1,6}(\.[0-9]{1,9})?")
#: What a path may hold to reach an environment variable read by libfaketime and the dynamic
#: loader (LD_PRELOAD splits on ':' and whitespace): no separators, quotes, ``$`` or ``%``.
SAFE_PATH_RE = re.compile(r"/[A-Za-z0-9._+/-]{1,1000}")
#: The largest offset [s] (a step of a day covers every clock fix of a car's computer).
MAX_OFFSET_S = 86400.0
LIBRARY = "libfaketimeMT.so.1"
#: The package's own build's features (the clock reads, timed condition waits and timers: what
#: its prebuilt library exports), and the thread-safe variant's lock. Not ``FAKE_SLEEP``: with
#: it, Python's ``time.sleep`` (an absolute CLOCK_MONOTONIC clock_nanosleep) fails with EINVAL.
BUILD_DEFINES = (
    "-DFAKE_PTHREAD",
    "-DFAKE_TIMERS",
    "-DFAKE_INTERNAL_CALLS",
    '-DPREFIX="/usr/local"',
    '-DLIBDIRNAME="/lib/faketime"',
    "-DPTHREAD_SINGLETHREADED_TIME",
)


def _safe_path(path: Path, what: str) -> str:
    text = str(path)
    if not SAFE_PATH_RE.fullmatch(text) or "/../" in f"{text}/":
        raise ConfigError(
            f"computer clock: {what} {text!r}; expected an absolute path of letters, digits and ._+-/ only"
        )
    return text


def source_dir() -> Path:
    """The libfaketime sources bundled by the ``libfaketime`` package; ConfigError without them."""
    try:
        import libfaketime  # type: ignore[import-untyped]
    except ImportError as exc:
        raise ConfigError(
            "computer clock: the libfaketime package is not installed; expected it (pip install libfaketime)"
        ) from exc
    src = Path(libfaketime.__file__).resolve().parent / "vendor" / "libfaketime" / "src"
    if not (src / "libfaketime.c").is_file():
        raise ConfigError(f"computer clock: {src}/libfaketime.c not found; expected libfaketime's bundled sources")
    return src


def library_path(cache_dir: Path | None = None) -> Path:
    """libfaketime's thread-safe build (``libfaketimeMT``: one lock around each clock read),
    compiled once from the package's sources into ``cache_dir`` (default ``./.state/libfaketime``).
    The package's prebuilt library is not: it re-reads the offset file into static buffers on
    every clock read without a lock, and a car process (a reader thread beside the executor)
    read a torn offset there and exited ("failed to parse FAKETIME timestamp"). ConfigError if
    it cannot be built."""
    src = source_dir()
    cache = (cache_dir if cache_dir is not None else Path.cwd() / ".state" / "libfaketime").absolute()
    lib = cache / LIBRARY
    stamp = cache / f"{LIBRARY}.flags"
    flags = " ".join(BUILD_DEFINES)
    fresh = lib.is_file() and lib.stat().st_mtime >= (src / "libfaketime.c").stat().st_mtime
    if fresh and stamp.is_file() and stamp.read_text() == flags:
        return lib
    cache.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{LIBRARY}.", suffix=".tmp", dir=cache)
    os.close(fd)
    cmd = [
        "cc", "-std=gnu99", "-O2", "-fPIC", "-shared", *BUILD_DEFINES,
        f"-Wl,--version-script={src / 'libfaketime.map'}", "-o", tmp, str(src / "libfaketime.c"),
        "-ldl", "-lm", "-lrt", "-lpthread",
    ]  # fmt: skip
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            raise ConfigError(f"computer clock: building {LIBRARY} failed: {last[:200]}; expected a C compiler (cc)")
        os.replace(tmp, lib)
        write_text_atomic(stamp, flags, force=stamp.is_file(), option="computer clock library")
    except OSError as exc:
        raise ConfigError(f"computer clock: building {LIBRARY}: {exc}; expected a C compiler (cc)") from exc
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return lib


def offset_text(seconds: float) -> str:
    """The offset file's line for ``seconds`` [s] (0 <= s <= MAX_OFFSET_S); ConfigError otherwise."""
    if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and 0.0 <= seconds <= MAX_OFFSET_S):
        raise ConfigError(f"computer clock: offset {seconds!r} s; expected 0 <= s <= {MAX_OFFSET_S:g} (see the doc)")
    return f"+{float(seconds) + 0.0:.6f}"  # + 0.0: -0.0 is +0


def read_offset(clock_file: Path) -> float:
    """The offset [s] in ``clock_file``; ConfigError if it is not one ``+SECONDS`` line."""
    try:
        text = clock_file.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"computer clock: {clock_file}: {exc}; expected a readable '+SECONDS' file") from exc
    if not OFFSET_RE.fullmatch(text) or float(text) > MAX_OFFSET_S:
        raise ConfigError(f"computer clock: {clock_file}: {text[:40]!r}; expected one line '+SECONDS' (0..86400)")
    return float(text)


def set_offset(clock_file: Path, seconds: float) -> None:
    """Step the clock of every process started with ``clock_file``: its offset becomes ``seconds``
    [s] ahead of this machine's clock (written atomically: a process reads the old or the new).
    A new file is created; an existing one is replaced only if it holds an offset (ConfigError
    otherwise: it is not this module's)."""
    text = offset_text(seconds) + "\n"
    exists = clock_file.exists() or clock_file.is_symlink()
    if exists:
        if clock_file.is_symlink() or not clock_file.is_file():
            raise ConfigError(f"computer clock: {clock_file} is not a regular file; expected an offset file")
        read_offset(clock_file)
    write_text_atomic(clock_file, text, force=exists, option="computer clock file")


def faketime_env(clock_file: Path) -> dict[str, str]:
    """The environment that starts a process with its system clock ``clock_file``'s offset ahead
    of this machine's (its monotonic clock untouched). ``clock_file``: an existing regular file
    (not a symlink) holding a valid offset; ConfigError otherwise."""
    if clock_file.is_symlink() or not clock_file.is_file():
        raise ConfigError(f"computer clock: {clock_file} is not a regular file; expected one written by set_offset")
    path = _safe_path(clock_file, "offset file")
    read_offset(clock_file)
    lib = _safe_path(library_path(), "library")
    return {
        "LD_PRELOAD": lib,
        "DONT_FAKE_MONOTONIC": "1",
        "FAKETIME_NO_CACHE": "1",
        "FAKETIME_TIMESTAMP_FILE": path,
        "FAKETIME_FORCE_MONOTONIC_FIX": "0",
    }
