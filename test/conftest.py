"""Session-wide test environment: ROS traffic stays on this machine.

Every ROS process a test starts inherits these variables. A user's own values
win (e.g. a fixed ROS_DOMAIN_ID); otherwise each test run picks its own domain
so parallel runs never see each other.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from baja_control.graph.discovery import DEFAULT_RANGE, KEY, env_default

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"

# A variable set but blank counts as unset (an empty discovery range means multicast to rcl).
env_default(os.environ, KEY, DEFAULT_RANGE)
env_default(os.environ, "ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
if not os.environ.get("ROS_LOG_DIR", "").strip():
    os.environ["ROS_LOG_DIR"] = tempfile.mkdtemp(prefix="baja-roslog-")
env_default(os.environ, "RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
env_default(os.environ, "MPLBACKEND", "Agg")


#: The largest factor a test's hang guard is stretched by (see pytest_runtest_protocol).
MAX_TIMEOUT_SCALE = 10.0


def timeout_scale(load1: float, cpus: int) -> float:
    """How much longer than on an idle machine a test may take before its hang guard fires.

    A ``@pytest.mark.timeout`` only guards against a hang: the figure is the test's bounded
    waits plus its start-up (imports, rclpy, cached kernels), set on a machine with a core to
    spare. Under fair scheduling a runnable process gets about ``cpus / load1`` of a core once
    more tasks are runnable than there are cores, so the same CPU work takes ``load1 / cpus``
    times as long in wall time (the clock step test spends about 1 s of CPU in start-up, 26-35 s
    of wall time at a load of 18-20 on 2 cores). The guard is stretched by that factor, never
    shortened, and at most MAX_TIMEOUT_SCALE times, so a real hang still fails the test. The
    test's own assertions are untouched."""
    return min(max(1.0, load1 / max(cpus, 1)), MAX_TIMEOUT_SCALE)


@pytest.hookimpl(hookwrapper=True, tryfirst=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None) -> Iterator[None]:
    """Stretch the test's hang guard by the machine's load at its start (pytest-timeout reads
    the closest ``timeout`` marker after this wrapper ran, so the stretched one goes first)."""
    marker = item.get_closest_marker("timeout")
    if marker is not None and marker.args and isinstance(marker.args[0], int | float) and marker.args[0] > 0:
        scale = timeout_scale(os.getloadavg()[0], os.cpu_count() or 1)
        if scale > 1.0:
            stretched = pytest.mark.timeout(marker.args[0] * scale, *marker.args[1:], **marker.kwargs)
            item.add_marker(stretched, append=False)
    yield
