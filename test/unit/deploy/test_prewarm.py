"""After `baja-deploy prewarm`, a fresh process runs the first control cycle without compiling.

Two fresh processes share an empty numba cache directory. The first compiles every kernel
the control stack's first cycle calls and writes it to the cache (numba's own counters:
misses; the cache's index files exist). The second, started as the service would be,
loads every one of them (numba's counters: hits, and no miss: nothing compiled). No
timing is involved.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
#: The stack's path: estimator, inverse (seed polynomial), damper controller kernels, and
#: the coil figures of the damper controller's status (called from the node, not the path).
TOP_LEVEL = {
    "baja_control.estimation.kernel.estimator_step",
    "baja_control.damper.models.polynomial.poly_command_kernel",
    "baja_control.damper_controller.kernel.limit_currents",
    "baja_control.damper_controller.kernel.coil_states",
}


def prewarm(cache: Path) -> dict[str, dict[str, int]]:
    env = dict(os.environ, NUMBA_CACHE_DIR="", PYTHONPATH=str(REPO), NUMBA_NUM_THREADS="1")
    out = subprocess.run(
        [sys.executable, "-m", "baja_control.deploy", "prewarm", "--cache-dir", str(cache), "--json"],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return {k["name"]: k for k in json.loads(out.stdout)["kernels"]}


@pytest.mark.timeout(900)
def test_a_second_process_compiles_nothing(tmp_path: Path) -> None:
    cache = tmp_path / "numba"
    first = prewarm(cache)
    used = {name for name, k in first.items() if k["signatures"]}
    assert TOP_LEVEL <= used
    for name in used:
        assert first[name]["cache_misses"] >= 1 and first[name]["cache_files"] >= 1, first[name]
    second = prewarm(cache)
    # A kernel called only from another kernel is compiled into its caller: the process that
    # loads the caller from the cache never needs the callee's own dispatcher. So the second
    # run uses the top-level kernels (a subset of the first's), loads each, compiles nothing.
    used_again = {name for name, k in second.items() if k["signatures"]}
    assert TOP_LEVEL <= used_again <= used
    for name in used_again:
        assert second[name]["cache_hits"] >= 1, second[name]
    for name, k in second.items():
        assert k["cache_misses"] == 0, f"{name} compiled again: {k}"


def test_an_unwritable_cache_is_refused(tmp_path: Path) -> None:
    if os.geteuid() == 0:
        target = Path("/proc/baja-not-writable")  # root may write anywhere else
    else:
        target = tmp_path / "ro"
        target.mkdir()
        target.chmod(0o500)
    env = dict(os.environ, PYTHONPATH=str(REPO))
    out = subprocess.run(
        [sys.executable, "-m", "baja_control.deploy", "prewarm", "--cache-dir", str(target)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2 and out.stderr.startswith("error: "), out.stderr
    assert str(target) in out.stderr and len(out.stderr.strip().splitlines()) == 1
