"""The damper driver core against the simulated board on a virtual bus, on a stepped clock:
clamping, refusal of NaN, the counter, every fault -> the fail-safe current with its reason,
recovery after the hold, the frame counters, and the parameters."""

from __future__ import annotations

import math
from itertools import pairwise

import can
import numpy as np
import pytest

from baja_control.drivers.checksum import frame_crc
from baja_control.drivers.damper_can import CAN_ERR_BUSOFF, CAN_ERR_RESTARTED, DamperCanDriver, DriverState
from baja_control.drivers.damper_frames import MODE_CURRENT, MODE_SAFE
from baja_control.drivers.params import DamperDriverNodeParams, DamperDriverParams
from baja_control.errors import ConfigError, ModelInputError
from baja_control.params import load_params
from baja_control.params.paths import resolve_config
from baja_sim.hardware.sim_board import SimBoard

DT = 0.001  # [s]
FAIL_SAFE_A = 0.3  # distinct from the board's own 0 A, so the tests see who commands what
COMMAND = np.array([1.2, 0.4, 2.0, 0.0])


class Rig:
    """Driver + simulated board + a sniffer that sees every command frame."""

    def __init__(self, dbc, rating, buses, **params) -> None:
        self.dbc = dbc
        self.params = DamperDriverParams(fail_safe_current_a=FAIL_SAFE_A, **params)
        self.sniffer = buses.new()
        self.driver_bus = buses.new()
        self.driver = DamperCanDriver(self.params, rating, dbc, self.driver_bus)
        self.board = SimBoard(dbc, rating, buses.new(), start_s=0.0)
        self.t = 0.0
        self.sent: list[tuple[float, object]] = []  # (time, CommandFrame) as the board would decode it
        self.commanding = True
        self.board_running = True
        self._next_request = 0.0

    def run(self, until_s: float, command=COMMAND) -> None:
        while self.t < until_s - 1e-12:
            self.t = round(self.t + DT, 9)
            if self.board_running:
                self.board.step(self.t)
            if self.commanding and self.t >= self._next_request - 1e-12:
                self.driver.request(command, self.t)
                self._next_request = self.t + 0.01
            self.driver.tick(self.t)
            while (msg := self.sniffer.recv(timeout=0.0)) is not None:
                if msg.arbitration_id == self.dbc.command_id:
                    self.sent.append((self.t, self.dbc.decode_command(msg.data)))

    def last_sent(self):
        return self.sent[-1][1]

    def entered(self, state: DriverState, after_s: float) -> float:
        """When the driver first entered ``state`` after ``after_s``."""
        times = [tr.time_s for tr in self.driver.transitions if tr.new == state and tr.time_s > after_s]
        assert times, f"never entered {state.name} after {after_s}: {list(self.driver.transitions)}"
        return times[0]

    def left_to_ok(self, after_s: float) -> float:
        times = [tr.time_s for tr in self.driver.transitions if tr.new == DriverState.OK and tr.time_s > after_s]
        assert times, f"never back to OK after {after_s}: {list(self.driver.transitions)}"
        return times[0]


@pytest.fixture
def rig(dbc, rating, buses) -> Rig:
    r = Rig(dbc, rating, buses)
    r.run(0.3)
    assert r.driver.state == DriverState.OK, r.driver.reason
    return r


def test_nominal_commands_reach_the_coils(rig: Rig):
    assert np.allclose(rig.last_sent().current_a, COMMAND, atol=0.0005)
    assert rig.last_sent().mode == MODE_CURRENT
    assert np.allclose(rig.driver.current_status.current_a, COMMAND, atol=0.0011)
    assert rig.driver.reason == ""
    c = rig.driver.counters
    assert c.bad_checksum_frames == c.repeated_counter_frames == c.lost_frames == c.unknown_frames == 0
    assert c.send_errors == 0 and c.frames_sent == len(rig.sent)


