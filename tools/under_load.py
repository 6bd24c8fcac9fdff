"""Run one command while busy loops load N cores at normal priority.

    python tools/under_load.py --cores 2 -- python -m pytest test/ros

A test that only passes on an idle machine is a flaky test; this puts the machine
under the load a desk running other work (a compiler, a browser, a second test run)
would, so the suite's tolerances are tried against it. Each hog is a child process
that spins in pure Python at the scheduler's default policy and nice value. The hogs
are bounded three ways: they are killed by PID (SIGKILL, then reaped) as soon as the
command ends, whatever way it ends; each one stops by itself at ``--max-seconds``; and
each one stops once its parent is gone (it checks its parent PID between spins), so
a killed runner leaves no loop behind.

The command's exit status is this tool's exit status (128 + N if it died of signal
N). SIGINT and SIGTERM received by the tool are passed on to the command. A summary
line on stderr gives the wall time and the one-minute load average at the start and
at the end.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from types import FrameType

# The busy loop of one hog: spin, and between spins (~10 ms of work each) look whether
# the deadline passed or the parent that started it is gone (then its PID changes).
HOG_SOURCE = """
import os, sys, time
parent, deadline = int(sys.argv[1]), time.monotonic() + float(sys.argv[2])
while os.getppid() == parent and time.monotonic() < deadline:
    for _ in range(100_000):
        pass
"""


class UnderLoadError(Exception):
    """The hogs could not be started or the arguments are unusable."""


def parse_args(argv: Sequence[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="under_load.py",
        description="Run a command while busy loops load N cores at normal priority.",
    )
    parser.add_argument("--cores", type=int, default=os.cpu_count() or 1, help="busy loops to run (default: all cores)")
    parser.add_argument(
        "--max-seconds",
        type=float,
        default=3600.0,
        help="each busy loop stops by itself after this long, s (default 3600)",
    )
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command to run")
    args = parser.parse_args(argv)
    command = list(args.command)
    if command[:1] == ["--"]:
        command = command[1:]
    if not command:
        parser.error("no command given: expected `-- <command> [args...]`")
    if not 0 <= args.cores <= 64:
        parser.error(f"--cores: {args.cores} is outside 0..64")
    if not 0.0 < args.max_seconds <= 86400.0:
        parser.error(f"--max-seconds: {args.max_seconds} s is outside (0, 86400]")
    args.command = command
    return args


def start_hogs(cores: int, max_seconds: float) -> list[subprocess.Popen[bytes]]:
    """Start ``cores`` busy loops; each is this process's child."""
    hogs: list[subprocess.Popen[bytes]] = []
    try:
        for _ in range(cores):
            hogs.append(
                subprocess.Popen(
                    [sys.executable, "-c", HOG_SOURCE, str(os.getpid()), str(max_seconds)],
                    stdin=subprocess.DEVNULL,
                    stdout=subprocess.DEVNULL,
                )
            )
    except OSError as exc:
        stop_hogs(hogs)
        raise UnderLoadError(f"could not start a busy loop with {sys.executable}: {exc}") from exc
    return hogs


def stop_hogs(hogs: Sequence[subprocess.Popen[bytes]]) -> None:
    """Kill every hog by its PID and reap it (no zombie, no orphan)."""
    for hog in hogs:
        if hog.poll() is None:
            try:
                os.kill(hog.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    for hog in hogs:
        hog.wait()


def exit_status(returncode: int) -> int:
    """The shell's convention: a command killed by signal N exits 128 + N."""
    return 128 - returncode if returncode < 0 else returncode


def load1() -> float:
    """One-minute load average (runnable + uninterruptible tasks)."""
    return os.getloadavg()[0]


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    load_start = load1()
    start = time.monotonic()
    try:
        hogs = start_hogs(args.cores, args.max_seconds)
    except UnderLoadError as exc:
        print(f"under_load.py: {exc}", file=sys.stderr)
        return 2
    child: subprocess.Popen[bytes] | None = None

    def forward(signum: int, _frame: FrameType | None) -> None:
        if child is not None and child.poll() is None:
            child.send_signal(signum)

    previous = {sig: signal.signal(sig, forward) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            child = subprocess.Popen(args.command)
        except OSError as exc:
            print(f"under_load.py: could not run {args.command[0]!r}: {exc}", file=sys.stderr)
            return 127
        returncode = child.wait()
    finally:
        stop_hogs(hogs)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    print(
        f"under_load.py: {args.cores} busy loop(s); command exit {exit_status(returncode)}; "
        f"wall {time.monotonic() - start:.1f} s; load1 {load_start:.2f} at start, "
        f"{load1():.2f} at end",
        file=sys.stderr,
    )
    return exit_status(returncode)


if __name__ == "__main__":
    sys.exit(main())
