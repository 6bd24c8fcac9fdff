"""The damper driver over CAN: current commands -> command frames, status frames -> board state.

Pure core (no rclpy, no clock reads: every call takes ``now_s``, a monotonic time [s]); the
python-can ``Bus`` is injected (SocketCAN on the car, ``can.Bus(interface="virtual")`` in
tests). Frames are those of :class:`~baja_control.drivers.damper_frames.DamperDbc`.

Commands: :meth:`DamperCanDriver.request` clamps the four currents to [0, I_max] (the
vehicle file's rating; the damper controller already did, this is the last line before the
coils), refuses NaN/Inf with :class:`ModelInputError`, and sends one command frame with the
next rolling counter and the CRC. :meth:`tick` reads every waiting frame, updates the state
and re-sends the command as a heartbeat when none was sent for ``heartbeat_period_s``.

Status: each board frame is checked (length, checksum, counter: a repeated counter is
rejected, a jump counts lost frames) and counted by kind; frames with another id are
counted as unknown, error frames as error frames (a bus-off error frame sets BUS_OFF).

State, the first cause that holds (ranked):

- ``BUS_OFF``: the link has a fault (:class:`~baja_control.drivers.bus_link.BusLink`: a bus-off
  error frame not yet followed by the controller's restart or a frame, the interface down or
  gone, the bus not open), or the last send or receive failed;
- ``BOARD_MISSING``: no frame at all from the board for ``board_timeout_s`` (or none yet);
- ``FEEDBACK_STALE``: frames arrive, but no valid frame of each status message for
  ``feedback_timeout_s`` (bad checksums, a frozen counter);
- ``BOARD_FAULT``: a fault bit in the newest valid status (open coil, short,
  over-temperature, undervoltage, the board's command timeout or rejected commands);
- ``COMMAND_STALE``: no current command for ``command_timeout_s`` (or none yet);
- ``OK``: none of them.

In every state but OK the frames carry ``fail_safe_current_a`` on all four channels (mode
SAFE before the first command: the board's own safe current); the first of them goes out in
the call that finds the fault (a tick, a command, the status update), not at the next
heartbeat or command. The board-side causes clear
only after ``recovery_hold_s`` without any of them (an intermittent fault cannot toggle the
dampers); a fresh command clears COMMAND_STALE at once.

The bus: given open (``bus``), or made by ``opener`` and then reopened by :meth:`tick` after
a bus-off, an interface that went down or a lost device, every ``retry_period_s`` (the
events counted in ``link.counters``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Generic, TypeVar

import numpy as np

from baja_control.drivers.bus_link import CAN_ERR_BUSOFF as CAN_ERR_BUSOFF  # re-exported: the driver's tests
from baja_control.drivers.bus_link import CAN_ERR_RESTARTED as CAN_ERR_RESTARTED
from baja_control.drivers.bus_link import BusLink, first_line
from baja_control.drivers.checksum import counter_step, next_counter
from baja_control.drivers.damper_frames import CORNERS, MODE_CURRENT, MODE_SAFE, CoilStatus, CurrentStatus, DamperDbc
from baja_control.drivers.params import DamperDriverParams
from baja_control.errors import CanFrameError, ConfigError, ModelInputError, brief
from baja_control.vehicle import MrDamperLimits

#: Longest a send may block when the controller's transmit queue is full [s].
SEND_TIMEOUT_S = 0.002
#: Most frames taken from the bus in one poll (a flooded bus cannot hold the caller).
MAX_FRAMES_PER_POLL = 256


class DriverState(IntEnum):
    """Driver states; the values are baja_msgs/DamperFeedback's STATE_*."""

    OK = 0
    BOARD_MISSING = 1
    BUS_OFF = 2
    FEEDBACK_STALE = 3
    BOARD_FAULT = 4
    COMMAND_STALE = 5


#: Causes on the board's side of the link: they clear only after the recovery hold.
BOARD_CAUSES = (DriverState.BUS_OFF, DriverState.BOARD_MISSING, DriverState.FEEDBACK_STALE, DriverState.BOARD_FAULT)


