"""The simulated current-driver board against closed forms: the first-order step response
(time constant 15 ms within 10 %), the supply limit I = V / R, the coil resistance line,
its own command timeout, and its refusal of bad command frames. Everything is read back
from the board's status frames on a virtual bus (what the car would see)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import can
import numpy as np
import pytest

from baja_control.drivers.checksum import next_counter
from baja_control.drivers.damper_frames import MODE_CURRENT, MODE_SAFE, DamperDbc
from baja_control.errors import CanFrameError
from baja_sim.hardware.sim_board import SimBoard, SimBoardParams

DT = 0.0005  # stepping of the tests [s]


class Bench:
    """A board and a tester's bus: send commands, collect decoded status frames with times."""

    def __init__(self, dbc: DamperDbc, rating, buses, **board_params) -> None:
        self.dbc = dbc
        self.tester = buses.new()
        self.board = SimBoard(dbc, rating, buses.new(), SimBoardParams(**board_params), start_s=0.0)
        self.t = 0.0
        self.counter = 15
        self.current: list[tuple[float, object]] = []
        self.coil: list[tuple[float, object]] = []
        self.bad: list[str] = []

    def command(self, currents, mode: int = MODE_CURRENT, counter: int | None = None, corrupt: bool = False) -> None:
        if counter is None:
            self.counter = next_counter(self.counter)
            counter = self.counter
        data = bytearray(self.dbc.encode_command(currents, mode, counter))
        if corrupt:
            data[0] ^= 0x5A
        self.tester.send(can.Message(arbitration_id=self.dbc.command_id, data=bytes(data), is_extended_id=False))

    def run(self, until_s: float, command=None, every_s: float = 0.01) -> None:
        """Step the board to ``until_s``, sending ``command`` every ``every_s`` if given."""
        next_cmd = self.t
        while self.t < until_s - 1e-12:
            if command is not None and self.t >= next_cmd - 1e-12:
                self.command(command)
                next_cmd += every_s
            self.board.step(self.t)
            self._collect()
            self.t = round(self.t + DT, 9)
        self.board.step(self.t)
        self._collect()

    def _collect(self) -> None:
        while (msg := self.tester.recv(timeout=0.0)) is not None:
            try:
                if msg.arbitration_id == self.dbc.current_status_id:
                    self.current.append((self.t, self.dbc.decode_current_status(msg.data)))
                elif msg.arbitration_id == self.dbc.coil_status_id:
                    self.coil.append((self.t, self.dbc.decode_coil_status(msg.data)))
            except CanFrameError as exc:
                self.bad.append(exc.kind)


def _slow_thermal(rating):
    """The rating with a thermal constant so long the coil's resistance stays put in a test."""
    return rating.replace(thermal_time_constant_s=3600.0)


def test_step_response_has_the_ratings_time_constant_within_10_percent(dbc, rating, buses):
    b = Bench(dbc, _slow_thermal(rating), buses, status_period_s=0.0005)
    b.run(0.05, command=[0.0, 0.0, 0.0, 0.0])  # link up, coils at 0 A
    t0 = b.t
    b.command([1.0, 0.5, 1.5, 0.0])
    b.run(t0 + 0.15, command=[1.0, 0.5, 1.5, 0.0])
    t = np.array([s[0] for s in b.current if s[0] >= t0]) - t0
    i = np.array([s[1].current_a for s in b.current if s[0] >= t0])
    for ch, final in ((0, 1.0), (1, 0.5), (2, 1.5)):
        level = (1.0 - math.exp(-1.0)) * final  # 63.2 %
        k = int(np.argmax(i[:, ch] >= level))
        assert k > 0
        tau = t[k - 1] + (level - i[k - 1, ch]) * (t[k] - t[k - 1]) / (i[k, ch] - i[k - 1, ch])
        assert tau == pytest.approx(rating.response_time_s, rel=0.10), (ch, tau)
        assert i[-1, ch] == pytest.approx(final, abs=0.0011)  # settled (1 mA resolution)
        # and the whole curve follows 1 - exp(-t / tau) within the 1 mA quantisation (+ one step)
        ideal = final * (1.0 - np.exp(-t / rating.response_time_s))
        ideal_late = final * (1.0 - np.exp(-np.maximum(t - DT, 0.0) / rating.response_time_s))
        assert np.all(
            (i[:, ch] <= np.maximum(ideal, ideal_late) + 0.0011) & (i[:, ch] >= np.minimum(ideal, ideal_late) - 0.0011)
        )
    assert np.all(i[:, 3] == 0.0)


