"""Watching a runner process from a test: its JSON-lines records, a condition waited for with
the runner still alive, a PID's liveness (for the tests of ``baja car run`` and the launch)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: How often a condition is looked at while waiting [s].
POLL_S = 0.2


def jsonl_rows(path: Path) -> list[dict[str, Any]]:
    """The complete records of a JSON-lines file being written ([] before it exists): a line
    that does not parse is the one being written and is left out."""
    if not path.exists():
        return []
    out = []
    for line in path.read_text().splitlines():
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            pass
    return out


def wait_for(cond: Callable[[], bool], timeout_s: float, what: str, proc: Any) -> None:
    """Return once ``cond()`` holds; AssertionError naming ``what`` after ``timeout_s`` [s], or
    at once when ``proc`` (a Popen) has exited meanwhile."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if cond():
            return
        if proc.poll() is not None:
            break
        time.sleep(POLL_S)
    raise AssertionError(f"{what} not within {timeout_s} s (runner exit {proc.poll()})")


def pid_alive(pid: int) -> bool:
    """The process ``pid`` exists and is not a zombie (/proc/<pid>/stat)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
