"""CAN that recovers: the bus link, the damper driver's core and the sensor bridge's reader
against a fake SocketCAN interface that goes down (ENETDOWN), is unplugged (ENODEV/ENXIO)
or goes bus-off, then comes back, on a stepped clock. Each fault: the fail-safe (driver) or
ERROR (bridge) naming it, the bus reopened every retry period, the fault cleared once frames
flow again, every event counted."""

from __future__ import annotations

import errno

import can
import numpy as np
import pytest

from baja_control.drivers.bus_link import CAN_ERR_BUSOFF, CAN_ERR_RESTARTED, BusLink, error_number
from baja_control.drivers.damper_can import DamperCanDriver, DriverState
from baja_control.drivers.daq_decoder import DaqDecoder
from baja_control.drivers.daq_frames import DaqDbc
from baja_control.drivers.daq_params import DaqBridgeParams
from baja_control.drivers.daq_reader import DaqReader
from baja_control.drivers.params import DamperDriverParams
from baja_control.errors import ConfigError
from baja_control.params.paths import resolve_config
from baja_sim.hardware.sim_board import SimBoard

DT = 0.001  # [s]
RETRY_S = 0.1  # the retry period of these tests [s]
FAIL_SAFE_A = 0.3
COMMAND = np.array([1.2, 0.4, 2.0, 0.0])


class FakeInterface:
    """A SocketCAN interface as the kernel shows it to a raw socket: ``up``; ``down`` (every
    open socket gets ENETDOWN once, sends fail with ENETDOWN, a new socket opens but hears
    nothing); ``gone`` (open sockets get ENODEV once, sends ENXIO, opening fails)."""

    def __init__(self, buses) -> None:
        self.buses = buses
        self.state = "up"
        self.sockets: list[FakeBus] = []
        self.opens = 0

    def set(self, state: str) -> None:
        self.state = state
        code = {"down": errno.ENETDOWN, "gone": errno.ENODEV}.get(state)
        for sock in self.sockets:
            if code is not None and not sock.closed:
                sock.pending = code

    def open(self) -> FakeBus:
        if self.state == "gone":
            raise ConfigError("parameters 'bus.channel' = 'can0': cannot open the CAN bus: [Errno 19] No such device")
        self.opens += 1
        sock = FakeBus(self.buses.new(), self)
        self.sockets.append(sock)
        return sock


class FakeBus:
    def __init__(self, inner, iface: FakeInterface) -> None:
        self.inner, self.iface = inner, iface
        self.pending: int | None = None
        self.closed = False

    def recv(self, timeout=None):
        assert not self.closed, "a closed bus was read"
        if self.pending is not None:
            code, self.pending = self.pending, None
            raise can.CanOperationError(f"Failed to receive: {errno.errorcode[code]}", code)
        msg = self.inner.recv(timeout=0.0)
        return None if self.iface.state != "up" else msg

    def send(self, msg, timeout=None):
        assert not self.closed, "a closed bus was written"
        if self.iface.state == "down":
            raise can.CanOperationError("Failed to transmit: Network is down", errno.ENETDOWN)
        if self.iface.state == "gone":
            raise can.CanOperationError("Failed to transmit: No such device or address", errno.ENXIO)
        self.inner.send(msg, timeout=timeout)

    def shutdown(self) -> None:
        self.closed = True
        self.inner.shutdown()


# -- the link alone ----------------------------------------------------------------------------
def test_the_errno_is_found_in_python_cans_errors_and_their_causes():
    assert error_number(can.CanOperationError("Failed to receive", errno.ENETDOWN)) == errno.ENETDOWN
    assert error_number(OSError(errno.ENODEV, "No such device")) == errno.ENODEV
    try:
        try:
            raise OSError(errno.ENXIO, "No such device or address")
        except OSError as inner:
            raise can.CanError("wrapped") from inner
    except can.CanError as outer:
        assert error_number(outer) == errno.ENXIO
    assert error_number(can.CanOperationError("Transmit buffer full")) is None


