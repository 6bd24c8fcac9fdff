"""The rehearsal's virtual CAN between processes: python-can's own socketcand client against
the loopback hub (baja_sim.hardware.can_hub), as the car's nodes open it (``open_bus`` with
``bus.interface: socketcand``). Loopback only; every socket closed."""

from __future__ import annotations

import time

import can
import pytest

from baja_control.drivers.bus import open_bus
from baja_control.drivers.damper_can import CAN_ERR_BUSOFF, CAN_ERR_RESTARTED
from baja_control.drivers.params import CanBusParams
from baja_control.errors import ConfigError
from baja_sim.hardware.can_hub import HANDSHAKE_QUIET_S, CanHub, HubError, send_fault


@pytest.fixture
def hub():
    h = CanHub()
    yield h
    h.close()


def _recv(bus, timeout_s: float = 5.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        msg = bus.recv(timeout=0.1)
        if msg is not None:
            return msg
    return None


def test_frames_cross_between_a_client_and_a_device_of_one_channel_only(hub) -> None:
    board = hub.bus("can0")
    other = hub.bus("can1")
    client = open_bus(CanBusParams(interface="socketcand", channel="can0", port=hub.port))
    try:
        time.sleep(2 * HANDSHAKE_QUIET_S)
        client.send(can.Message(arbitration_id=0x123, data=bytes([1, 2, 0xAB]), is_extended_id=False))
        got = board.recv(timeout=5.0)
        assert got.arbitration_id == 0x123 and bytes(got.data) == bytes([1, 2, 0xAB])
        assert other.recv(timeout=0.2) is None  # another channel is another bus
        board.send(can.Message(arbitration_id=0x321, data=bytes(range(8)), is_extended_id=False))
        back = _recv(client)
        assert back.arbitration_id == 0x321 and bytes(back.data) == bytes(range(8)) and not back.is_extended_id
    finally:
        client.shutdown()


def test_bus_off_sends_the_error_frames_socketcan_would_and_drops_the_frames_between(hub) -> None:
    board = hub.bus("can0")
    client = open_bus(CanBusParams(interface="socketcand", channel="can0", port=hub.port))
    try:
        time.sleep(2 * HANDSHAKE_QUIET_S)
        send_fault(hub.port, ["busoff", "can0", "on"])
        err = _recv(client)
        assert err.is_error_frame and err.arbitration_id & CAN_ERR_BUSOFF
        client.send(can.Message(arbitration_id=0x100, data=b"\x01", is_extended_id=False))
        board.send(can.Message(arbitration_id=0x200, data=b"\x02", is_extended_id=False))
        assert board.recv(timeout=0.3) is None and client.recv(timeout=0.3) is None
        send_fault(hub.port, ["busoff", "can0", "off"])
        back = _recv(client)
        assert back.is_error_frame and back.arbitration_id & CAN_ERR_RESTARTED
        assert hub.stats["can0"]["dropped"] == 2
    finally:
        client.shutdown()


def test_bad_fault_commands_are_refused_and_the_hub_serves_loopback_only(hub) -> None:
    with pytest.raises(HubError, match="expected one of"):
        send_fault(hub.port, ["format_disk"])
    with pytest.raises(HubError):
        send_fault(hub.port, ["busoff", "can0", "maybe"])
    with pytest.raises(HubError, match="loopback"):
        CanHub(host="0.0.0.0")


def test_the_nodes_reach_a_socketcand_server_on_this_machine_only() -> None:
    with pytest.raises(ConfigError, match="host"):
        CanBusParams(interface="socketcand", host="192.168.1.10")
    with pytest.raises(ConfigError, match="port"):
        CanBusParams(interface="socketcand", port=70000)
