"""Two separate processes exchange every baja_msgs message type intact."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup
from baja_sim.testing.rosmsg import fill, interface_types, message_class, to_plain

HERE = Path(__file__).resolve().parent
SCRIPT = str(HERE / "msg_exchange_process.py")


def assert_same(expected: object, got: object, path: str = "") -> None:
    if isinstance(expected, dict):
        assert isinstance(got, dict) and set(got) == set(expected), path
        for key in expected:
            assert_same(expected[key], got[key], f"{path}.{key}")
    elif isinstance(expected, list):
        assert isinstance(got, list) and len(got) == len(expected), path
        for i, (e, g) in enumerate(zip(expected, got)):
            assert_same(e, g, f"{path}[{i}]")
    elif isinstance(expected, float):
        assert math.isclose(expected, got, rel_tol=0, abs_tol=0), (path, expected, got)  # bit-exact
    else:
        assert expected == got, (path, expected, got)


@pytest.mark.ros
@pytest.mark.timeout(90)
def test_every_message_type_crosses_processes_intact(processes: ProcessGroup, tmp_path: Path) -> None:
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    out = tmp_path / "received.json"
    sub = processes.python("sub", [SCRIPT, "sub", str(out), "45"])
    processes.python("pub", [SCRIPT, "pub", "7", "50"])
    rc = sub.wait(timeout=60)
    assert rc == 0, processes.log("sub") + processes.log("pub")
    received = json.loads(out.read_text())
    types = interface_types("baja_msgs")
    assert len(types) >= 6 and set(received) == set(types)
    for t in types:
        assert_same(to_plain(fill(message_class(t), 7)), received[t], t)