def test_a_link_that_goes_down_is_reopened_every_retry_period_and_clears_on_frames(buses):
    iface = FakeInterface(buses)
    logs: list[str] = []
    link = BusLink(iface.open, RETRY_S, lambda level, text: logs.append(text))
    assert link.service(0.0) and link.error == "" and link.counters.reopen_attempts == 0
    iface.set("down")
    assert link.recv(0.0, 1.0) is None
    assert link.bus is None and "interface down" in link.error and link.counters.bus_down_events == 1
    assert not link.service(1.0 + RETRY_S / 2)  # not before the retry period
    assert link.counters.reopen_attempts == 0
    assert link.service(1.0 + RETRY_S)  # a down interface opens (it hears nothing yet)
    assert link.counters.reopen_attempts == 1 and link.counters.reopens == 1
    assert "reopened, waiting for frames" in link.error  # no frame yet: the fault is not over
    link.frame_ok(1.2)
    assert link.error == ""
    assert any("closed, reopening every 0.1 s" in t for t in logs) and any("frames flow again" in t for t in logs)


def test_a_lost_device_is_retried_until_it_is_back(buses):
    iface = FakeInterface(buses)
    link = BusLink(iface.open, RETRY_S)
    link.service(0.0)
    iface.set("gone")
    assert not link.send(can.Message(arbitration_id=1, data=b""), 0.0, 1.0)
    assert link.bus is None and "device lost" in link.error and link.counters.device_lost_events == 1
    for k in range(1, 4):  # absent: each attempt fails, one per period
        assert not link.service(1.0 + k * RETRY_S + 1e-9)
    assert link.counters.reopen_attempts == 3 and link.counters.reopens == 0
    assert "reopen failed" in link.error and "No such device" in link.error
    iface.set("up")
    assert link.service(1.0 + 4 * RETRY_S + 1e-9) and link.counters.reopens == 1


def test_other_errors_are_the_callers_and_leave_the_bus_open(buses):
    class Full(FakeBus):
        def send(self, msg, timeout=None):
            raise can.CanOperationError("Failed to transmit: No buffer space available", errno.ENOBUFS)

    link = BusLink(lambda: Full(buses.new(), FakeInterface(buses)), RETRY_S)
    link.service(0.0)
    with pytest.raises(can.CanOperationError):
        link.send(can.Message(arbitration_id=1, data=b""), 0.0, 0.1)
    assert link.bus is not None and link.error == "" and link.counters.bus_down_events == 0


def test_a_bus_off_is_counted_once_cleared_by_the_restart_and_reopened_if_it_lasts(buses):
    iface = FakeInterface(buses)
    link = BusLink(iface.open, RETRY_S)
    link.service(0.0)
    link.bus_off(1.0)
    link.bus_off(1.01)  # the same bus-off reported again
    assert link.counters.bus_off_events == 1 and "bus-off" in link.error
    link.restarted(1.02)
    assert link.error == ""
    link.bus_off(2.0)
    assert link.counters.bus_off_events == 2
    assert not link.service(2.0 + RETRY_S / 2) and link.bus is not None
    first = link.bus
    assert link.service(2.0 + RETRY_S)  # no restart within the period: closed and reopened
    assert first.closed and link.bus is not first and link.counters.reopens == 1


