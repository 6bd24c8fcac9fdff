"""A subscription the node reads itself (``polled``, the damper controller's damper/feedback)
costs the lean executor no wake-up while messages arrive on it, and the node can still take
the newest message. (An unread subscription's QoS event handlers left in the wait set made
the wait return at once: the control stack spun at 100 % CPU while the board published.)"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup

SCRIPT = str(Path(__file__).resolve().parent / "polled_wake_process.py")


@pytest.mark.ros
@pytest.mark.timeout(90)
def test_a_polled_subscription_never_wakes_the_executor(processes: ProcessGroup) -> None:
    proc = processes.python("polled", [SCRIPT])
    assert proc.wait(timeout=60) == 0, processes.log("polled")
    r = json.loads(processes.log("polled").strip().splitlines()[-1])
    # Nothing in the wait set is ever ready: each spin_once waits its whole timeout, so the
    # window holds about window / wait of them (a few more for graph events). A busy wait
    # returns thousands of times.
    assert r["wakes"] <= r["window_s"] / r["wait_s"] + 4, r
    assert r["callbacks"]["subscription"] == 0, r
    assert r["taken"] is not None and r["taken"] > 100.0, r  # the newest message, taken by the node
