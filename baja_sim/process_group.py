"""Start the ROS processes of a desk run (graph bring-up, the car graph, a replay, HIL; the
tests and benchmarks too), and always clean them up by PID.

Each process gets its own session (process group), so a stop also ends the
children it started; :meth:`ProcessGroup.close` sends SIGINT, then SIGTERM,
then SIGKILL, each bounded in time.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import IO


def ros_env(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The current environment with the local-only ROS settings enforced by default
    (a variable set but blank counts as unset); ConfigError for a ROS_DOMAIN_ID outside 0..232."""
    from baja_control.graph.discovery import DEFAULT_RANGE, KEY, check_domain_id, env_default

    env = dict(os.environ)
    check_domain_id(env)
    env_default(env, KEY, DEFAULT_RANGE)
    env_default(env, "ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
    env_default(env, "ROS_LOG_DIR", str(Path.cwd() / ".state" / "ros_log"))
    env_default(env, "RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    env["PYTHONUNBUFFERED"] = "1"
    if extra:
        env.update(extra)
    return env


class ProcessGroup:
    """A set of child processes that are stopped, by PID, when the group closes."""

    def __init__(self, log_dir: Path | None = None) -> None:
        self._procs: list[tuple[str, subprocess.Popen[bytes], int | IO[bytes]]] = []
        self._log_dir = log_dir

    def start(
        self,
        name: str,
        argv: Sequence[str],
        env: Mapping[str, str] | None = None,
        cwd: str | Path | None = None,
    ) -> subprocess.Popen[bytes]:
        """Start ``argv`` in its own session; output goes to ``<log_dir>/<name>.log``."""
        out: int | IO[bytes] = subprocess.DEVNULL
        if self._log_dir is not None:
            self._log_dir.mkdir(parents=True, exist_ok=True)
            out = open(self._log_dir / f"{name}.log", "wb")
        proc = subprocess.Popen(
            list(argv),
            env=dict(env or ros_env()),
            cwd=cwd,
            stdout=out,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        self._procs.append((name, proc, out))
        return proc

    def python(self, name: str, args: Sequence[str], **kwargs: object) -> subprocess.Popen[bytes]:
        """Start ``python <args>`` with this interpreter."""
        return self.start(name, [sys.executable, *args], **kwargs)  # type: ignore[arg-type]

    def log(self, name: str) -> str:
        """Text logged so far by process ``name`` (empty without a log dir)."""
        if self._log_dir is None:
            return ""
        path = self._log_dir / f"{name}.log"
        return path.read_text(errors="replace") if path.exists() else ""

    @staticmethod
    def stop(proc: subprocess.Popen[bytes], timeout_s: float = 5.0) -> int | None:
        """SIGINT, then SIGTERM, then SIGKILL to the process group; return the exit code."""
        for sig, wait_s in ((signal.SIGINT, timeout_s), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
            if proc.poll() is not None:
                break
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                break
            deadline = time.monotonic() + wait_s
            while proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.02)
        try:
            return proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            return None

    def close(self) -> None:
        for _name, proc, out in reversed(self._procs):
            self.stop(proc)
            if not isinstance(out, int):  # a log file (DEVNULL is an int)
                out.close()
        self._procs.clear()

    def __enter__(self) -> ProcessGroup:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
