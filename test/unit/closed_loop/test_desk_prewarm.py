"""After ``python -m baja_sim.prewarm`` (``make setup``), the desk's runs compile nothing.

Fresh processes share a private numba cache directory (a copy of the session's, so only what
changed since ``make setup`` is compiled again). The pre-warm compiles or loads the kernels of
the demo's nodes and of ``baja ride`` and writes them to the cache (numba's own counters).
A second pre-warm compiles nothing. Then ``baja ride`` itself, through its command line
with other durations than the pre-warm's, passive and in closed loop with the Bouc-Wen plant,
loads every kernel it calls (numba's counters: hits, no miss). No timing.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]

#: Runs ``baja`` with the arguments given, then prints numba's cache counters of the process.
RIDE = r"""
import sys
from baja_sim.cli.main import main
rc = main(sys.argv[1:])
from baja_sim.prewarm import count, used_dispatchers
used = used_dispatchers()
c = count(used)
print(f"rc={rc} kernels={c.kernels} compiled={c.compiled} loaded={c.loaded}")
for name, d in used.items():
    if sum(d.stats.cache_misses.values()):
        print("compiled:", name)
"""


def _env(cache: Path) -> dict[str, str]:
    return dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(REPO), NUMBA_NUM_THREADS="1")


def _prewarm(cache: Path) -> tuple[int, int, int]:
    out = subprocess.run(
        [sys.executable, "-m", "baja_sim.prewarm"], env=_env(cache), capture_output=True, text=True, timeout=900
    )
    assert out.returncode == 0, out.stderr[-3000:]
    m = re.search(r"(\d+) kernels .*?, (\d+) compiled now, (\d+) loaded", out.stdout)
    assert m, out.stdout
    return int(m[1]), int(m[2]), int(m[3])


def _ride(cache: Path, *args: str) -> str:
    out = subprocess.run(
        [sys.executable, "-c", RIDE, "ride", *args, "--json"],
        env=_env(cache),
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout


def _start_cache(tmp_path: Path) -> Path:
    """A private copy of the session's cache (``make setup`` pre-warmed it), else an empty one:
    the test then compiles only what changed since, not every kernel a second time."""
    cache = tmp_path / "numba"
    shared = os.environ.get("NUMBA_CACHE_DIR")
    if shared and Path(shared).is_dir():
        shutil.copytree(shared, cache, ignore=shutil.ignore_patterns("*.lock"))
    return cache


@pytest.mark.timeout(1800)
def test_after_the_prewarm_baja_ride_compiles_nothing(tmp_path: Path) -> None:
    cache = _start_cache(tmp_path)
    kernels, compiled, loaded = _prewarm(cache)
    assert kernels >= 3 and compiled + loaded >= kernels  # each kernel called compiled or loaded
    assert any(cache.rglob("*.nbi"))
    # A kernel called only from another kernel is compiled into its caller: the second process
    # loads the callers (a subset of the first's kernels) and compiles nothing.
    again = _prewarm(cache)
    assert 3 <= again[0] <= kernels and again[1] == 0 and again[2] >= again[0]
    for args in (("--duration-s", "2.5"), ("--duration-s", "2", "--law", "hybrid", "--damper", "model")):
        out = _ride(cache, *args)
        tail = out.strip().splitlines()
        counters = next(line for line in tail if line.startswith("rc="))
        assert re.fullmatch(r"rc=0 kernels=\d+ compiled=0 loaded=[1-9]\d*", counters), out[-2000:]


def test_without_a_cache_directory_it_refuses_in_one_line(tmp_path: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run(
        [sys.executable, "-m", "baja_sim.prewarm"], env=env, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 2, out.stderr
    assert "NUMBA_CACHE_DIR" in out.stderr and len(out.stderr.strip().splitlines()) == 1, out.stderr