def test_startup_sends_the_boards_safe_mode_until_the_first_command(dbc, rating, buses):
    r = Rig(dbc, rating, buses)
    r.commanding = False
    r.run(0.2)
    assert r.sent and all(f.mode == MODE_SAFE and max(f.current_a) == 0.0 for _, f in r.sent)
    gaps = np.diff([t for t, _ in r.sent])
    assert gaps.max() <= r.params.heartbeat_period_s + DT + 1e-9  # the heartbeat keeps the board's link
    assert r.driver.state == DriverState.COMMAND_STALE and "first current command" in r.driver.reason
    assert not r.board.timed_out


def test_currents_are_clamped_to_the_rating(rig: Rig):
    sent = rig.driver.request([-0.5, 2.5, 1.0, 1e9], rig.t)
    assert np.array_equal(sent, [0.0, 2.0, 1.0, 2.0])
    rig.run(rig.t + 0.001, command=[-0.5, 2.5, 1.0, 1e9])
    assert np.allclose(rig.last_sent().current_a, [0.0, 2.0, 1.0, 2.0])


@pytest.mark.parametrize("bad", [[math.nan, 0.0, 0.0, 0.0], [0.0, math.inf, 0.0, 0.0], [0.1, 0.2, 0.3]])
def test_nan_inf_or_a_wrong_count_is_refused_and_nothing_is_sent(rig: Rig, bad):
    n = rig.driver.counters.frames_sent
    with pytest.raises(ModelInputError, match="damper current command"):
        rig.driver.request(bad, rig.t)
    assert rig.driver.counters.frames_sent == n
    assert rig.driver.counters.refused_commands == 1


def test_counter_advances_by_one_per_frame(rig: Rig):
    counters = [f.counter for _, f in rig.sent]
    assert len(counters) > 20
    assert all((b - a) % 16 == 1 for a, b in pairwise(counters))
    assert rig.board.stats["counter"] == 0 and rig.board.stats["checksum"] == 0


def _check_failsafe_and_recovery(
    rig: Rig, state: DriverState, reason: str, inject, clear, within_s: float, frames_reach: bool = True
) -> None:
    t_fault = rig.t
    inject()
    rig.run(t_fault + 0.3)
    t_enter = rig.entered(state, t_fault)
    assert t_enter - t_fault <= within_s + 1e-9, (t_enter - t_fault, within_s)
    assert rig.driver.state == state and reason in rig.driver.reason, rig.driver.reason
    # every frame after the entry carries the fail-safe current on all four channels
    after = [f for t, f in rig.sent if t > t_enter]
    if frames_reach:
        assert after and all(np.allclose(f.current_a, FAIL_SAFE_A, atol=0.0005) for f in after)
    else:  # the frames are lost on the way: what the driver sends is the fail-safe
        assert not after
    assert np.array_equal(rig.driver.commanded_a, np.full(4, FAIL_SAFE_A))
    entries = rig.driver.counters.failsafe_entries
    t_clear = rig.t
    clear()
    rig.run(t_clear + 0.5)
    t_ok = rig.left_to_ok(t_clear)
    hold = rig.params.recovery_hold_s
    assert hold <= t_ok - t_clear <= hold + 0.05, t_ok - t_clear  # not before the hold; soon after
    assert rig.driver.state == DriverState.OK
    assert np.allclose(rig.last_sent().current_a, COMMAND, atol=0.0005)
    assert rig.driver.counters.failsafe_entries == entries


def _set(obj, name, value, index=None):
    def f():
        if index is None:
            setattr(obj, name, value)
        else:
            getattr(obj, name)[index] = value

    return f


def test_board_missing(rig: Rig):
    p = rig.params
    _check_failsafe_and_recovery(
        rig,
        DriverState.BOARD_MISSING,
        "board missing: no frame from the board",
        _set(rig.board, "silent", True),
        _set(rig.board, "silent", False),
        within_s=p.board_timeout_s + 0.01 + 2 * DT,
    )