# -- the damper driver's core ------------------------------------------------------------------
class DriverRig:
    """Driver (its bus made by the fake interface) + simulated board + a sniffer."""

    def __init__(self, dbc, rating, buses) -> None:
        self.dbc = dbc
        self.params = DamperDriverParams(fail_safe_current_a=FAIL_SAFE_A)
        self.iface = FakeInterface(buses)
        self.sniffer = buses.new()
        self.board = SimBoard(dbc, rating, buses.new(), start_s=0.0)
        self.driver = DamperCanDriver(self.params, rating, dbc, None, opener=self.iface.open, retry_period_s=RETRY_S)
        self.t = 0.0
        self.frames: list[tuple[float, object]] = []
        self._next = 0.0
        self.board_on = True  # False: the board is off the bus (a bus-off: it hears nothing)

    def run(self, until_s: float) -> None:
        while self.t < until_s - 1e-12:
            self.t = round(self.t + DT, 9)
            if self.iface.state == "up" and self.board_on:  # behind a link down or gone: nothing
                self.board.step(self.t)
            else:
                while self.board.bus.recv(timeout=0.0) is not None:
                    pass
            if self.t >= self._next - 1e-12:
                self.driver.request(COMMAND, self.t)
                self._next = self.t + 0.01
            self.driver.tick(self.t)
            while (msg := self.sniffer.recv(timeout=0.0)) is not None:
                if msg.arbitration_id == self.dbc.command_id:
                    self.frames.append((self.t, self.dbc.decode_command(msg.data)))

    def entered(self, state: DriverState, after_s: float) -> float:
        times = [tr.time_s for tr in self.driver.transitions if tr.new == state and tr.time_s > after_s]
        assert times, f"never entered {state.name} after {after_s}: {list(self.driver.transitions)}"
        return times[0]


@pytest.mark.parametrize(
    ("fault", "counter", "words"),
    [("down", "bus_down_events", "interface down"), ("gone", "device_lost_events", "device lost")],
)
def test_the_driver_commands_the_failsafe_reopens_and_recovers(dbc, rating, buses, fault, counter, words):
    r = DriverRig(dbc, rating, buses)
    r.run(0.3)
    assert r.driver.state == DriverState.OK, r.driver.reason
    t_fault = r.t
    r.iface.set(fault)
    r.run(t_fault + 0.5)
    t_enter = r.entered(DriverState.BUS_OFF, t_fault)
    assert t_enter - t_fault <= r.params.heartbeat_period_s + DT  # the next poll or command sees it
    assert r.driver.state == DriverState.BUS_OFF and words in r.driver.reason, r.driver.reason
    assert np.array_equal(r.driver.commanded_a, np.full(4, FAIL_SAFE_A))
    c = r.driver.link.counters
    assert getattr(c, counter) >= 1
    # 0.5 s down: an attempt per retry period, not more
    assert 0.5 / RETRY_S - 2 <= c.reopen_attempts <= 0.5 / RETRY_S + 1, c
    t_back = r.t
    r.iface.set("up")
    r.run(t_back + 0.6)
    t_ok = [tr.time_s for tr in r.driver.transitions if tr.new == DriverState.OK and tr.time_s > t_back]
    assert t_ok, list(r.driver.transitions)[-5:]
    # back within a retry period, the board's frames, and the recovery hold
    assert t_ok[0] - t_back <= RETRY_S + r.params.board_timeout_s + r.params.recovery_hold_s + 0.02
    assert r.driver.state == DriverState.OK and c.reopens >= 1 and r.driver.link.error == ""
    assert np.allclose(r.frames[-1][1].current_a, COMMAND, atol=0.0005)
    assert sum(not s.closed for s in r.iface.sockets) == 1  # every lost socket was closed


def test_the_driver_reopens_after_a_bus_off_without_restart(dbc, rating, buses):
    r = DriverRig(dbc, rating, buses)
    r.run(0.3)
    controller = buses.new()  # stands for the CAN controller's error reports
    t0 = r.t
    controller.send(can.Message(arbitration_id=CAN_ERR_BUSOFF, is_error_frame=True, data=bytes(8)))
    r.board_on = False  # off the bus: no frame from the board either
    frames_before = r.iface.opens
    r.run(t0 + 0.05)
    assert r.driver.state == DriverState.BUS_OFF and r.driver.link.counters.bus_off_events == 1
    r.run(t0 + RETRY_S + 0.01)
    assert r.iface.opens == frames_before + 1  # closed and opened again after one retry period
    r.board_on = True  # the controller back on the bus
    r.run(r.t + 0.3)
    assert r.driver.state == DriverState.OK and r.driver.link.counters.reopens == 1


