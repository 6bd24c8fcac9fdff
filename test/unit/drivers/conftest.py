"""Shared pieces of the driver tests: the DBC, the MR damper rating, in-process CAN buses.

Every bus is python-can's ``virtual`` interface on a channel unique to the test, so no
traffic leaves the process and tests never hear each other.
"""

from __future__ import annotations

import uuid
from collections.abc import Iterator

import can
import pytest

from baja_control.drivers.damper_frames import DamperDbc
from baja_control.params.paths import resolve_config
from baja_control.vehicle import MrDamperLimits


@pytest.fixture(scope="session")
def dbc() -> DamperDbc:
    return DamperDbc(resolve_config("can/damper_driver.dbc"))


@pytest.fixture
def rating() -> MrDamperLimits:
    """The vehicle file's ratings (2 A, 5 -> 7 ohm, 12 V, 15 ms) with a slow thermal constant
    where a test needs the coil's temperature to stay put."""
    from baja_control.vehicle import load_vehicle_description

    return load_vehicle_description("vehicle.yaml").mr_damper


class Buses:
    """Virtual buses on one fresh channel; all shut down at teardown."""

    def __init__(self) -> None:
        self.channel = f"test-{uuid.uuid4().hex}"
        self._open: list[can.BusABC] = []

    def new(self) -> can.BusABC:
        bus = can.Bus(interface="virtual", channel=self.channel, receive_own_messages=False)
        self._open.append(bus)
        return bus

    def close(self) -> None:
        for bus in self._open:
            bus.shutdown()


@pytest.fixture
def buses() -> Iterator[Buses]:
    b = Buses()
    try:
        yield b
    finally:
        b.close()