@dataclass
class DriverCounters:
    """Counts since start [1]."""

    bad_checksum_frames: int = 0
    repeated_counter_frames: int = 0
    lost_frames: int = 0
    malformed_frames: int = 0
    unknown_frames: int = 0
    error_frames: int = 0
    frames_sent: int = 0
    send_errors: int = 0
    failsafe_entries: int = 0
    refused_commands: int = 0
    stale_commands: int = 0  # commands that waited longer than command_timeout_s: not sent


@dataclass(frozen=True)
class Transition:
    """One state change: when [s, driver clock], from, to, why."""

    time_s: float
    old: DriverState
    new: DriverState
    reason: str


_Status = TypeVar("_Status", CurrentStatus, CoilStatus)


@dataclass
class _Stream(Generic[_Status]):
    """One status message's reception: newest valid frame, its time, its counter."""

    status: _Status | None = None
    time_s: float = -math.inf
    counter: int | None = None
    #: the interface's reception timestamp of that frame [s, system clock]; 0 when it gave none
    bus_time_s: float = 0.0


def coil_temperature_c(resistance_ohm: np.ndarray | float, rating: MrDamperLimits) -> np.ndarray:
    """Coil temperature [degC] from its resistance on the rating's line (5 -> 7 ohm for
    25 -> 71 degC), extended linearly beyond both ends."""
    r = np.asarray(resistance_ohm, dtype=float)
    span_r = rating.coil_resistance_hot_ohm - rating.coil_resistance_cold_ohm
    span_t = rating.hot_temperature_c - rating.ambient_temperature_c
    if span_r <= 0.0:
        return np.full_like(r, rating.ambient_temperature_c)
    return rating.ambient_temperature_c + (r - rating.coil_resistance_cold_ohm) * (span_t / span_r)


def board_faults(current: CurrentStatus | None, coil: CoilStatus | None) -> list[str]:
    """The fault bits of the newest status frames, in words (empty: none)."""
    out: list[str] = []
    if coil is not None:
        for name, bits in (
            ("open coil", coil.open_coil),
            ("short circuit", coil.short_circuit),
            ("over-temperature", coil.over_temperature),
        ):
            corners = [c for c, b in zip(CORNERS, bits) if b]
            if corners:
                out.append(f"{name} {'+'.join(corners)}")
    if current is not None:
        if current.undervoltage:
            volts = f" ({coil.supply_voltage_v:.1f} V)" if coil is not None else ""
            out.append(f"undervoltage{volts}")
        if current.command_timeout:
            out.append("board command timeout (board at its safe current)")
        if current.command_checksum_error:
            out.append("board rejected command frames (checksum, mode or range)")
        if current.command_counter_error:
            out.append("board rejected command frames (repeated counter)")
    return out