def test_feedback_stale_on_bad_checksums(rig: Rig):
    _check_failsafe_and_recovery(
        rig,
        DriverState.FEEDBACK_STALE,
        "no valid DamperStatus",
        _set(rig.board, "corrupt_checksum", True),
        _set(rig.board, "corrupt_checksum", False),
        within_s=rig.params.feedback_timeout_s + 0.01 + 2 * DT,
    )
    assert rig.driver.counters.bad_checksum_frames >= 2 * 4


def test_feedback_stale_on_a_frozen_counter(rig: Rig):
    _check_failsafe_and_recovery(
        rig,
        DriverState.FEEDBACK_STALE,
        "repeated counters",
        _set(rig.board, "freeze_counter", True),
        _set(rig.board, "freeze_counter", False),
        within_s=rig.params.feedback_timeout_s + 0.01 + 2 * DT,
    )
    assert rig.driver.counters.repeated_counter_frames >= 2 * 4


@pytest.mark.parametrize(
    "attr, index, on, off, reason",
    [
        ("open_coil", 0, True, False, "open coil FL"),
        ("short_circuit", 3, True, False, "short circuit RR"),
    ],
)
def test_board_fault_bits(rig: Rig, attr, index, on, off, reason):
    _check_failsafe_and_recovery(
        rig,
        DriverState.BOARD_FAULT,
        reason,
        _set(rig.board, attr, on, index),
        _set(rig.board, attr, off, index),
        within_s=0.01 + 2 * DT,
    )


def test_board_over_temperature(rig: Rig):
    _check_failsafe_and_recovery(
        rig,
        DriverState.BOARD_FAULT,
        "over-temperature RL",
        lambda: rig.board.set_coil_temperature(2, 90.0),
        lambda: rig.board.set_coil_temperature(2, 40.0),
        within_s=0.01 + 2 * DT,
    )


def test_board_undervoltage(rig: Rig):
    _check_failsafe_and_recovery(
        rig,
        DriverState.BOARD_FAULT,
        "undervoltage (8.0 V)",
        _set(rig.board, "supply_voltage_v", 8.0),
        _set(rig.board, "supply_voltage_v", 12.0),
        within_s=0.01 + 2 * DT,
    )


class FailingBus:
    """A bus whose sends fail while ``failing`` (a CAN controller that went bus-off), or are
    lost without an error while ``dropping`` (a broken transmit line)."""

    def __init__(self, bus) -> None:
        self.bus = bus
        self.failing = False
        self.dropping = False

    def send(self, msg, timeout=None):
        if self.failing:
            raise can.CanOperationError("Failed to transmit: [Errno 105] No buffer space available")
        if not self.dropping:
            self.bus.send(msg, timeout=timeout)

    def recv(self, timeout=None):
        return self.bus.recv(timeout=timeout)


def test_bus_off_when_sends_fail(dbc, rating, buses):
    r = Rig(dbc, rating, buses)
    failing = FailingBus(r.driver_bus)
    r.driver.bus = failing
    r.run(0.3)
    _check_failsafe_and_recovery(
        r,
        DriverState.BUS_OFF,
        "bus-off: send failed: Failed to transmit",
        _set(failing, "failing", True),
        _set(failing, "failing", False),
        within_s=0.01 + DT,
        frames_reach=False,
    )
    assert r.driver.counters.send_errors >= 20


def test_bus_off_error_frame_and_restart(rig: Rig, buses):
    controller = buses.new()  # stands for the CAN controller's error reports
    t = rig.t
    controller.send(can.Message(arbitration_id=CAN_ERR_BUSOFF, is_error_frame=True, data=bytes(8)))
    rig.driver.poll(t)
    rig.driver.update(t)
    assert rig.driver.state == DriverState.BUS_OFF and "bus-off error frame" in rig.driver.reason
    assert rig.driver.counters.error_frames == 1
    controller.send(can.Message(arbitration_id=CAN_ERR_RESTARTED, is_error_frame=True, data=bytes(8)))
    rig.driver.poll(t + 0.001)
    rig.driver.update(t + 0.001)
    assert rig.driver.state == DriverState.BUS_OFF and "recovering from BUS_OFF" in rig.driver.reason
    rig.run(t + 0.2)
    assert rig.driver.state == DriverState.OK


