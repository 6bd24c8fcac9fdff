"""The damper controller's watchdog timer: silent while demands come on time, the
fail-safe held at the control rate once they stop. A real node in a child process."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from baja_sim.process_group import ProcessGroup

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
SCRIPT = str(HERE / "damper_timing_process.py")


@pytest.mark.ros
@pytest.mark.timeout(90)
def test_on_time_demands_wake_only_the_status_timer_and_a_stale_demand_is_held_at_the_control_rate(
    processes: ProcessGroup, tmp_path: Path
) -> None:
    out = tmp_path / "timing.json"
    # A 0.2 s watchdog (35 ms on the car): a pause of this busy 2-core machine between two
    # fed demands must not count as a lost demand; the mechanism under test is the same.
    proc = processes.python(
        "damper",
        [
            SCRIPT,
            str(out),
            "--ros-args",
            "--params-file",
            str(REPO / "config" / "control.yaml"),
            "-p",
            "watchdog.stale_timeout_s:=0.2",
        ],
    )
    assert proc.wait(timeout=60) == 0, processes.log("damper")
    r = json.loads(out.read_text())
    # Nominal: 200 demands, and no timer but the status timer fired (a deadline re-armed by
    # each demand never expires; a hold timer at the control period would add ~200).
    status_calls = r["nominal_s"] * r["status_rate_hz"]
    assert r["timers_nominal"] <= status_calls + 2, r["timers_nominal"]
    sent = r["sent"]
    nominal = [s for s in sent if s[0] <= r["t_last_demand"]]
    assert len(nominal) == round(r["nominal_s"] / r["period_s"]) and all(s[1] == 0 for s in nominal)
    # Stale: the first fail-safe once the last demand is stale_timeout_s old (its age runs
    # from its stamp), never sooner; later only by the timer's wake-up on this machine: at
    # most the pauses this run saw (how late the feeding loop woke, at most) plus three
    # control periods. Then one command per control period, every one the fail-safe (0 A,
    # soft), none nominal.
    stale = [s for s in sent if s[0] > r["t_last_demand"]]
    assert stale and all(s[1] == 1 for s in stale), stale[:3]
    since_stamp = stale[0][0] - r["t_last_stamped"]
    slack = r["max_wake_late_s"] + 3 * r["period_s"]
    assert r["timeout_s"] - 0.001 <= since_stamp <= r["timeout_s"] + slack, (since_stamp, slack)
    first_delay = stale[0][0] - r["t_last_demand"]  # the stale phase's span starts with the silence
    # (the timer keeps its phase: a firing delayed by the machine is followed by one on time,
    # so single gaps vary; the median and the count are the rate)
    gaps = np.diff([s[0] for s in stale])
    assert np.median(gaps) == pytest.approx(r["period_s"], rel=0.2), gaps
    expected = (r["stale_s"] - first_delay) / r["period_s"]
    assert 0.5 * expected <= len(stale) <= expected + 2, (len(stale), expected)
    assert all(s[2] == [0.0, 0.0, 0.0, 0.0] for s in stale)
    # And the timers that did fire while stale were the hold (one per period) plus status.
    assert r["timers_stale"] <= len(stale) + r["stale_s"] * r["status_rate_hz"] + 3