def test_a_restart_report_ends_the_bus_off(dbc, rating, buses):
    r = DriverRig(dbc, rating, buses)
    r.run(0.3)
    controller = buses.new()
    controller.send(can.Message(arbitration_id=CAN_ERR_BUSOFF, is_error_frame=True, data=bytes(8)))
    controller.send(can.Message(arbitration_id=CAN_ERR_RESTARTED, is_error_frame=True, data=bytes(8)))
    r.run(r.t + 0.3)
    assert r.driver.state == DriverState.OK and r.iface.opens == 1  # the same socket


# -- the sensor bridge's reader ----------------------------------------------------------------
class Clock:
    def __init__(self) -> None:
        self.ns = 1_000_000_000

    def __call__(self) -> int:
        return self.ns


@pytest.fixture(scope="module")
def daq_dbc() -> DaqDbc:
    return DaqDbc(resolve_config("can/daq_logger.dbc"))


def _values(dbc: DaqDbc) -> dict[str, object]:
    g = 9.80665
    return {
        "damper_pot_m": [0.01, 0.0, 0.0, 0.0],
        "rack_pot_m": 0.0,
        "body_accel_mps2": [0.0, 0.0, g] * 3,
        "wheel_accel_mps2": [g] * 4,
        "gyro_radps": [0.0, 0.0, 0.0],
        "imu_euler_rad": [0.0, 0.0, 0.0],
        "imu_rate_radps": [0.0] * 3,
        "imu_accel_mps2": [0.0, 0.0, g],
        "vbox_speed_mps": 5.0,
        "cvt_secondary_speed_radps": float("nan"),
    }


def test_the_bridge_reports_the_fault_reopens_and_clears_once_frames_flow(daq_dbc, buses):
    """One ENETDOWN must not hold the bridge at ERROR while frames come again."""
    iface = FakeInterface(buses)
    rx, steady = Clock(), Clock()  # the ROS clock and the steady clock, stepped by hand
    link = BusLink(iface.open, RETRY_S)
    dec = DaqDecoder(DaqBridgeParams(), daq_dbc)
    reader = DaqReader(dec, link, rx, steady)
    logger = buses.new()
    period_ns = round(daq_dbc.period_s * 1e9)
    samples = []

    def cycle(k: int) -> None:
        """One logger cycle on the bus, then the reader steps until it has taken it."""
        for fid, data in daq_dbc.encode_cycle(_values(daq_dbc), 1_000_000 + k * 10_000, k % 16):
            logger.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
        for _ in range(40):
            sample, _pause = reader.step()
            if sample is not None:
                samples.append(sample)
        rx.ns += period_ns
        steady.ns += period_ns

    reader.step()  # opens the bus
    for k in range(5):
        cycle(k)
    assert len(samples) == 5 and reader.error == ""
    iface.set("down")
    reader.step()
    assert "interface down" in reader.error and link.counters.bus_down_events == 1
    for k in range(5, 15):  # 100 ms down: the watchdog sees stale data on the steady clock
        cycle(k)
    assert dec.stale and dec.counters.stale_events == 1
    iface.set("up")
    for k in range(15, 40):
        cycle(k)
    assert link.counters.reopens == 1 and reader.error == "" and not dec.stale
    assert len(samples) >= 5 + 20  # the cycles after the reopen are published