class DamperCanDriver:
    """Commands the 4-channel current-driver board and watches its status (see the module doc)."""

    def __init__(
        self,
        params: DamperDriverParams,
        rating: MrDamperLimits,
        dbc: DamperDbc,
        bus: Any,
        opener: Callable[[], Any] | None = None,
        retry_period_s: float = 1.0,
        log: Callable[[str, str], None] | None = None,
    ) -> None:
        if rating.max_current_a > dbc.max_command_current_a + 1e-12:
            raise ConfigError(
                f"mr_damper.max_current_a: value {rating.max_current_a!r} exceeds the DBC's command "
                f"range {dbc.max_command_current_a} A ({dbc.path}); expected <= the DBC's maximum"
            )
        if params.fail_safe_current_a > rating.max_current_a:
            raise ConfigError(
                f"key 'fail_safe_current_a': value {params.fail_safe_current_a!r} exceeds "
                f"mr_damper.max_current_a = {rating.max_current_a!r}; expected <= the coil's maximum [A]"
            )
        if not params.heartbeat_period_s < dbc.command_timeout_s:
            raise ConfigError(
                f"key 'heartbeat_period_s': value {params.heartbeat_period_s!r} is not below the board's own "
                f"command timeout {dbc.command_timeout_s!r} s ({dbc.path}: BoardCommandTimeout); expected "
                "heartbeat_period_s < the board's timeout [s]"
            )
        self.params = params
        self.rating = rating
        self.dbc = dbc
        #: The bus and its recovery (``link.bus``: None while not open).
        self.link = BusLink(opener, retry_period_s, log)
        self.max_current_a = float(rating.max_current_a)
        self.fail_safe_a = np.full(4, float(params.fail_safe_current_a))
        self.counters = DriverCounters()
        self.state = DriverState.BOARD_MISSING
        self.reason = "no frame from the board yet"
        self.transitions: deque[Transition] = deque(maxlen=256)
        self.commanded_a = np.zeros(4)  # currents of the newest frame sent [A]
        self.commanded_mode = MODE_SAFE
        self._counter = 15  # the first frame carries 0
        self._requested: np.ndarray | None = None
        self._t_request = -math.inf
        self._t_sent = -math.inf
        self._t_board = -math.inf  # newest frame of any kind from the board
        self._current: _Stream[CurrentStatus] = _Stream()
        self._coil: _Stream[CoilStatus] = _Stream()
        self._io_error: str | None = None  # the last send or receive failed (not a link fault)
        self._board_bad = DriverState.BOARD_MISSING  # the board-side cause being recovered from
        self._clear_since: float | None = None
        self._ids: dict[int, _Stream[Any]] = {dbc.current_status_id: self._current, dbc.coil_status_id: self._coil}
        if bus is not None or opener is None:
            self.set_bus(bus)

    # -- commands -----------------------------------------------------------------------
    def request(self, current_a: Sequence[float] | np.ndarray, now_s: float) -> np.ndarray:
        """A new command from the damper controller: clamp, send at once. Returns the currents
        sent [A] (the fail-safe while the state is not OK). NaN/Inf or a wrong length raises
        ModelInputError and sends nothing (the previous command ages into COMMAND_STALE)."""
        arr = np.asarray(current_a, dtype=float)
        if arr.shape != (4,):
            self.counters.refused_commands += 1
            raise ModelInputError(
                f"damper current command: shape {arr.shape}; expected 4 currents [FL, FR, RL, RR] [A]"
            )
        if not np.all(np.isfinite(arr)):
            self.counters.refused_commands += 1
            raise ModelInputError(
                f"damper current command: {brief(arr.tolist())} is not finite; expected "
                f"0 <= I <= {self.max_current_a} A per corner"
            )
        self._requested = np.clip(arr, 0.0, self.max_current_a)
        self._t_request = now_s
        if self._update(now_s):
            return self.commanded_a  # the fail-safe frame of the fault just found has gone out
        return self._send(now_s)

    def refuse_if_stale(self, age_s: float) -> bool:
        """A command that waited ``age_s`` [s] since it was published: True (refused, counted:
        nothing is sent) when older than ``command_timeout_s`` (a command queued behind a stall
        is no command to send now; the state ages into COMMAND_STALE)."""
        if age_s > self.params.command_timeout_s:
            self.counters.stale_commands += 1
            return True
        return False

    def tick(self, now_s: float) -> int:
        """(Re)open the bus if due, read it, update the state, send the heartbeat if due.
        Returns the number of valid status frames taken."""
        self.link.service(now_s)
        taken = self.poll(now_s)
        self.update(now_s)
        if now_s - self._t_sent >= self.params.heartbeat_period_s:
            self._send(now_s)
        return taken

    def close(self, now_s: float) -> None:
        """On the way out: one frame in mode SAFE (the board's own safe current at once,
        rather than after its timeout)."""
        self._emit(np.zeros(4), MODE_SAFE, now_s)

    def _send(self, now_s: float) -> np.ndarray:
        if self.state == DriverState.OK and self._requested is not None:
            return self._emit(self._requested, MODE_CURRENT, now_s)
        if self._requested is None:  # nothing commanded yet: the board's own safe current
            return self._emit(np.zeros(4), MODE_SAFE, now_s)
        return self._emit(self.fail_safe_a, MODE_CURRENT, now_s)

    @property
    def bus(self) -> Any:
        """The open bus (None: not open)."""
        return self.link.bus

    @bus.setter
    def bus(self, bus: Any) -> None:
        self.set_bus(bus)

    def set_bus(self, bus: Any, reason: str = "") -> None:
        """Use ``bus`` from now on; ``None`` = no bus (it could not be opened: ``reason``), which
        holds BUS_OFF until a bus is given or the opener opens one."""
        self.link.set(bus, reason)
        self._io_error = None

    def _emit(self, current_a: np.ndarray, mode: int, now_s: float) -> np.ndarray:
        import can

        counter = next_counter(self._counter)
        data = self.dbc.encode_command(current_a, mode, counter)
        self._counter = counter
        self._t_sent = now_s
        self.commanded_a = np.asarray(current_a, dtype=float).copy()
        self.commanded_mode = mode
        if self.link.bus is None:
            return self.commanded_a
        msg = can.Message(arbitration_id=self.dbc.command_id, data=data, is_extended_id=False)
        try:
            sent = self.link.send(msg, SEND_TIMEOUT_S, now_s)
        except (can.CanError, OSError) as exc:
            self.counters.send_errors += 1
            self._io_error = f"send failed: {first_line(exc)}"
            return self.commanded_a
        if sent:
            self.counters.frames_sent += 1
            self._io_error = None
        else:  # the link failed (down, gone): closed, the reopen scheduled
            self.counters.send_errors += 1
        return self.commanded_a

    # -- status -------------------------------------------------------------------------
    def poll(self, now_s: float) -> int:
        """Take every frame waiting on the bus (at most MAX_FRAMES_PER_POLL); return the valid
        status frames among them."""
        import can

        taken = 0
        for _ in range(MAX_FRAMES_PER_POLL):
            if self.link.bus is None:
                break
            try:
                msg = self.link.recv(0.0, now_s)
            except (can.CanError, OSError) as exc:
                self._io_error = f"receive failed: {first_line(exc)}"
                break
            if msg is None:
                break
            taken += self.receive(msg, now_s)
        return taken

    def receive(self, msg: Any, now_s: float) -> int:
        """One received frame (a ``can.Message``); 1 if it was a valid status frame."""
        if msg.is_error_frame:
            self.counters.error_frames += 1
            if msg.arbitration_id & CAN_ERR_BUSOFF:
                self.link.bus_off(now_s)
            elif msg.arbitration_id & CAN_ERR_RESTARTED:
                self.link.restarted(now_s)
                self._io_error = None
            return 0
        self.link.frame_ok(now_s)  # a data frame: the bus works
        stream = self._ids.get(msg.arbitration_id) if not msg.is_extended_id else None
        if stream is None or msg.is_remote_frame:
            self.counters.unknown_frames += 1
            return 0
        if now_s - self._t_board > self.params.board_timeout_s:
            # the board was gone: its counters restart from here (a jump is no frame loss)
            self._current.counter = self._coil.counter = None
        self._t_board = now_s
        try:
            if stream is self._current:
                status: Any = self.dbc.decode_current_status(msg.data)
            else:
                status = self.dbc.decode_coil_status(msg.data)
        except CanFrameError as exc:
            if exc.kind == "checksum":
                self.counters.bad_checksum_frames += 1
            else:
                self.counters.malformed_frames += 1
            return 0
        if stream.counter is not None:
            step = counter_step(stream.counter, status.counter)
            if step == 0:
                self.counters.repeated_counter_frames += 1
                return 0
            self.counters.lost_frames += step - 1
        stream.counter = status.counter
        stream.status = status
        stream.time_s = now_s
        stream.bus_time_s = float(getattr(msg, "timestamp", 0.0) or 0.0)
        return 1

    # -- state --------------------------------------------------------------------------
    def _board_cause(self, now_s: float) -> tuple[DriverState, str] | None:
        p = self.params
        if self.link.error:
            return DriverState.BUS_OFF, f"bus-off: {self.link.error}"
        if self._io_error is not None:
            return DriverState.BUS_OFF, f"bus-off: {self._io_error}"
        if now_s - self._t_board > p.board_timeout_s:
            if math.isinf(self._t_board):
                return DriverState.BOARD_MISSING, "board missing: no frame from the board yet"
            return DriverState.BOARD_MISSING, (
                f"board missing: no frame from the board for {(now_s - self._t_board) * 1e3:.0f} ms"
            )
        for name, stream in (("DamperStatusCurrent", self._current), ("DamperStatusCoil", self._coil)):
            if now_s - stream.time_s > p.feedback_timeout_s:
                age = "none yet" if math.isinf(stream.time_s) else f"none for {(now_s - stream.time_s) * 1e3:.0f} ms"
                c = self.counters
                return DriverState.FEEDBACK_STALE, (
                    f"feedback stale: frames arrive but no valid {name} ({age}; {c.bad_checksum_frames} bad "
                    f"checksums, {c.repeated_counter_frames} repeated counters so far)"
                )
        faults = board_faults(self._current.status, self._coil.status)
        if faults:
            return DriverState.BOARD_FAULT, "board fault: " + ", ".join(faults)
        return None

    def update(self, now_s: float) -> DriverState:
        """The state at ``now_s`` (see the module doc); records each change."""
        self._update(now_s)
        return self.state

    def _update(self, now_s: float) -> bool:
        """:meth:`update`; True when it entered a fault and sent the fail-safe frame."""
        sent = False
        cause = self._board_cause(now_s)
        if cause is not None:
            state, reason = cause
            self._board_bad = state
            self._clear_since = None
        else:
            if self._clear_since is None:
                self._clear_since = now_s
            held = now_s - self._clear_since
            if self._board_bad != DriverState.OK and held < self.params.recovery_hold_s:
                state = self._board_bad
                reason = (
                    f"recovering from {self._board_bad.name}: clear for {held * 1e3:.0f} ms of "
                    f"{self.params.recovery_hold_s * 1e3:.0f} ms"
                )
            else:
                self._board_bad = DriverState.OK
                if self._requested is None:
                    state, reason = DriverState.COMMAND_STALE, "waiting for the first current command"
                elif now_s - self._t_request > self.params.command_timeout_s:
                    state, reason = (
                        DriverState.COMMAND_STALE,
                        (f"command stale: no control/damper_current for {(now_s - self._t_request) * 1e3:.0f} ms"),
                    )
                else:
                    state, reason = DriverState.OK, ""
        if state != self.state:
            entering = self.state == DriverState.OK
            if entering:
                self.counters.failsafe_entries += 1
            self.transitions.append(Transition(now_s, self.state, state, reason))
            self.state = state
            if entering and self._requested is not None:
                # the fail-safe frame at the moment the fault is seen, not at the next command
                # or heartbeat (so what the driver reports commanding is what it sent)
                self._send(now_s)
                sent = True
        self.reason = reason
        return sent

    # -- feedback -----------------------------------------------------------------------
    @property
    def current_status(self) -> CurrentStatus | None:
        """Newest valid DamperStatusCurrent (None before the first)."""
        return self._current.status

    @property
    def coil_status(self) -> CoilStatus | None:
        """Newest valid DamperStatusCoil (None before the first)."""
        return self._coil.status

    @property
    def status_time_s(self) -> float:
        """When the newest valid status frame was received [s] (-inf before the first)."""
        return max(self._current.time_s, self._coil.time_s)

    @property
    def status_bus_time_s(self) -> float:
        """The interface's reception timestamp of that frame [s, system clock]; 0 if none."""
        newest = self._current if self._current.time_s >= self._coil.time_s else self._coil
        return newest.bus_time_s

    @property
    def has_commanded(self) -> bool:
        return self._requested is not None


#: How far after the driver took a frame its interface timestamp may lie [ns] (the two clock
#: reads' jitter): a timestamp later than that is not the frame's reception.
STAMP_AHEAD_NS = 1_000_000


def reception_stamp_ns(taken_ns: int, bus_time_s: float, window_s: float) -> int:
    """The stamp of a status frame [ns, the node's clock]: the interface's reception timestamp
    ``bus_time_s`` [s] (SocketCAN's kernel time, on the system clock) when it lies at most
    ``window_s`` before the moment the driver took the frame, ``taken_ns``, and not after it;
    else ``taken_ns`` (no timestamp, the node on another clock such as sim time, or a step of
    the system clock between reception and take). The reception is when the board's frame
    was on the bus; the take is up to a poll period (or a pause of this process) later."""
    bus_ns = int(round(bus_time_s * 1e9))
    if bus_time_s > 0.0 and taken_ns - int(window_s * 1e9) <= bus_ns <= taken_ns + STAMP_AHEAD_NS:
        return min(bus_ns, taken_ns)
    return taken_ns