@pytest.mark.parametrize("temperature_c, supply_v", [(71.0, 12.0), (25.0, 12.0), (25.0, 8.0), (48.0, 10.0)])
def test_current_is_limited_to_supply_over_resistance(dbc, rating, buses, temperature_c, supply_v):
    slow = _slow_thermal(rating)
    b = Bench(dbc, slow, buses)
    b.board.supply_voltage_v = supply_v
    for ch in range(4):
        b.board.set_coil_temperature(ch, temperature_c)
    b.run(0.3, command=[2.0, 2.0, 1.0, 0.0])
    # closed form: R on the 5 -> 7 ohm line for 25 -> 71 degC; I = min(I_cmd, V / R)
    r = 5.0 + 2.0 * (temperature_c - 25.0) / 46.0
    expected = np.minimum([2.0, 2.0, 1.0, 0.0], supply_v / r)
    _, last = b.current[-1]
    assert np.allclose(last.current_a, expected, atol=0.0011), (last.current_a, expected)
    _, coil = b.coil[-1]
    assert np.allclose(coil.resistance_ohm, r, atol=0.026)  # 0.05 ohm resolution
    assert coil.supply_voltage_v == pytest.approx(supply_v, abs=0.051)
    assert last.undervoltage == (supply_v < 9.0)


def test_a_hot_coil_reads_hot_and_flags_over_temperature(dbc, rating, buses):
    b = Bench(dbc, _slow_thermal(rating), buses)
    b.board.set_coil_temperature(1, 85.0)
    b.run(0.05, command=[0.5] * 4)
    _, coil = b.coil[-1]
    assert coil.over_temperature == (False, True, False, False)
    assert coil.resistance_ohm[1] == pytest.approx(5.0 + 2.0 * 60.0 / 46.0, abs=0.026)


def test_coil_heats_on_the_budgets_line(dbc, rating, buses):
    """At a constant 1 A (the continuous rating) the coil approaches 71 degC with the thermal
    time constant: after one tau it is 63 % of the way (closed form of dm/dt = (i^2 - m)/tau)."""
    fast = rating.replace(thermal_time_constant_s=0.5)
    b = Bench(dbc, fast, buses)
    b.run(0.5, command=[1.0, 0.0, 0.0, 0.0])
    # i(t) = 1 - exp(-t/tau_i) lags i^2 behind a step by the integral of (1 - i^2) = 1.5 tau_i, so
    # long after it the heat is 1 - exp(-(t - 1.5 tau_i) / tau_thermal) (to first order in tau_i/tau_th)
    heat = 1.0 - math.exp(-(0.5 - 1.5 * rating.response_time_s) / 0.5)
    expected_r = 5.0 + 2.0 * heat
    assert b.board.resistance_ohm[0] == pytest.approx(expected_r, abs=0.004)
    assert b.board.resistance_ohm[1] == pytest.approx(5.0)


def test_the_boards_command_timeout_is_the_dbcs_attribute(dbc):
    """The board's own timeout comes from one place: the command message's BoardCommandTimeout
    in the DBC, read here from the file's text without cantools."""
    text = Path(dbc.path).read_text()
    found = re.findall(rf'BA_ "BoardCommandTimeout" BO_ {dbc.command_id} (\d+);', text)
    assert len(found) == 1
    assert dbc.command_timeout_s == pytest.approx(int(found[0]) * 1e-3)
    assert SimBoardParams().command_timeout_s == 0.0  # 0 = the DBC's


def test_a_dbc_without_the_boards_timeout_is_refused_with_one_line(dbc, tmp_path):
    from baja_control.drivers.damper_frames import DamperDbc
    from baja_control.errors import FileFormatError

    text = Path(dbc.path).read_text()
    bad = tmp_path / "no_timeout.dbc"
    bad.write_text(re.sub(r'BA_ "BoardCommandTimeout" BO_ \d+ \d+;\n', "", text))
    with pytest.raises(FileFormatError, match=r"no_timeout\.dbc: message DamperCommand attribute BoardCommandTimeout"):
        DamperDbc(bad)


def test_board_times_out_to_its_safe_current_after_its_timeout(dbc, rating, buses):
    b = Bench(dbc, _slow_thermal(rating), buses, status_period_s=0.001)
    b.run(0.2, command=[1.0, 1.0, 1.0, 1.0])
    last_cmd = max(t for t in np.arange(0.0, 0.2, 0.01) if t < 0.2 - 1e-9)
    b.run(0.5)  # no more commands
    timeout = b.board.command_timeout_s
    assert timeout == dbc.command_timeout_s
    before = [s for t, s in b.current if last_cmd + 0.005 <= t < last_cmd + timeout - 0.001]
    after = [(t, s) for t, s in b.current if t >= last_cmd + timeout + 0.001]
    assert before and all(s.output_mode == MODE_CURRENT and not s.command_timeout for s in before)
    assert all(abs(c - 1.0) <= 0.0011 for s in before for c in s.current_a)
    assert after and all(s.output_mode == MODE_SAFE and s.command_timeout for _, s in after)
    # from the timeout instant the current decays to the safe 0 A with the coil's time constant
    t_late, late = after[-1]
    expected = math.exp(-(t_late - last_cmd - timeout) / rating.response_time_s)
    assert max(late.current_a) == pytest.approx(expected, abs=0.0011)
    first_t = min(t for t, s in b.current if s.command_timeout and t > last_cmd)
    assert last_cmd + timeout <= first_t <= last_cmd + timeout + 0.0011 + DT


