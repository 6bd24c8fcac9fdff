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


@pytest.hookimpl(hookwrapper=True, tryfirst=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None) -> Iterator[None]:
    """A ``@pytest.mark.timeout`` is a hang guard (the test's bounded waits plus its start-up,
    set with a core to spare): it is stretched by the machine's load at the test's start
    (baja_sim.testing.load: load1 / cores, at most 10x), never shortened, so a real hang still
    fails. pytest-timeout reads the closest ``timeout`` marker after this wrapper ran, so the
    stretched one goes first. The test's own assertions are untouched."""
    from baja_sim.testing.load import load_slack

    marker = item.get_closest_marker("timeout")
    if marker is not None and marker.args and isinstance(marker.args[0], int | float) and marker.args[0] > 0:
        scale = load_slack()
        if scale > 1.0:
            stretched = pytest.mark.timeout(marker.args[0] * scale, *marker.args[1:], **marker.kwargs)
            item.add_marker(stretched, append=False)
    yield
