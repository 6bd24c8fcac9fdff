"""Fixtures for tests that start real ROS 2 processes.

Each test gets a ProcessGroup whose processes are stopped by PID at teardown,
whatever the outcome; the ROS environment (LOCALHOST discovery, per-run domain,
writable log dir) comes from test/conftest.py.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent


@pytest.fixture
def processes(tmp_path: Path) -> Iterator[ProcessGroup]:
    group = ProcessGroup(log_dir=tmp_path / "logs")
    try:
        yield group
    finally:
        group.close()