def test_board_rejects_bad_commands_and_says_so(dbc, rating, buses):
    b = Bench(dbc, _slow_thermal(rating), buses)
    b.run(0.1, command=[0.5] * 4)
    b.command([1.5] * 4, counter=next_counter(b.counter), corrupt=True)  # not accepted: the counter stays
    b.run(0.12)
    assert b.board.stats["checksum"] == 1
    assert np.allclose(b.board.command_a, 0.5)
    _, s = b.current[-1]
    assert s.command_checksum_error and not s.command_counter_error
    b.command([1.5] * 4, counter=b.counter)  # the previous counter again: a frozen sender
    b.run(0.14)
    assert b.board.stats["counter"] == 1 and np.allclose(b.board.command_a, 0.5)
    assert b.current[-1][1].command_counter_error
    b.run(0.4, command=[1.5] * 4)  # good frames again; the flags clear after their 100 ms
    _, s = b.current[-1]
    assert not s.command_checksum_error and not s.command_counter_error
    assert np.allclose(s.current_a, 1.5, atol=0.0011)


def test_faults_injected_into_the_board(dbc, rating, buses):
    b = Bench(dbc, _slow_thermal(rating), buses)
    b.run(0.1, command=[1.0] * 4)
    b.board.open_coil[0] = True
    b.board.short_circuit[3] = True
    b.run(0.3, command=[1.0] * 4)
    _, s = b.current[-1]
    _, c = b.coil[-1]
    assert s.current_a[0] == 0.0 and s.current_a[3] == 0.0 and s.current_a[1] == pytest.approx(1.0, abs=0.0011)
    assert c.open_coil == (True, False, False, False) and c.short_circuit == (False, False, False, True)
    assert c.resistance_valid == (False, True, True, True)
    n = len(b.current)
    b.board.silent = True
    b.run(0.4, command=[1.0] * 4)
    assert len(b.current) == n
    b.board.silent = False
    b.board.corrupt_checksum = True
    b.run(0.45, command=[1.0] * 4)
    assert len(b.current) == n and b.bad and set(b.bad) == {"checksum"}
    b.board.corrupt_checksum = False
    b.board.freeze_counter = True
    b.run(0.5, command=[1.0] * 4)
    frozen = [s.counter for t, s in b.current if t > 0.45]
    assert len(frozen) >= 4 and len(set(frozen)) == 1


def test_an_in_process_board_takes_the_longer_of_the_dbcs_and_the_drivers_timeout(dbc):
    from baja_sim.hardware.sim_board import in_process_board_params

    assert in_process_board_params(dbc, 0.035).command_timeout_s == dbc.command_timeout_s
    assert in_process_board_params(dbc, 0.5).command_timeout_s == 0.5


def test_a_frame_acts_from_when_it_was_on_the_bus_not_when_the_board_took_it(dbc, rating, buses):
    """The board's thread took the command 8 ms after the bus had it: the coil has been
    following it since the bus's time (the closed form from there), as a real board's would."""
    from baja_sim.hardware.sim_board import BoardThread

    bench = Bench(dbc, rating, buses)
    bench.command([1.0, 0.0, 0.0, 0.0])
    thread = BoardThread(bench.board, clock=lambda: 0.010, bus_clock=lambda: 1000.008)
    arrival = thread._arrival(0.010)
    taken = bench.board.bus.recv(timeout=1.0)
    taken.timestamp = 1000.0  # the bus had it 8 ms before the board's thread read it
    assert arrival(taken) == pytest.approx(0.002)
    bench.board.receive(taken, arrival(taken))
    bench.board.step(0.010)
    tau = rating.response_time_s
    assert bench.board.current_a[0] == pytest.approx(1.0 - math.exp(-0.008 / tau), rel=1e-9)


@pytest.mark.parametrize(
    "stamp, now, age",
    [(99.99, 100.0, 0.01), (100.0, 100.0, 0.0), (100.5, 100.0, 0.0), (99.0, 100.0, 0.0), (0.0, 100.0, 0.0)],
)
def test_a_bus_timestamp_dates_a_frame_only_when_it_is_plausible(stamp, now, age):
    from baja_sim.hardware.sim_board import frame_age_s

    # in the future, older than MAX_BUS_AGE_S, or missing: the frame is dated when it was taken
    assert frame_age_s(stamp, now) == pytest.approx(age, abs=1e-12)


def test_a_frame_is_never_dated_before_the_boards_last_event(dbc, rating, buses):
    bench = Bench(dbc, rating, buses)
    bench.board.step(0.020)
    bench.command([1.0, 0.0, 0.0, 0.0])
    bench.board.step(0.030, arrival_s=lambda msg: 0.010)  # before the board's last step at 0.020
    tau = rating.response_time_s
    assert bench.board.current_a[0] == pytest.approx(1.0 - math.exp(-0.010 / tau), rel=1e-9)
