"""Per-sensor drivers on their own free-running clocks: the stamps mapped onto the
receiver's clock group into one sample per period, are never later than their reception,
keep the drivers' sampling intervals, and a stamp beyond the window is refused."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_control.graph.node_params import GraphLinks
from baja_control.graph.sensor_clock import MAX_CLOCK_DRIFT, SensorClocks
from baja_control.graph.sync import StampSynchronizer

SLOTS = ("suspension", "accelerometers", "imu", "gyro")
PERIOD_NS = 10_000_000
#: Each driver's clock minus the receiver's [ns]: on it, behind by 0.4 s, ahead by 0.3 s, 1 ms.
OFFSETS_NS = {"suspension": 0, "accelerometers": -400_000_000, "imu": 300_000_000, "gyro": 1_000_000}
WINDOW_NS = 500_000_000


def _run(n: int, rng: np.random.Generator, drift: float = 0.0):
    clocks = SensorClocks(SLOTS, WINDOW_NS)
    sync = StampSynchronizer(SLOTS, tolerance_ns=2_000_000)
    groups, mapped_by_slot = [], {s: [] for s in SLOTS}
    t0 = 10_000_000_000  # the receiver's clock at the first sample [ns]
    for k in range(n):
        sampled = t0 + k * PERIOD_NS  # the instant every sensor sampled, on the receiver's clock
        for slot in SLOTS:
            delay = int(200_000 + rng.uniform(0, 800_000))  # 0.2-1 ms on the way
            rx = sampled + delay
            own = sampled + OFFSETS_NS[slot] + int(drift * (sampled - t0) if slot == "imu" else 0)
            m = clocks.map(slot, own, rx)
            assert m is not None and m <= rx  # never later than its reception: no future stamp
            mapped_by_slot[slot].append(m)
            g = sync.add(slot, m, slot)
            if g is not None:
                groups.append(g)
    return clocks, sync, groups, mapped_by_slot


def test_free_running_stamps_group_into_one_sample_per_period():
    clocks, sync, groups, mapped = _run(300, np.random.default_rng(1))
    # one group per sample, nothing dropped (the first may be lost while the offsets settle)
    assert len(groups) >= 299 and sync.dropped <= 1
    for slot in SLOTS:
        steps = np.diff(mapped[slot][10:])
        # intervals of the driver's own clock (offset settled to the smallest delay): 10 ms +- the
        # delay spread, never the 0.3-0.4 s offsets
        assert np.all(np.abs(steps - PERIOD_NS) <= 800_000), slot
        # the offset found (receiver minus driver clock) is the driver's offset undone plus a
        # delay the rule keeps between the smallest (0.2 ms) and the largest (1 ms) one
        assert 200_000 <= clocks.offset_ns(slot) + OFFSETS_NS[slot] <= 1_000_000, slot


def test_a_drifting_driver_clock_is_followed():
    _clocks, sync, groups, _mapped = _run(1000, np.random.default_rng(2), drift=-0.5 * MAX_CLOCK_DRIFT)
    assert len(groups) >= 995 and sync.dropped <= 5


def test_a_stamp_beyond_the_window_is_refused_and_counted():
    clocks = SensorClocks(SLOTS, WINDOW_NS)
    rx = 10_000_000_000
    assert clocks.map("imu", rx + WINDOW_NS + 1, rx) is None
    assert clocks.map("imu", rx - WINDOW_NS - 1, rx) is None
    assert clocks.refused == 2
    assert clocks.map("imu", rx + WINDOW_NS, rx) == rx  # on the edge: taken, mapped to its reception


def test_the_window_is_a_bounded_declared_parameter():
    assert GraphLinks().sensor_clock_window_s == 0.0  # default: stamps on this computer's clock
    assert GraphLinks.from_mapping({"sensor_clock_window_s": 0.5}).sensor_clock_window_s == 0.5
    with pytest.raises(ConfigError, match="sensor_clock_window_s"):
        GraphLinks.from_mapping({"sensor_clock_window_s": 5.0})
    with pytest.raises(ValueError):
        SensorClocks(SLOTS, 0)
