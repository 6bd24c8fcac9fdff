"""Memory of a car-side process made real-time safe: ``mlockall`` and ``gc.freeze`` after start-up.

A page fault on the control path (a page swapped out, or first touched) costs far more than a
control period's slack; ``mlockall(MCL_CURRENT | MCL_FUTURE)`` keeps every page of the process
in RAM. ``gc.freeze()`` moves what was built at start-up (numpy, numba, the cores) out of the
collector's reach, so a full collection cannot pause a cycle.

Both are asked for through the environment, which the car graph description sets for every
car-side process (:class:`baja_control.graph.car_graph.Memory`): ``BAJA_MLOCKALL=1``,
``BAJA_GC_FREEZE=1``; ``BAJA_MLOCKALL_REQUIRED=1`` makes a failed lock fatal. A lock that fails
(no ``CAP_IPC_LOCK`` and ``RLIMIT_MEMLOCK`` too small: the unit's ``LimitMEMLOCK=infinity``)
is otherwise reported on one warning line and counted (:data:`STATE`), never fatal.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass

from baja_control.errors import BajaError
from baja_control.graph.car_graph import ENV_GC_FREEZE, ENV_MLOCKALL, ENV_MLOCKALL_REQUIRED

#: <sys/mman.h> (Linux)
MCL_CURRENT = 1
MCL_FUTURE = 2


class MemoryLockError(BajaError, OSError):
    """``mlockall`` failed and the configuration requires it."""


@dataclass
class RealtimeState:
    """What this process got: memory lock asked for, locked, the lock's failures [1], the collector frozen."""

    lock_requested: bool = False
    locked: bool = False
    lock_failures: int = 0
    lock_error: str = ""
    frozen: bool = False


#: This process's state (read by diagnostics and tests).
STATE = RealtimeState()


def _wanted(env: Mapping[str, str], key: str) -> bool:
    return env.get(key, "0").strip() == "1"


def mlockall(flags: int = MCL_CURRENT | MCL_FUTURE) -> str:
    """Lock every page of this process; "" on success, else the one-line reason."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    except OSError as exc:
        return f"no C library: {exc}"
    if libc.mlockall(ctypes.c_int(flags)) != 0:
        errno = ctypes.get_errno()
        return f"mlockall failed: {os.strerror(errno)} (errno {errno}; RLIMIT_MEMLOCK or CAP_IPC_LOCK)"
    return ""


def apply(env: Mapping[str, str] | None = None, name: str = "") -> RealtimeState:
    """Lock memory and freeze the collector as ``env`` asks (see the module doc); call once the
    process has built everything it keeps. MemoryLockError if the lock fails and is required."""
    env = os.environ if env is None else env
    who = name or os.path.basename(sys.argv[0] or "process")
    STATE.lock_requested = STATE.lock_requested or _wanted(env, ENV_MLOCKALL)
    if _wanted(env, ENV_MLOCKALL) and not STATE.locked:
        reason = mlockall()
        if reason:
            STATE.lock_failures += 1
            STATE.lock_error = reason
            if _wanted(env, ENV_MLOCKALL_REQUIRED):
                raise MemoryLockError(f"{who}: {reason}; {ENV_MLOCKALL_REQUIRED}=1 requires the lock")
            print(f"warning: {who}: memory not locked: {reason}", file=sys.stderr, flush=True)
        else:
            STATE.locked = True
    if _wanted(env, ENV_GC_FREEZE):
        gc.collect()
        gc.freeze()
        STATE.frozen = True
    return STATE


def diagnostic_values(state: RealtimeState | None = None) -> dict[str, str]:
    """This process's memory settings as ``/diagnostics`` key/values: ``memory_locked`` ("true",
    "false", or "not requested"), ``memory_lock_error`` (the failed lock's reason, "" if none),
    ``gc_frozen`` ("true"/"false")."""
    s = STATE if state is None else state
    locked = "true" if s.locked else ("false" if s.lock_requested else "not requested")
    return {"memory_locked": locked, "memory_lock_error": s.lock_error, "gc_frozen": "true" if s.frozen else "false"}
