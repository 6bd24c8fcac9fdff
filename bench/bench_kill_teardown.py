"""How long a SIGKILLed SCHED_FIFO process with locked memory holds its CPU from the others.

    python bench/bench_kill_teardown.py [--mb 300] [--cpu 1] [--priority 50] [--witness-priority 50 51]

A victim (``taskset -c CPU chrt -f PRIORITY``) locks its memory (``mlockall``) and touches
``--mb`` MB, as a car-side process does (config/car/car_graph.yaml: ``mlockall``); a witness
on the same CPU sleeps 1 ms at a time at each ``--witness-priority`` and notes its longest gap
for 0.5 s before and 0.5 s after the victim is killed by PID. The kernel frees the victim's
pages in the victim's own context, at its priority: a witness at the same SCHED_FIFO priority
waits for it, one above it does not. Needs the right to use SCHED_FIFO (root or RLIMIT_RTPRIO).
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time

VICTIM = (
    "import ctypes, time; ctypes.CDLL('libc.so.6').mlockall(3); b = bytearray({mb} << 20); "
    "print('ready', flush=True); time.sleep(120)"
)


def longest_gap(seconds: float) -> float:
    """The longest wake-up gap of 1 ms sleeps over ``seconds`` [s]."""
    prev = time.monotonic()
    end, worst = prev + seconds, 0.0
    while prev < end:
        time.sleep(0.001)
        now = time.monotonic()
        worst, prev = max(worst, now - prev), now
    return worst


def one(mb: int, cpu: int, priority: int, witness_priority: int) -> tuple[float, float]:
    victim = subprocess.Popen(
        ["taskset", "-c", str(cpu), "chrt", "-f", str(priority), sys.executable, "-c", VICTIM.format(mb=mb)],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        if victim.stdout is None or victim.stdout.readline().strip() != "ready":
            raise SystemExit(f"the victim did not start (exit {victim.poll()})")
        os.sched_setaffinity(0, {cpu})
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(witness_priority))
        try:
            before = longest_gap(0.5)
            victim.send_signal(signal.SIGKILL)
            after = longest_gap(0.5)
        finally:
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    finally:
        if victim.poll() is None:
            victim.kill()
        victim.wait(timeout=30)
    return before, after


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb", type=int, default=300, help="memory the victim locks [MB]")
    ap.add_argument("--cpu", type=int, default=1)
    ap.add_argument("--priority", type=int, default=50, help="the victim's SCHED_FIFO priority")
    ap.add_argument("--witness-priority", type=int, nargs="+", default=[50, 51])
    args = ap.parse_args()
    for wp in args.witness_priority:
        before, after = one(args.mb, args.cpu, args.priority, wp)
        print(
            f"victim {args.mb} MB locked at SCHED_FIFO {args.priority} on CPU {args.cpu}; witness at {wp}: longest "
            f"gap {before * 1e3:.1f} ms before the kill, {after * 1e3:.1f} ms after it"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
