"""A simulated 4-channel coil current-driver board on a python-can bus (same DBC as the car).

It stands in for the damper-driver board in tests and in graph runs: it takes command
frames (checksum, counter and range checked as the real board must), regulates each coil's
current with a first-order response (time constant = the rating's 15 ms response time,
seed Ch. 3.1: "< 15 ms" read as the time constant), limited by the supply (I <= V / R with
the coil's resistance rising from 5 ohm cold to 7 ohm at 71 degC as it heats), falls back
to its own safe current when no valid command arrives for its timeout (40 ms, the DBC's
BoardCommandTimeout), and
sends both status frames every status period (10 ms, the DBC's cycle time).

Coil model per channel (pure, :func:`coil_step`; state x = (i [A], m [A^2])):

    di/dt = (i_target - i) / tau,           i_target = min(I_cmd, V / R(m)), 0 if open or short
    dm/dt = (i^2 - m) / tau_thermal,        the thermal model of baja_control's coil budget:
    T(m)  = T_amb + (T_hot - T_amb) m / I_cont^2,   R(m) = R_cold + (R_hot - R_cold) m / I_cont^2

(the coil reaches 71 degC and 7 ohm at the 1 A continuous rating; beyond it R and T go on
rising on the same line). The current is integrated exactly over each interval with the
target held; the thermal state with the current at the interval's start.

These are the relations of the controller's coil estimate
(:func:`baja_control.damper_controller.kernel.coil_state`), written again on purpose: the
board is the physical coil, the controller's is an estimate. They agree wherever the
estimate can be (m <= I_cont^2: the controller's I^2t budget never lets its state past it;
``test/unit/drivers/test_sim_board_coil.py`` holds them equal there on random states), and
part where the physical coil can go and the estimate cannot: a board commanded above the
rating without a budget, or a coil heated by fault injection past 71 degC (the 80 degC
over-temperature flag), keeps rising in R and T, while the estimate caps R at the hot
resistance. The board also works on the four channels at once in numpy, at any interval.

Fault injection (what the car side must survive): an open coil or a short per channel,
a coil temperature, the supply voltage, a silent board, status frames with a wrong
checksum, a frozen status counter. No model reads a clock: :meth:`SimBoard.step` takes the
time; :class:`BoardThread` drives it from ``time.monotonic`` for a live process.

A frame acts from when it was on the bus, not from when the board's thread got to it: a real
board's controller takes a frame as it arrives, while this board's thread waits for its share
of the process (the GIL, a loaded machine). :class:`BoardThread` dates each received frame by
the bus's own timestamp (python-can's: the sender's ``time.time()`` on the in-process bus,
the server's on socketcand), as its age on the bus clock taken off the board's time, within
:data:`MAX_BUS_AGE_S` (an older or future timestamp is not believed: the frame is dated when
it was taken), and never before the board's last event.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from baja_control.drivers.checksum import counter_step, next_counter
from baja_control.drivers.damper_frames import MODE_CURRENT, MODE_SAFE, DamperDbc
from baja_control.errors import CanFrameError
from baja_control.params import Params, param
from baja_control.vehicle import MrDamperLimits


@dataclass(frozen=True)
class SimBoardParams(Params):
    """The simulated board's own behaviour (what a real board's firmware would fix)."""

    command_timeout_s: float = param(
        0.0,
        unit="s",
        lo=0.0,
        hi=10.0,
        source="0 = the DBC's BoardCommandTimeout of the command message (40 ms), the board's heartbeat "
        "timeout; tests set a longer one to ride out a loaded machine's pauses",
    )
    safe_current_a: float = param(
        0.0, unit="A", lo=0.0, hi=2.0, source="config/can/damper_driver.dbc: the board's own safe current, 0 A (MR off)"
    )
    status_period_s: float = param(
        0.0,
        unit="s",
        lo=0.0,
        hi=1.0,
        source="0 = the DBC's cycle time of the status frames (10 ms); tests set a "
        "shorter period to sample the step response",
    )
    undervoltage_v: float = param(
        9.0, unit="V", lo=0.0, hi=60.0, source="config/can/damper_driver.dbc: undervoltage below 9.0 V (75 % of 12 V)"
    )
    over_temperature_c: float = param(
        80.0,
        unit="degC",
        lo=0.0,
        hi=300.0,
        source="config/can/damper_driver.dbc: 9 K above the 71 degC maximum operating temperature (seed Ch. 3.1)",
    )
    flag_hold_s: float = param(
        0.1, unit="s", lo=0.0, hi=10.0, source="config/can/damper_driver.dbc: a rejected command is flagged for 100 ms"
    )


def coil_resistance_ohm(mean_square_a2: np.ndarray, rating: MrDamperLimits) -> np.ndarray:
    """R(m) [ohm]: 5 ohm cold, 7 ohm at the continuous rating's heat, linear beyond (the
    physical coil: the controller's estimate caps R at 7 ohm, see the module docstring)."""
    heat = np.asarray(mean_square_a2, dtype=float) / rating.continuous_current_a**2
    return rating.coil_resistance_cold_ohm + (rating.coil_resistance_hot_ohm - rating.coil_resistance_cold_ohm) * heat


