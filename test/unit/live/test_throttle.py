"""The live view's rate cap, on an injected clock: the delivered rate, the window bound, no
starvation after a gap, jitter not lowering the rate, bad rates refused."""

from __future__ import annotations

import itertools
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from baja_control.errors import ConfigError
from baja_control.live.throttle import Throttle

MS = 1_000_000


def _admitted(rate_hz: float, times_ns: list[int]) -> list[int]:
    th = Throttle(rate_hz)
    return [t for t in times_ns if th.admit(t)]


def test_a_steady_100_hz_stream_capped_at_25_hz_keeps_every_fourth_sample() -> None:
    times = [k * 10 * MS for k in range(1000)]  # 10 s at 100 Hz
    kept = _admitted(25.0, times)
    # the first slot takes a sample up to half a period early (20 ms), then the 40 ms grid holds
    assert kept[:2] == [0, 20 * MS]
    assert kept[1:] == times[2::4]


def test_a_stream_slower_than_the_cap_passes_whole() -> None:
    times = [k * 100 * MS for k in range(50)]  # 10 Hz under a 25 Hz cap
    assert _admitted(25.0, times) == times


def test_jitter_does_not_lower_the_delivered_rate() -> None:
    rng = random.Random(7)
    # 100 Hz with +-3 ms of reception jitter, 60 s: the cap's 25 Hz is delivered, within one message
    times = sorted(k * 10 * MS + rng.randint(-3 * MS, 3 * MS) for k in range(6000))
    kept = _admitted(25.0, times)
    assert abs(len(kept) - 25 * 60) <= 1


def test_the_newest_sample_of_each_40_ms_take_is_forwarded() -> None:
    """As the node runs it: woken every 40-42 ms, it takes the newest sample of a 100 Hz stream
    received with 0-3 ms of jitter, so two takes' samples can be 37 ms apart; every one of them
    must pass a 25 Hz cap (a cap without early slots would drop about every other one)."""
    rng = random.Random(3)
    arrivals = [k * 10 * MS + rng.randint(0, 3 * MS) for k in range(1100)]
    newest, t, j = [], 0, 0
    while t < 10_000 * MS:
        t += 40 * MS + rng.randint(0, 2 * MS)
        while j + 1 < len(arrivals) and arrivals[j + 1] <= t:
            j += 1
        if not newest or arrivals[j] != newest[-1]:
            newest.append(arrivals[j])
    assert min(b - a for a, b in itertools.pairwise(newest)) < 40 * MS  # the case the early slots are for
    kept = _admitted(25.0, newest)
    assert len(kept) == len(newest)


def test_after_a_gap_the_next_message_passes_and_the_grid_restarts() -> None:
    times = [0, 10 * MS, 5_000 * MS, 5_010 * MS, 5_030 * MS, 5_070 * MS]
    assert _admitted(25.0, times) == [0, 5_000 * MS, 5_030 * MS, 5_070 * MS]


@settings(max_examples=200, deadline=None)
@given(
    rate=st.sampled_from([1.0, 10.0, 25.0, 60.0]),
    gaps_us=st.lists(st.integers(min_value=0, max_value=60_000), min_size=1, max_size=400),
)
def test_no_window_holds_more_than_rate_times_length_plus_two_and_a_half(rate: float, gaps_us: list[int]) -> None:
    times, t = [], 0
    for g in gaps_us:
        t += g * 1000
        times.append(t)
    kept = _admitted(rate, times)
    # brute force over every window [kept[i], kept[i] + T] with T = 1 s and T = 3 periods
    for window_ns in (1_000_000_000, int(3e9 / rate)):
        bound = window_ns / 1e9 * rate + 2.5
        j = 0
        for i in range(len(kept)):
            while j < len(kept) and kept[j] <= kept[i] + window_ns:
                j += 1
            assert j - i < bound, (rate, window_ns, kept[i:j])


@pytest.mark.parametrize("rate", [0.0, -1.0, float("inf"), float("nan")])
def test_a_rate_that_is_not_positive_and_finite_is_refused(rate: float) -> None:
    with pytest.raises(ConfigError, match="expected a finite rate > 0 Hz"):
        Throttle(rate)
