"""The live view's listening address: loopback or reachable from the network; bad values refused."""

from __future__ import annotations

import pytest

from baja_control.errors import ConfigError
from baja_control.live.host import is_loopback_host, network_warning


@pytest.mark.parametrize("host", ["127.0.0.1", "127.0.1.1", "::1", "localhost", "LOCALHOST", "localhost."])
def test_loopback_addresses_and_localhost(host: str) -> None:
    assert is_loopback_host(host) is True


@pytest.mark.parametrize("host", ["0.0.0.0", "::", "192.168.1.20", "10.0.0.5", "fe80::1", "car-pc", "car.local"])
def test_wildcards_other_addresses_and_names_may_be_reachable(host: str) -> None:
    assert is_loopback_host(host) is False


@pytest.mark.parametrize("host", ["", " 127.0.0.1", "my host", "car_pc!", "-car", "a" * 254, "1.2.3.4:80", "ws://x"])
def test_a_value_that_is_neither_an_address_nor_a_host_name_is_one_line(host: str) -> None:
    with pytest.raises(ConfigError) as err:
        is_loopback_host(host, "host")
    assert "parameter 'host'" in str(err.value) and repr(host) in str(err.value) and "\n" not in str(err.value)


def test_the_warning_names_the_address_and_the_tunnel() -> None:
    text = network_warning("0.0.0.0", 8765)
    assert "0.0.0.0:8765" in text and "not loopback" in text and "SSH tunnel" in text
