"""The sensor bridge's core: CAN logger frames -> checked, stamped logger samples.

Pure (no rclpy, no clock reads): every call takes ``rx_ns``, the receiver's time of the
frame [ns] (ROS time of the bridge node: the published stamps are on that clock), and
optionally ``steady_ns``, the same instant on a steady clock [ns]: when given, the stale
watchdog runs on it, so a step of the receiver's clock can neither hide nor fake stale data.
Frames are those of :class:`~baja_control.drivers.daq_frames.DaqDbc` (``config/can/daq_logger.dbc``).

**Assembly.** One logger cycle is the DBC's 13 messages carrying one cycle-counter value.
A frame with another counter while a cycle is open, or an open cycle older than
``cycle_timeout_s``, closes the open cycle as *incomplete* (counted, the missing messages
named, nothing published). A complete cycle is one sample.

**Checks, each counted by kind** (:class:`DaqCounters`): wrong length or a remote frame
(``malformed_frames``); an id the DBC does not have, an extended id (``unknown_frames``);
CAN error frames (``error_frames``); a bad checksum (``bad_checksum_frames``); a counter
that repeats its id's previous one (``repeated_counter_frames``: a frozen sender; the frame
is dropped); a jump of the cycle counter (``lost_cycles``); an incomplete cycle
(``incomplete_cycles``: a missing channel); a value outside its DBC range
(``out_of_range_samples``); a channel the logger flags invalid (``invalid_channel_samples``);
a timestamp step that is not the counter's cycles x the DBC period within
``rate_tolerance_s`` (``timing_errors``: the rate check); no complete sample for
``stale_timeout_s`` (``stale_events``, state stale). A sample whose control channel
(strokes, rack, accelerometers, gyro, IMU) is out of range or flagged invalid is not
published (a NaN would only be rejected by the controller); a bad speed channel becomes NaN
with its ``channel_status`` bit set and the sample is published.

**Stamp.** The sample time is the logger's: the DaqTime frame's timestamp (32-bit
microseconds, unwrapped), mapped onto the receiver's clock by an offset:
``stamp = t_logger + offset``, with ``d_k = rx_k - t_logger_k`` (rx of the cycle's DaqTime
frame) and ``offset_k = min(offset_{k-1} + max_clock_drift * (t_logger_k - t_logger_{k-1}),
d_k)`` (``offset_0 = d_0``). So a stamp is never later than the frame's reception (the
controllers reject future stamps), the offset follows the smallest transmission delay, and
a logger clock slower than the receiver's by up to ``max_clock_drift`` is followed. The
offset is measured again (``offset = d_k``, ``clock_resets``) when the logger's time runs
backwards (a logger restart) or when ``d_k - offset`` exceeds ``max_stamp_lag_s`` for
``resync_cycles`` cycles in a row (the receiver's clock stepped forward). Time differences
between samples are the logger's (up to the drift term), so the estimator's rates see the
logger's sampling, not the bus's jitter.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from baja_control.drivers.checksum import counter_step
from baja_control.drivers.daq_frames import (
    CONTROL_FIELDS,
    STATUS_BITS,
    STATUS_SIGNAL,
    TIME_MESSAGE,
    DaqDbc,
    DecodedFrame,
)
from baja_control.drivers.daq_params import DaqBridgeParams
from baja_control.errors import CanFrameError

#: The kinds of problem the core reports (one counter and one log line each).
PROBLEM_KINDS: tuple[str, ...] = (
    "malformed",
    "unknown",
    "error_frame",
    "checksum",
    "counter",
    "lost",
    "incomplete",
    "out_of_range",
    "invalid_channel",
    "timing",
    "stale",
    "clock_reset",
)
#: Shapes of the sample's fields (SensorFrame's): body accelerometers are (3, 3).
FIELD_SHAPES: dict[str, tuple[int, ...]] = {
    "body_accel_mps2": (3, 3),
    "rack_pot_m": (),
    "vbox_speed_mps": (),
    "cvt_secondary_speed_radps": (),
}


@dataclass
class DaqCounters:
    """Counts since start [1]."""

    frames: int = 0
    samples: int = 0
    malformed_frames: int = 0
    unknown_frames: int = 0
    error_frames: int = 0
    bad_checksum_frames: int = 0
    repeated_counter_frames: int = 0
    lost_cycles: int = 0
    incomplete_cycles: int = 0
    out_of_range_samples: int = 0
    invalid_channel_samples: int = 0
    timing_errors: int = 0
    stale_events: int = 0
    clock_resets: int = 0

    def bad(self) -> int:
        """Every problem counted so far (lost cycles included)."""
        return sum(v for k, v in vars(self).items() if k not in ("frames", "samples"))


@dataclass(frozen=True)
class Problem:
    """One problem: its kind (:data:`PROBLEM_KINDS`) and a one-line text."""

    kind: str
    text: str


@dataclass(frozen=True)
class DaqSampleData:
    """One assembled, checked sample."""

    stamp_ns: int  # logger time on the receiver's clock [ns]
    logger_time_ns: int  # the logger's own (unwrapped) time [ns]
    logger_ticks: int  # the DaqTime timestamp as sent (wrapped) [ticks]
    counter: int
    values: dict[str, Any]  # SensorFrame field -> float or array [SI]
    channel_status: int  # DaqSample STATUS_* bits
    last_rx_ns: int  # reception of the cycle's last frame [ns]


@dataclass
class _Cycle:
    counter: int
    first_rx_ns: int
    frames: dict[str, DecodedFrame] = field(default_factory=dict)
    time_rx_ns: int | None = None


class StampMapper:
    """Logger time -> receiver time (see the module doc's stamp rule)."""

    def __init__(self, max_clock_drift: float, max_stamp_lag_s: float, resync_cycles: int) -> None:
        self.drift = float(max_clock_drift)
        self.max_lag_ns = int(max_stamp_lag_s * 1e9)
        self.resync_cycles = int(resync_cycles)
        self.offset_ns: int | None = None
        self._last_logger_ns: int | None = None
        self._late = 0
        self.resets = 0
        #: Why the offset was last measured again ("" before any reset).
        self.last_reset = ""

    def map(self, logger_ns: int, rx_ns: int) -> int:
        """The stamp [ns] of a sample taken at ``logger_ns`` and received at ``rx_ns``."""
        d = rx_ns - logger_ns
        if self.offset_ns is None or self._last_logger_ns is None:
            self.offset_ns = d
        elif logger_ns < self._last_logger_ns:
            self._reset(d, f"the logger's time ran backwards by {(self._last_logger_ns - logger_ns) * 1e-9:.6f} s")
        else:
            grown = self.offset_ns + int(self.drift * (logger_ns - self._last_logger_ns))
            self.offset_ns = min(grown, d)
            if d - self.offset_ns > self.max_lag_ns:
                self._late += 1
                if self._late >= self.resync_cycles:
                    self._reset(
                        d,
                        f"frames {(d - self.offset_ns) * 1e-6:.1f} ms later than the offset for "
                        f"{self._late} cycles in a row",
                    )
            else:
                self._late = 0
        self._last_logger_ns = logger_ns
        return logger_ns + self.offset_ns

    def _reset(self, d: int, why: str) -> None:
        self.offset_ns = d
        self._late = 0
        self.resets += 1
        self.last_reset = why


class DaqDecoder:
    """Assembles and checks logger samples (see the module doc). Feed every received frame to
    :meth:`receive`, call :meth:`tick` when nothing arrives; read :attr:`problems`."""

    def __init__(self, params: DaqBridgeParams, dbc: DaqDbc) -> None:
        self.params = params
        self.dbc = dbc
        self.counters = DaqCounters()
        #: Problems not yet taken by the adapter (bounded: a flood cannot grow it).
        self.problems: deque[Problem] = deque(maxlen=256)
        self.mapper = StampMapper(params.max_clock_drift, params.max_stamp_lag_s, params.resync_cycles)
        self._messages = dbc.message_names
        self._cycle: _Cycle | None = None
        self._last_counter: dict[str, int] = {}
        self._ticks_hi = 0  # unwrapped timestamp's high part (multiples of the modulo)
        self._last_ticks: int | None = None
        self._prev_sample: tuple[int, int] | None = None  # (counter, logger ns) of the newest sample
        self._last_sample_rx: int | None = None
        self._last_sample_watch: int | None = None  # the newest sample on the stale watchdog's clock
        self.stale = False
        self._cycle_timeout_ns = int(params.cycle_timeout_s * 1e9)
        self._stale_ns = int(params.stale_timeout_s * 1e9)
        self._period_ns = round(dbc.period_s * 1e9)
        self._tol_ns = int(params.rate_tolerance_s * 1e9)

    # -- input ------------------------------------------------------------------------
    def receive(
        self,
        frame_id: int,
        data: bytes | bytearray,
        rx_ns: int,
        *,
        is_extended: bool = False,
        is_remote: bool = False,
        is_error: bool = False,
        steady_ns: int | None = None,
    ) -> DaqSampleData | None:
        """One received frame; the sample it completes, if any (``steady_ns``: see the module doc)."""
        c = self.counters
        c.frames += 1
        if is_error:
            c.error_frames += 1
            self._report("error_frame", f"CAN error frame 0x{frame_id:08X} from the controller")
            return None
        name = None if is_extended else self.dbc.names_by_id.get(frame_id)
        if name is None:
            c.unknown_frames += 1
            self._report(
                "unknown",
                f"frame 0x{frame_id:X}{' (extended)' if is_extended else ''}: not a logger message of {self.dbc.path}",
            )
            return None
        if is_remote:
            c.malformed_frames += 1
            self._report("malformed", f"{name} frame 0x{frame_id:03X}: a remote frame; expected data")
            return None
        try:
            frame = self.dbc.decode(frame_id, data)
        except CanFrameError as exc:
            if exc.kind == "checksum":
                c.bad_checksum_frames += 1
                self._report("checksum", str(exc))
            else:
                c.malformed_frames += 1
                self._report("malformed", str(exc))
            return None
        previous = self._last_counter.get(name)
        if previous is not None and counter_step(previous, frame.counter) == 0:
            c.repeated_counter_frames += 1
            self._report(
                "counter",
                f"{name} frame 0x{frame_id:03X}: counter {frame.counter} repeats the previous "
                "one (a frozen or duplicating sender); dropped",
            )
            return None
        self._last_counter[name] = frame.counter
        self._expire(rx_ns)
        cycle = self._cycle
        if cycle is not None and cycle.counter != frame.counter:
            self._close_incomplete(cycle, f"a frame of cycle {frame.counter} arrived")
            cycle = None
        if cycle is None:
            cycle = self._cycle = _Cycle(frame.counter, rx_ns)
        cycle.frames[name] = frame
        if name == TIME_MESSAGE:
            cycle.time_rx_ns = rx_ns
        if len(cycle.frames) < len(self._messages):
            return None
        self._cycle = None
        sample = self._complete(cycle, rx_ns)
        if sample is not None:
            self._last_sample_watch = rx_ns if steady_ns is None else steady_ns
        return sample

    def tick(self, now_ns: int, steady_ns: int | None = None) -> None:
        """Nothing received: close a cycle that timed out, detect stale data (on ``steady_ns``
        when given, else on ``now_ns``: the clock the samples' ``steady_ns`` came on)."""
        self._expire(now_ns)
        watch = now_ns if steady_ns is None else steady_ns
        last = self._last_sample_watch
        if last is not None and not self.stale and watch - last > self._stale_ns:
            self.stale = True
            self.counters.stale_events += 1
            self._report(
                "stale",
                f"no complete logger sample for {(watch - last) * 1e-6:.0f} ms "
                f"(stale_timeout_s {self.params.stale_timeout_s} s)",
            )

    def cycle_deadline_ns(self) -> int | None:
        """When the open cycle times out [ns, the rx clock] (None: no open cycle)."""
        return None if self._cycle is None else self._cycle.first_rx_ns + self._cycle_timeout_ns

    def stale_deadline_ns(self) -> int | None:
        """When the data turn stale [ns, the watchdog's clock: ``steady_ns`` if given, else rx]."""
        if self._last_sample_watch is None or self.stale:
            return None
        return self._last_sample_watch + self._stale_ns + 1

    def next_deadline_ns(self) -> int | None:
        """When :meth:`tick` next has something to do (an open cycle's timeout or staleness),
        for a caller that gives no ``steady_ns`` (one clock)."""
        out = [t for t in (self.cycle_deadline_ns(), self.stale_deadline_ns()) if t is not None]
        return min(out) if out else None

    # -- assembly ---------------------------------------------------------------------
    def _expire(self, now_ns: int) -> None:
        cycle = self._cycle
        if cycle is not None and now_ns - cycle.first_rx_ns > self._cycle_timeout_ns:
            self._cycle = None
            self._close_incomplete(cycle, f"none within {self.params.cycle_timeout_s * 1e3:.1f} ms")

    def _close_incomplete(self, cycle: _Cycle, why: str) -> None:
        self.counters.incomplete_cycles += 1
        missing = [m for m in self._messages if m not in cycle.frames]
        self._report("incomplete", f"logger cycle {cycle.counter} incomplete, not published: {missing} missing ({why})")

    def _unwrap(self, ticks: int) -> int:
        if (
            self._last_ticks is not None
            and ticks < self._last_ticks
            and self._last_ticks - ticks > self.dbc.timestamp_modulo // 2
        ):
            self._ticks_hi += self.dbc.timestamp_modulo  # the 32-bit counter wrapped
        self._last_ticks = ticks
        return self._ticks_hi + ticks

    def _complete(self, cycle: _Cycle, rx_ns: int) -> DaqSampleData | None:
        c = self.counters
        time_frame = cycle.frames[TIME_MESSAGE]
        ticks = self.dbc.timestamp_ticks(time_frame)
        logger_ns = round(self._unwrap(ticks) * self.dbc.timestamp_tick_s * 1e9)
        resets = self.mapper.resets
        stamp = self.mapper.map(logger_ns, cycle.time_rx_ns if cycle.time_rx_ns is not None else rx_ns)
        if self.mapper.resets != resets:
            c.clock_resets += 1
            self._report("clock_reset", f"logger clock offset measured again: {self.mapper.last_reset}")
        self._rate_check(cycle.counter, logger_ns)
        status = int(time_frame.values[STATUS_SIGNAL])
        values: dict[str, Any] = {}
        bad_control: list[str] = []
        out_of_range: list[str] = []
        for fld, specs in self.dbc.signals.items():
            arr = np.empty(len(specs))
            for spec in specs:
                x = cycle.frames[spec.message].values[spec.name]
                if spec.not_measured is not None and abs(x - spec.not_measured) <= 0.5 * spec.scale:
                    x = math.nan  # the logger does not measure this channel
                elif not (spec.minimum <= x <= spec.maximum):
                    out_of_range.append(f"{spec.name} = {x:g} outside [{spec.minimum:g}, {spec.maximum:g}]")
                    status |= STATUS_BITS[fld]
                    x = math.nan
                arr[spec.index] = x
            flagged = bool(status & STATUS_BITS[fld])
            if flagged and fld in CONTROL_FIELDS:
                bad_control.append(fld)
            elif flagged:
                arr[:] = math.nan
            shape = FIELD_SHAPES.get(fld, (len(specs),))
            values[fld] = float(arr[0]) if shape == () else arr.reshape(shape)
        self._prev_sample = (cycle.counter, logger_ns)
        if out_of_range:
            c.out_of_range_samples += 1
            self._report(
                "out_of_range",
                f"logger cycle {cycle.counter} at {logger_ns * 1e-9:.3f} s: "
                + "; ".join(out_of_range)
                + (" (not published)" if bad_control else " (published, channel NaN)"),
            )
        elif bad_control:
            c.invalid_channel_samples += 1
            self._report(
                "invalid_channel",
                f"logger cycle {cycle.counter} at {logger_ns * 1e-9:.3f} s: the logger "
                f"flags {bad_control} invalid (channel_status 0x{status:04X}); "
                "not published",
            )
        if bad_control:
            return None
        self._last_sample_rx = rx_ns
        self.stale = False
        c.samples += 1
        return DaqSampleData(stamp, logger_ns, ticks, cycle.counter, values, status, rx_ns)

    def _rate_check(self, counter: int, logger_ns: int) -> None:
        """Lost cycles from the counter; the timestamp step must be that many periods."""
        if self._prev_sample is None:
            return
        prev_counter, prev_ns = self._prev_sample
        dt = logger_ns - prev_ns
        periods = counter_step(prev_counter, counter) or 16
        if dt > 0:  # the 4-bit counter cannot count 16 lost cycles or more: the time step can
            periods += 16 * max(0, round((dt / self._period_ns - periods) / 16))
        if periods > 1:
            self.counters.lost_cycles += periods - 1
            self._report(
                "lost",
                f"logger cycle counter {prev_counter} -> {counter} after {dt * 1e-6:.1f} ms: "
                f"{periods - 1} cycle(s) lost",
            )
        expected = periods * self._period_ns
        if abs(dt - expected) > self._tol_ns:
            self.counters.timing_errors += 1
            self._report(
                "timing",
                f"logger timestamp step {dt * 1e-6:.3f} ms for {periods} cycle(s); expected "
                f"{expected * 1e-6:.1f} +- {self.params.rate_tolerance_s * 1e3:g} ms",
            )

    def _report(self, kind: str, text: str) -> None:
        self.problems.append(Problem(kind, text))

    # -- views ------------------------------------------------------------------------
    @property
    def has_samples(self) -> bool:
        return self._last_sample_rx is not None


def sample_arrays(sample: DaqSampleData) -> dict[str, npt.NDArray[np.float64]]:
    """The sample's fields as float arrays (scalars as 0-d)."""
    return {k: np.asarray(v, dtype=np.float64) for k, v in sample.values.items()}