def test_the_bridges_watchdog_runs_on_the_steady_clock_through_a_clock_step(daq_dbc, buses):
    """The ROS clock stepped back by an hour: stale data are still seen after stale_timeout_s."""
    iface = FakeInterface(buses)
    rx, steady = Clock(), Clock()
    rx.ns = 7200 * 1_000_000_000
    dec = DaqDecoder(DaqBridgeParams(), daq_dbc)
    reader = DaqReader(dec, BusLink(iface.open, RETRY_S), rx, steady)
    logger = buses.new()
    reader.step()
    for fid, data in daq_dbc.encode_cycle(_values(daq_dbc), 1_000_000, 0):
        logger.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
    got = [reader.step()[0] for _ in range(20)]
    assert any(s is not None for s in got)
    rx.ns -= 3600 * 1_000_000_000  # the system clock stepped back
    stale_ns = int(DaqBridgeParams().stale_timeout_s * 1e9)
    steady.ns += stale_ns // 2
    reader.step()
    assert not dec.stale
    steady.ns += stale_ns
    reader.step()
    assert dec.stale and dec.counters.stale_events == 1


class QueuedBus:
    """A socket's receive queue: frames the kernel took at their own timestamps, read later."""

    def __init__(self) -> None:
        self.queue: list[can.Message] = []

    def recv(self, timeout=None):
        return self.queue.pop(0) if self.queue else None

    def shutdown(self) -> None:
        pass


def _queued_reader(daq_dbc):
    from baja_control.nodes.daq_bridge import reception_ns

    rx = Clock()
    rx.ns = 1_700_000_000 * 1_000_000_000  # the system clock (the frames' timestamps are on it)
    steady = Clock()
    bus = QueuedBus()
    link = BusLink(None, RETRY_S)
    link.set(bus)
    dec = DaqDecoder(DaqBridgeParams(), daq_dbc)
    return DaqReader(dec, link, rx, steady, reception_ns=reception_ns), bus, rx, steady


@pytest.mark.parametrize("pause_ms", [25.0, 60.0, 300.0])
def test_a_pause_of_the_reader_within_a_cycle_neither_splits_it_nor_shifts_its_stamp(daq_dbc, pause_ms):
    """The frames of a cycle reached the socket in time (their kernel timestamps 50 us apart);
    the reader took the first, then its thread paused beyond the cycle timeout (20 ms) and the
    stale timeout. It must still assemble the cycle from the queued frames, as one sample whose
    stamp maps the logger's time with the offset measured before the pause."""
    reader, bus, rx, steady = _queued_reader(daq_dbc)
    period_ns = round(daq_dbc.period_s * 1e9)
    tick_s = daq_dbc.timestamp_tick_s
    samples = []

    def queue_cycle(k: int) -> None:
        frames = daq_dbc.encode_cycle(_values(daq_dbc), 1_000_000 + round(k * daq_dbc.period_s / tick_s), k % 16)
        for j, (fid, data) in enumerate(frames):
            t = (rx.ns + j * 50_000) * 1e-9  # the kernel's reception time of frame j
            bus.queue.append(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=t))

    def read_all() -> None:
        while bus.queue:
            sample, _pause = reader.step()
            if sample is not None:
                samples.append(sample)

    for k in range(3):  # the offset measured on three cycles read at once
        queue_cycle(k)
        rx.ns += 700_000
        steady.ns += 700_000
        read_all()
        rx.ns += period_ns - 700_000
        steady.ns += period_ns - 700_000
    offset = reader.decoder.mapper.offset_ns
    queue_cycle(3)
    rx.ns += 700_000
    steady.ns += 700_000
    sample, _pause = reader.step()  # the first frame of cycle 3 taken ...
    assert sample is None
    pause_ns = int(pause_ms * 1e6)
    rx.ns += pause_ns  # ... then the reader's thread paused (the frames wait in the socket)
    steady.ns += pause_ns
    read_all()
    c = reader.decoder.counters
    assert len(samples) == 4 and c.incomplete_cycles == 0, reader.decoder.problems
    # the pause did not move the clock mapping; within the float timestamps' resolution at
    # 1.7e9 s (2**-22 s = 0.24 us)
    resolution_ns = 1e9 * 2.0**-22
    assert abs(reader.decoder.mapper.offset_ns - offset) <= resolution_ns
    # (the mapping is onto the steady clock; the stamp is on the system clock: plus their offset)
    system_off = rx.ns - steady.ns
    assert abs(samples[3].stamp_ns - samples[3].logger_time_ns - offset - system_off) <= resolution_ns
    # the logger's spacing, not the pause
    assert abs(samples[3].stamp_ns - samples[2].stamp_ns - period_ns) <= resolution_ns


