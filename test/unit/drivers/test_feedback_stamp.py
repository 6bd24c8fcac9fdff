"""The damper driver's feedback stamp: the status frame's reception by the interface when that
is plausible (within the board timeout before the driver took the frame, not after it), else
the take; and the driver keeps the interface timestamp of the newest valid status frame."""

from __future__ import annotations

import pytest

from baja_control.drivers.damper_can import STAMP_AHEAD_NS, reception_stamp_ns

TAKEN_NS = 1_798_000_000_000_000_000  # the take, on the node's (system) clock [ns]
WINDOW_S = 0.05


@pytest.mark.parametrize(
    "bus_offset_s, expected_offset_ns",
    [
        (-0.012, -12_000_000),  # a frame the driver took 12 ms after the bus had it: the bus's time
        (-WINDOW_S, -50_000_000),  # at the window's edge: still the bus's time
        (-WINDOW_S - 0.001, 0),  # older than the board timeout: not this frame's reception
        (0.0005, 0),  # within the clocks' read jitter after the take: the take
        (STAMP_AHEAD_NS * 2e-9, 0),  # later than the take (a clock step back meanwhile): the take
    ],
)
def test_the_stamp_is_the_reception_when_plausible(bus_offset_s: float, expected_offset_ns: int) -> None:
    bus_time_s = TAKEN_NS * 1e-9 + bus_offset_s
    got = reception_stamp_ns(TAKEN_NS, bus_time_s, WINDOW_S)
    assert got - TAKEN_NS == pytest.approx(expected_offset_ns, abs=1_000)  # float seconds: ~0.2 us


def test_no_timestamp_or_another_clock_gives_the_take() -> None:
    assert reception_stamp_ns(TAKEN_NS, 0.0, WINDOW_S) == TAKEN_NS  # the interface gave none
    sim_taken_ns = 12_340_000_000  # a node on sim time: the bus's wall-clock stamp is far off
    assert reception_stamp_ns(sim_taken_ns, TAKEN_NS * 1e-9, WINDOW_S) == sim_taken_ns


def test_the_driver_keeps_the_interface_timestamp_of_the_newest_status_frame() -> None:
    import can

    from baja_control.drivers.damper_can import DamperCanDriver, DamperDriverParams
    from baja_control.drivers.damper_frames import DamperDbc
    from baja_control.params.paths import resolve_config
    from baja_control.vehicle import load_vehicle_description

    dbc = DamperDbc(resolve_config("can/damper_driver.dbc"))
    rating = load_vehicle_description("vehicle.yaml").mr_damper
    board, bus = (can.Bus(interface="virtual", channel="feedback-stamp") for _ in range(2))
    try:
        driver = DamperCanDriver(DamperDriverParams(), rating, dbc, bus)
        assert driver.status_bus_time_s == 0.0  # nothing received yet
        for counter, frame_id in ((1, dbc.current_status_id), (1, dbc.coil_status_id)):
            data = (
                dbc.encode_current_status(counter, 0, [0.0] * 4)
                if frame_id == dbc.current_status_id
                else dbc.encode_coil_status(counter, 12.0, [5.0] * 4)
            )
            msg = can.Message(arbitration_id=frame_id, data=data, is_extended_id=False, timestamp=1234.5)
            assert driver.receive(msg, now_s=10.0) == 1
        assert driver.status_bus_time_s == 1234.5
        late = can.Message(
            arbitration_id=dbc.current_status_id,
            data=dbc.encode_current_status(2, 0, [0.0] * 4),
            is_extended_id=False,
            timestamp=1234.51,
        )
        assert driver.receive(late, now_s=10.02) == 1
        assert driver.status_bus_time_s == 1234.51  # the newest valid frame's
    finally:
        board.shutdown()
        bus.shutdown()