def coil_temperature_c(mean_square_a2: np.ndarray, rating: MrDamperLimits) -> np.ndarray:
    """T(m) [degC]: ambient cold, the maximum operating temperature at the continuous rating's heat."""
    heat = np.asarray(mean_square_a2, dtype=float) / rating.continuous_current_a**2
    return rating.ambient_temperature_c + (rating.hot_temperature_c - rating.ambient_temperature_c) * heat


def mean_square_for_temperature(temperature_c: float, rating: MrDamperLimits) -> float:
    """The thermal state m [A^2] at which the coil has ``temperature_c`` (inverse of T(m))."""
    heat = (temperature_c - rating.ambient_temperature_c) / (rating.hot_temperature_c - rating.ambient_temperature_c)
    return max(heat, 0.0) * rating.continuous_current_a**2


def coil_step(
    current_a: np.ndarray, mean_square_a2: np.ndarray, target_a: np.ndarray, dt_s: float, rating: MrDamperLimits
) -> tuple[np.ndarray, np.ndarray]:
    """The coil state after ``dt_s`` with ``target_a`` held: f(t, x, u, params) integrated
    (exactly for the current, first order in the thermal state)."""
    decay = math.exp(-dt_s / rating.response_time_s) if rating.response_time_s > 0.0 else 0.0
    i = target_a + (current_a - target_a) * decay
    alpha = 1.0 - math.exp(-dt_s / rating.thermal_time_constant_s)
    m = mean_square_a2 + alpha * (current_a * current_a - mean_square_a2)
    return i, m


#: The oldest a frame's bus timestamp may be and still date its arrival [s]: longer than any
#: pause of a live board's thread that still leaves the board within its command timeout.
MAX_BUS_AGE_S = 0.1


def frame_age_s(bus_timestamp_s: float, bus_now_s: float) -> float:
    """How long ago [s] a frame stamped ``bus_timestamp_s`` was on the bus, on the bus's clock
    read ``bus_now_s``; 0 when the stamp is missing, in the future or older than MAX_BUS_AGE_S."""
    age = bus_now_s - bus_timestamp_s
    return age if bus_timestamp_s > 0.0 and 0.0 <= age <= MAX_BUS_AGE_S else 0.0


def in_process_board_params(dbc: DamperDbc, driver_command_timeout_s: float) -> SimBoardParams:
    """The board of a rig that runs it in the driver's own process (python-can's in-process
    ``virtual`` bus: ``damper_driver_sim``, the HIL rig), at normal priority on the desk, where
    a process pauses now and then for 40-100 ms: its timeout is the DBC's, or the driver's own
    command timeout when that is longer, so a run that lengthens the driver's timeouts to ride
    out such pauses lengthens the board's with them (with the car's driver values it is the
    DBC's)."""
    return SimBoardParams(command_timeout_s=max(dbc.command_timeout_s, float(driver_command_timeout_s)))


def start_in_process_board(
    dbc: DamperDbc, rating: Any, channel: str, driver_command_timeout_s: float
) -> tuple[Any, SimBoard, BoardThread]:
    """The board of an in-process rig (see :func:`in_process_board_params`) on python-can's
    ``virtual`` bus ``channel``, started in its thread: (its bus, the board, the thread). The
    caller closes the thread, then shuts the bus down."""
    import can

    bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    board = SimBoard(dbc, rating, bus, in_process_board_params(dbc, driver_command_timeout_s), start_s=time.monotonic())
    return bus, board, BoardThread(board).start()


