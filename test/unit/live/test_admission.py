"""The live view's caps per client: served clients, subscriptions, subscribes per second."""

from __future__ import annotations

import pytest

from baja_control.errors import ConfigError
from baja_control.live.admission import Admission
from baja_control.live.params import LiveViewParams


def test_a_subscribe_unsubscribe_flood_is_cut_to_the_rate():
    adm = Admission(max_clients=4, max_subscriptions=32, control_rate_hz=5.0, control_burst=32)
    applied = 0
    n, span_s = 5000, 3.3  # the hostile pass: 5000 pairs in 3.3 s from one client
    for k in range(n):
        now = span_s * k / n
        if adm.subscribe(1, 7, now):
            applied += 1
            assert adm.unsubscribe(1, 7)
        else:
            assert not adm.unsubscribe(1, 7)  # the unsubscribe of a refused subscribe is ignored
    # the burst, then the rate: 32 + 5/s x 3.3 s, not 5000
    assert applied == pytest.approx(32 + 5.0 * span_s, abs=1.0)
    assert adm.refused.rate == n - applied


def test_clients_beyond_max_are_refused_until_one_leaves():
    adm = Admission(max_clients=2, max_subscriptions=8, control_rate_hz=5.0, control_burst=8)
    assert adm.subscribe(1, 1, 0.0) and adm.subscribe(2, 1, 0.0)
    assert not adm.subscribe(3, 1, 0.0) and adm.refused.clients == 1
    assert adm.unsubscribe(1, 1)  # client 1 holds nothing: its slot is free
    assert adm.subscribe(3, 1, 0.1) and adm.served == 2


def test_subscriptions_per_client_are_capped_and_a_repeat_changes_nothing():
    adm = Admission(max_clients=2, max_subscriptions=3, control_rate_hz=100.0, control_burst=100)
    assert all(adm.subscribe(1, ch, 0.0) for ch in (1, 2, 3))
    assert not adm.subscribe(1, 4, 0.0) and adm.refused.subscriptions == 1
    assert not adm.subscribe(1, 2, 0.0)  # already admitted
    assert adm.refused.total == 1


def test_a_layout_opening_every_channel_at_once_is_served():
    p = LiveViewParams()
    adm = Admission(p.max_clients, p.max_subscriptions_per_client, p.control_rate_hz, p.control_burst)
    assert all(adm.subscribe(1, ch, 0.0) for ch in range(14))  # the default mapping's 14 channels


@pytest.mark.parametrize(
    "bad",
    [{"max_clients": 0}, {"max_subscriptions_per_client": 0}, {"control_rate_hz": 0.0}, {"control_burst": 0}],
)
def test_the_caps_are_checked_parameters(bad):
    with pytest.raises(ConfigError, match=next(iter(bad))):
        LiveViewParams.from_mapping(bad, origin="live_view parameters")