def test_no_bus_is_bus_off_until_one_is_given(dbc, rating, buses):
    r = Rig(dbc, rating, buses)
    r.driver.set_bus(None, "cannot open the CAN bus: link down")
    r.run(0.2)
    assert r.driver.state == DriverState.BUS_OFF and r.driver.reason == "bus-off: cannot open the CAN bus: link down"
    assert not r.sent and np.array_equal(r.driver.commanded_a, np.full(4, FAIL_SAFE_A))
    t = r.t
    r.driver.set_bus(r.driver_bus)
    r.run(t + 0.4)
    assert r.left_to_ok(t) - t >= r.params.recovery_hold_s and r.driver.state == DriverState.OK


def test_command_stale_and_fresh_command_recovers_at_once(rig: Rig):
    t_stop = rig.t
    rig.commanding = False
    rig.run(t_stop + 0.2)
    t_enter = rig.entered(DriverState.COMMAND_STALE, t_stop)
    p = rig.params
    assert p.command_timeout_s - 0.01 <= t_enter - t_stop <= p.command_timeout_s + 2 * DT
    assert "command stale: no control/damper_current" in rig.driver.reason
    after = [(t, f) for t, f in rig.sent if t > t_enter]
    assert after and all(np.allclose(f.current_a, FAIL_SAFE_A, atol=0.0005) for _, f in after)
    gaps = np.diff([t for t, _ in after])
    assert gaps.max() <= p.heartbeat_period_s + DT + 1e-9  # the heartbeat goes on
    assert not rig.board.timed_out  # so the board never falls back on its own timeout
    t_resume = rig.t
    rig.commanding = True
    rig._next_request = t_resume
    rig.run(t_resume + 0.005)
    assert rig.left_to_ok(t_resume) - t_resume <= 2 * DT  # a fresh command needs no hold
    assert np.allclose(rig.last_sent().current_a, COMMAND, atol=0.0005)


def test_board_command_timeout_bit_is_a_fault(dbc, rating, buses):
    """The driver's frames stop reaching the board without a send error (a broken transmit
    line): the board falls back to its safe current after its own timeout (the DBC's) and says so; the driver
    reports the board fault and commands the fail-safe."""
    r = Rig(dbc, rating, buses)
    lossy = FailingBus(r.driver_bus)
    r.driver.bus = lossy
    r.run(0.3)
    _check_failsafe_and_recovery(
        r,
        DriverState.BOARD_FAULT,
        "board command timeout (board at its safe current)",
        _set(lossy, "dropping", True),
        _set(lossy, "dropping", False),
        within_s=dbc.command_timeout_s + 0.01 + 2 * DT,
        frames_reach=False,
    )


def test_unknown_malformed_and_lost_frames_are_counted(rig: Rig, buses):
    other = buses.new()
    other.send(can.Message(arbitration_id=0x123, data=bytes(8), is_extended_id=False))
    other.send(can.Message(arbitration_id=rig.dbc.current_status_id, data=bytes(8), is_extended_id=True))
    other.send(can.Message(arbitration_id=rig.dbc.current_status_id, data=bytes(5), is_extended_id=False))
    rig.run(rig.t + 0.002)
    c = rig.driver.counters
    assert c.unknown_frames == 2 and c.malformed_frames == 1
    # a status frame two counters ahead of the board's: one frame lost (accepted)
    last = rig.driver.current_status
    data = bytearray(rig.dbc.encode_current_status((last.counter + 2) % 16, MODE_CURRENT, [0.0] * 4))
    data[0] = frame_crc(data, rig.dbc.current_status_id)
    rig.driver.receive(
        can.Message(arbitration_id=rig.dbc.current_status_id, data=bytes(data), is_extended_id=False), rig.t
    )
    assert c.lost_frames == 1 and rig.driver.current_status.counter == (last.counter + 2) % 16