class SimBoard:
    """The board on ``bus`` (a python-can bus). Call :meth:`step` with a monotonic time."""

    def __init__(
        self,
        dbc: DamperDbc,
        rating: MrDamperLimits,
        bus: Any,
        params: SimBoardParams | None = None,
        start_s: float = 0.0,
    ) -> None:
        self.dbc = dbc
        self.rating = rating
        self.bus = bus
        self.params = params or SimBoardParams()
        self.status_period_s = self.params.status_period_s or dbc.status_period_s
        #: No valid command for this long and the board falls back to its safe current [s].
        self.command_timeout_s = self.params.command_timeout_s or dbc.command_timeout_s
        self.supply_voltage_v = float(rating.supply_voltage_v)
        self.current_a = np.zeros(4)
        self.mean_square_a2 = np.zeros(4)
        self.open_coil = np.zeros(4, dtype=bool)
        self.short_circuit = np.zeros(4, dtype=bool)
        self.silent = False
        self.corrupt_checksum = False
        self.freeze_counter = False
        self.mode = MODE_SAFE  # power-on: the board's safe current
        self.command_a = np.zeros(4)
        self.timed_out = True  # no valid command since power-on
        self._t = start_s
        self._t_valid = -math.inf
        self._cmd_counter: int | None = None
        self._t_checksum_error = -math.inf
        self._t_counter_error = -math.inf
        self._next_status = start_s
        self._counters = [15, 15]
        #: Counts since start [1]: commands accepted, rejected by kind, unknown frames, status frames sent.
        self.stats = {"accepted": 0, "checksum": 0, "range": 0, "length": 0, "counter": 0, "unknown": 0, "sent": 0}

    # -- fault injection ---------------------------------------------------------------
    def set_coil_temperature(self, channel: int, temperature_c: float) -> None:
        self.mean_square_a2[channel] = mean_square_for_temperature(temperature_c, self.rating)

    @property
    def resistance_ohm(self) -> np.ndarray:
        return coil_resistance_ohm(self.mean_square_a2, self.rating)

    @property
    def temperature_c(self) -> np.ndarray:
        return coil_temperature_c(self.mean_square_a2, self.rating)

    # -- model -------------------------------------------------------------------------
    def target_a(self) -> np.ndarray:
        """The current each channel regulates to now [A]."""
        wanted = self.command_a if self.mode == MODE_CURRENT else np.full(4, self.params.safe_current_a)
        wanted = np.minimum(wanted, self.rating.max_current_a)
        supply = max(self.supply_voltage_v, 0.0) / self.resistance_ohm
        target = np.minimum(wanted, supply)
        return np.where(self.open_coil | self.short_circuit, 0.0, target)

    def _advance(self, now_s: float) -> None:
        t_to = self._t_valid + self.command_timeout_s
        if not self.timed_out and self._t < t_to <= now_s:
            self._integrate(t_to)
            self.timed_out = True
            self.mode = MODE_SAFE
        self._integrate(now_s)

    def _integrate(self, now_s: float) -> None:
        dt = now_s - self._t
        if dt > 0.0:
            self.current_a, self.mean_square_a2 = coil_step(
                self.current_a, self.mean_square_a2, self.target_a(), dt, self.rating
            )
            self._t = now_s

    # -- bus ---------------------------------------------------------------------------
    def receive(self, msg: Any, now_s: float) -> None:
        """One frame from the bus at ``now_s`` (not before the board's last event)."""
        now_s = max(now_s, self._t)
        self._advance(now_s)
        if msg.is_error_frame or msg.is_extended_id or msg.arbitration_id != self.dbc.command_id:
            self.stats["unknown"] += 1
            return
        try:
            cmd = self.dbc.decode_command(msg.data)
        except CanFrameError as exc:
            self.stats[exc.kind] += 1
            self._t_checksum_error = now_s
            return
        fresh_link = now_s - self._t_valid > self.command_timeout_s
        if self._cmd_counter is not None and not fresh_link and counter_step(self._cmd_counter, cmd.counter) == 0:
            self.stats["counter"] += 1
            self._t_counter_error = now_s
            return
        self.stats["accepted"] += 1
        self._cmd_counter = cmd.counter
        self._t_valid = now_s
        self.timed_out = False
        self.mode = cmd.mode
        self.command_a = np.asarray(cmd.current_a, dtype=float)

    def step(self, now_s: float, arrival_s: Callable[[Any], float] | None = None) -> None:
        """Take every waiting frame (at ``arrival_s(frame)``, else at ``now_s``), advance the
        coils to ``now_s``, send the status frames due."""
        for _ in range(256):
            msg = self.bus.recv(timeout=0.0)
            if msg is None:
                break
            self.receive(msg, now_s if arrival_s is None else min(arrival_s(msg), now_s))
        self._advance(now_s)
        if now_s >= self._next_status:
            self._send_status(now_s)
            self._next_status += self.status_period_s
            if self._next_status <= now_s:  # fell behind (a paused process): no burst of old frames
                self._next_status = now_s + self.status_period_s

    @property
    def next_status_s(self) -> float:
        return self._next_status

    def _send_status(self, now_s: float) -> None:
        import can

        if self.silent:
            return
        p = self.params
        if not self.freeze_counter:
            self._counters = [next_counter(c) for c in self._counters]
        r = np.where(self.open_coil, math.inf, np.where(self.short_circuit, 0.0, self.resistance_ohm))
        frames = (
            (
                self.dbc.current_status_id,
                self.dbc.encode_current_status(
                    self._counters[0],
                    MODE_SAFE if self.timed_out else self.mode,
                    self.current_a,
                    undervoltage=self.supply_voltage_v < p.undervoltage_v,
                    command_timeout=self.timed_out,
                    command_checksum_error=now_s - self._t_checksum_error <= p.flag_hold_s,
                    command_counter_error=now_s - self._t_counter_error <= p.flag_hold_s,
                ),
            ),
            (
                self.dbc.coil_status_id,
                self.dbc.encode_coil_status(
                    self._counters[1],
                    self.supply_voltage_v,
                    r,
                    open_coil=self.open_coil,
                    short_circuit=self.short_circuit,
                    over_temperature=self.temperature_c > p.over_temperature_c,
                ),
            ),
        )
        for frame_id, data in frames:
            if self.corrupt_checksum:
                data = bytes([data[0] ^ 0xFF]) + data[1:]
            self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))
            self.stats["sent"] += 1