def test_a_step_of_the_system_clock_moves_the_stamps_with_it_and_keeps_the_logger_mapping(daq_dbc):
    """The computer's system clock steps (+2 s, back -2 s, +60 ms: just over max_stamp_lag_s,
    beyond the controller's 35 ms stale timeout, +45 ms: below max_stamp_lag_s) while the
    logger's clock runs on, one step between two frames of a cycle. Every sample must look as
    fresh as it is on the stepped clock (age at publication 0 .. the reading delay, never
    ahead), no cycle split, the logger mapping kept (no resync: the logger did not step), each
    step counted once with its size. Frames that really come late still look late: a 60 ms
    delay is not hidden."""
    reader, bus, rx, steady = _queued_reader(daq_dbc)
    period_ns = round(daq_dbc.period_s * 1e9)
    tick_s = daq_dbc.timestamp_tick_s
    read_delay_ns = 700_000  # each cycle is read 0.7 ms after its frames reached the socket
    ages: list[tuple[int, int]] = []  # (cycle, now - stamp [ns]) at publication

    def advance(ns: int) -> None:
        rx.ns += ns
        steady.ns += ns

    def queue_cycle(k: int, late_ns: int = 0) -> None:
        frames = daq_dbc.encode_cycle(_values(daq_dbc), 1_000_000 + round(k * daq_dbc.period_s / tick_s), k % 16)
        for j, (fid, data) in enumerate(frames):
            t = (rx.ns + late_ns + j * 50_000) * 1e-9  # the kernel's reception time (system clock)
            bus.queue.append(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=t))

    def read(k: int, frames: int | None = None) -> None:
        n = 0
        while bus.queue and (frames is None or n < frames):
            sample, _pause = reader.step()
            n += 1
            if sample is not None:
                ages.append((k, rx.ns - sample.stamp_ns))

    # +45 ms: between the controller's stale timeout and max_stamp_lag_s, a step no resync
    # would catch (on the system clock the stamps stayed late until the drift term caught up)
    steps_ns = {20: 2_000_000_000, 40: -2_000_000_000, 60: 60_000_000, 70: 45_000_000}
    for k in range(80):
        queue_cycle(k)
        advance(read_delay_ns)
        if k in steps_ns:  # the step lands between the cycle's first and second frame being read
            read(k, frames=1)
            rx.ns += steps_ns[k]
        read(k)
        advance(period_ns - read_delay_ns)
    c = reader.decoder.counters
    assert len(ages) == 80 and c.incomplete_cycles == 0 and c.lost_cycles == 0, list(reader.decoder.problems)
    assert reader.decoder.mapper.resets == 0
    assert [s.step_ns for s in reader.clock_steps] == list(steps_ns.values())
    assert reader.clock.steps == len(steps_ns)
    # fresh on the stepped clock: never ahead, never older than the reading delay plus the
    # cycle's 13 frames (50 us apart) and the float timestamps' resolution
    worst = read_delay_ns + 13 * 50_000 + 1_000
    assert all(0 <= age <= worst for _k, age in ages), [a for a in ages if not 0 <= a[1] <= worst]
    # a real delay still shows: three cycles reaching the socket 60 ms late
    late_ns = 60_000_000
    late_ages = []
    for k in range(80, 83):
        queue_cycle(k, late_ns=late_ns)
        advance(late_ns + read_delay_ns)
        before = len(ages)
        read(k)
        late_ages += [a for _k, a in ages[before:]]
        advance(period_ns - read_delay_ns - late_ns)
    assert len(late_ages) == 3 and all(a >= late_ns for a in late_ages)