def test_close_sends_the_boards_safe_mode(rig: Rig):
    rig.driver.close(rig.t)
    rig.run(rig.t + 0.001, command=COMMAND)
    modes = [f.mode for _, f in rig.sent[-3:]]
    assert MODE_SAFE in modes


def test_parameters_from_the_config_file_and_their_checks(rating, dbc, buses):
    p = load_params(resolve_config("can.yaml"), DamperDriverNodeParams, "damper_driver")
    assert p.bus.interface == "socketcan" and p.bus.channel == "can0"
    assert p.fail_safe_current_a == 0.0 and p.heartbeat_period_s < p.command_timeout_s
    with pytest.raises(ConfigError, match=r"heartbeat_period_s.*command_timeout_s"):
        DamperDriverParams(heartbeat_period_s=0.05, command_timeout_s=0.04)
    with pytest.raises(ConfigError, match=r"bus\.interface.*'can'.*one of"):
        DamperDriverNodeParams.from_mapping({"bus": {"interface": "can"}}, origin="x.yaml")
    with pytest.raises(ConfigError, match=r"fail_safe_current_a.*1\.5.*exceeds mr_damper\.max_current_a = 1\.0"):
        DamperCanDriver(
            DamperDriverParams(fail_safe_current_a=1.5),
            rating.replace(max_current_a=1.0, continuous_current_a=1.0),
            dbc,
            buses.new(),
        )
    with pytest.raises(ConfigError, match="exceeds the DBC's command range"):
        DamperCanDriver(DamperDriverParams(), rating.replace(max_current_a=3.0), dbc, buses.new())
    # the heartbeat must come before the board's own timeout (the DBC's BoardCommandTimeout)
    slow = DamperDriverParams(heartbeat_period_s=dbc.command_timeout_s, command_timeout_s=0.5)
    with pytest.raises(ConfigError, match=r"heartbeat_period_s.*not below the board's own command timeout"):
        DamperCanDriver(slow, rating, dbc, buses.new())


def test_the_timeouts_end_a_dead_stack_or_bus_in_the_failsafe_within_50_ms(dbc):
    """The configured timeouts against the 50 ms fail-safe target and the 100 Hz period: the
    board's own timeout (a dead bus: nothing reaches it) and the driver's command timeout plus
    its poll (a dead control stack) are each within 50 ms of the last command; both exceed
    three control periods, and the heartbeat comes at least twice per board timeout."""
    p = load_params(resolve_config("can.yaml"), DamperDriverNodeParams, "damper_driver")
    period_s = 0.01  # config/control.yaml damper_controller period_s (seed Ch. 4.4.1: 100 Hz)
    assert 3 * period_s < dbc.command_timeout_s <= 0.05
    assert 3 * period_s < p.command_timeout_s and p.command_timeout_s + p.graph.poll_period_s <= 0.05
    assert 2 * p.heartbeat_period_s <= dbc.command_timeout_s


@pytest.mark.parametrize("fault", ["command_stale", "board_fault"])
def test_the_failsafe_frame_goes_out_when_the_fault_is_seen(rig: Rig, fault: str):
    """Not at the next heartbeat or command: the frame of the tick that saw the fault carries the
    fail-safe, so the commanded current the driver reports from then on is what it sent."""
    t0 = rig.t
    if fault == "command_stale":
        rig.commanding = False
        state = DriverState.COMMAND_STALE
    else:
        rig.board.open_coil[1] = True
        state = DriverState.BOARD_FAULT
    rig.run(t0 + 0.2)
    t_enter = rig.entered(state, t0)
    # the sniffer reads each frame in the step it was sent: the last frame of the entry's step
    # (a command may have gone out earlier in it, before the status frames were read)
    at_entry = [f for t, f in rig.sent if t == pytest.approx(t_enter, abs=1e-9)]
    assert at_entry and np.allclose(at_entry[-1].current_a, FAIL_SAFE_A, atol=0.0005), at_entry
    assert np.allclose(rig.driver.commanded_a, FAIL_SAFE_A)
