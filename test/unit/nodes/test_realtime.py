"""mlockall and gc.freeze as the car graph asks for them (baja_control.nodes.realtime): a lock
that fails is one warning line and a counter, fatal only when required."""

from __future__ import annotations

import gc
import resource

import pytest

from baja_control.nodes import realtime


@pytest.fixture(autouse=True)
def fresh_state(monkeypatch):
    monkeypatch.setattr(realtime, "STATE", realtime.RealtimeState())


def test_nothing_is_done_unless_asked() -> None:
    s = realtime.apply({}, "x")
    assert not s.locked and not s.frozen and s.lock_failures == 0


def test_a_failed_lock_is_a_warning_and_a_count(monkeypatch, capsys) -> None:
    monkeypatch.setattr(realtime, "mlockall", lambda flags=3: "mlockall failed: Cannot allocate memory (errno 12)")
    s = realtime.apply({"BAJA_MLOCKALL": "1", "BAJA_GC_FREEZE": "1"}, "damper_driver")
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["warning: damper_driver: memory not locked: mlockall failed: Cannot allocate memory (errno 12)"]
    assert not s.locked and s.lock_failures == 1 and s.frozen
    gc.unfreeze()


def test_a_failed_lock_is_fatal_when_required(monkeypatch) -> None:
    monkeypatch.setattr(realtime, "mlockall", lambda flags=3: "mlockall failed: Operation not permitted (errno 1)")
    with pytest.raises(realtime.MemoryLockError, match="BAJA_MLOCKALL_REQUIRED=1"):
        realtime.apply({"BAJA_MLOCKALL": "1", "BAJA_MLOCKALL_REQUIRED": "1"}, "x")


def test_the_real_call_reports_the_kernels_refusal_within_a_tiny_memlock_limit() -> None:
    """In a child with RLIMIT_MEMLOCK = 0 and no privilege to exceed it, the libc call fails
    with the errno the kernel gives; as root (CAP_IPC_LOCK) it may succeed: both are answers
    of the real call, never an exception."""
    import subprocess
    import sys

    code = (
        "import resource; resource.setrlimit(resource.RLIMIT_MEMLOCK, (0, 0)); "
        "from baja_control.nodes.realtime import mlockall, MCL_CURRENT; print(repr(mlockall(MCL_CURRENT)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    text = out.stdout.strip()
    assert text == "''" or ("mlockall failed" in text and "errno" in text)
    assert resource.getrlimit(resource.RLIMIT_MEMLOCK)  # this process untouched


def test_diagnostics_say_whether_memory_is_locked(monkeypatch) -> None:
    """Every car node's /diagnostics status carries its process's memory settings: not asked
    for, locked, or the failed lock's reason."""
    from baja_control.nodes.diagnostics import diagnostic_array

    def values() -> dict[str, str]:
        arr = diagnostic_array(None, "n", "h", b"\x00", "m", {"a": 1})
        return {kv.key: kv.value for kv in arr.status[0].values}

    assert values() == {"a": "1", "memory_locked": "not requested", "memory_lock_error": "", "gc_frozen": "false"}
    reason = "mlockall failed: Cannot allocate memory (errno 12)"
    monkeypatch.setattr(realtime, "mlockall", lambda flags=3: reason)
    realtime.apply({"BAJA_MLOCKALL": "1"}, "x")
    assert values()["memory_locked"] == "false" and values()["memory_lock_error"] == reason
    monkeypatch.setattr(realtime, "STATE", realtime.RealtimeState())
    monkeypatch.setattr(realtime, "mlockall", lambda flags=3: "")
    realtime.apply({"BAJA_MLOCKALL": "1", "BAJA_GC_FREEZE": "1"}, "x")
    assert values() == {"a": "1", "memory_locked": "true", "memory_lock_error": "", "gc_frozen": "true"}
    gc.unfreeze()