class BoardThread:
    """Runs a :class:`SimBoard` in a thread on ``clock`` (monotonic seconds): it wakes when a
    frame arrives or a status frame is due, so a live process pays ~200 wake-ups per second."""

    def __init__(
        self,
        board: SimBoard,
        clock: Callable[[], float] = time.monotonic,
        bus_clock: Callable[[], float] | None = time.time,
    ) -> None:
        self.board = board
        self._clock = clock
        #: the clock the bus stamps its frames on (None: frames are dated when taken)
        self._bus_clock = bus_clock
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="sim_board", daemon=True)
        self.error: BaseException | None = None

    @property
    def lock(self) -> threading.Lock:
        """Hold it to change the board's faults from another thread."""
        return self._lock

    def start(self) -> BoardThread:
        self._thread.start()
        return self

    def _run(self) -> None:
        board = self.board
        try:
            while not self._stop.is_set():
                wait = min(max(board.next_status_s - self._clock(), 0.0), 0.05)
                msg = board.bus.recv(timeout=wait)
                with self._lock:
                    now = self._clock()
                    arrival = self._arrival(now)
                    if msg is not None:
                        board.receive(msg, arrival(msg))
                    board.step(now, arrival)
        except BaseException as exc:
            self.error = exc

    def _arrival(self, now_s: float) -> Callable[[Any], float]:
        """When each frame taken at ``now_s`` was on the bus, on the board's clock."""
        if self._bus_clock is None:
            return lambda msg: now_s
        bus_now = self._bus_clock()
        return lambda msg: now_s - frame_age_s(float(getattr(msg, "timestamp", 0.0) or 0.0), bus_now)

    def close(self, timeout_s: float = 1.0) -> None:
        self._stop.set()
        self._thread.join(timeout=timeout_s)
