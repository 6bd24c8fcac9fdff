"""How much longer than on an idle machine start-up work takes on this one, right now.

Tests and benchmarks wait for processes to come up (interpreter start, imports, DDS
discovery, lifecycle bring-up): bounds on such waits are hang guards, set with a core to
spare. Under fair scheduling a runnable process gets about ``cpus / load1`` of a core once
more tasks are runnable than there are cores, so the same CPU work takes ``load1 / cpus``
times as long in wall time (measured: the damper controller's imports, about 1 s of CPU,
took 26-35 s of wall time at a load of 18-20 on 2 cores). :func:`load_slack` is that factor,
never below 1 and at most :data:`MAX_SLACK`, so a real hang still ends the wait. It is for
waits only: no figure a test asserts (a latency, a rate, a share) is scaled by it.
"""

from __future__ import annotations

import os

#: The largest factor a start-up wait is stretched by.
MAX_SLACK = 10.0


def slack_for(load1: float, cpus: int) -> float:
    """``load1 / cpus`` clipped to [1, MAX_SLACK] (load1: the one-minute load average)."""
    return min(max(1.0, load1 / max(cpus, 1)), MAX_SLACK)


def load_slack() -> float:
    """The factor for this machine now (1.0 where the load average cannot be read)."""
    try:
        load1 = os.getloadavg()[0]
    except OSError:
        return 1.0
    return slack_for(load1, os.cpu_count() or 1)
