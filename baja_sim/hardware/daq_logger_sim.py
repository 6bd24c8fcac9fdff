"""A simulated CAN data logger: a recorded drive's samples sent as the frames of
``config/can/daq_logger.dbc`` (the car's logger stands in for it on the vehicle).

:func:`logger_values` turns a bag's samples (:class:`baja_sim.bag.measured.MeasuredDrive`)
into what the logger would send: each value saturated at its channel's full scale (the
DBC's [min|max], as an ADC does; the number of saturated values is kept), the IMU angles
wrapped to +-pi, a channel the drive lacks (a speed) as NOT_MEASURED. Its timestamps are
the drive's own sample times from a logger start time (``start_ticks``), in the DBC's
microsecond ticks, so the logger's clock is the recording's.

:class:`LoggerPlayer` sends cycle k's 13 frames at ``t0 + (t_k - t_0)`` on a monotonic
clock (late cycles go at once, in order: no cycle is skipped) and notes when the first and
the last frame of each cycle were put on the bus. ``stop_after_cycles`` ends the playback
early: the frames stop, as when the logger or its cable fails.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from baja_control.drivers.daq_frames import DaqDbc

#: The drive's extras (speed channels) -> the SensorFrame field the logger frame carries.
SPEED_EXTRAS = {"vbox_speed": "vbox_speed_mps", "cvt_secondary_speed": "cvt_secondary_speed_radps"}
#: Assumption: the logger was switched on 12.345 s before the drive's first sample (any
#: value works; not 0, so the bridge's offset rule is exercised).
DEFAULT_START_TICKS = 12_345_000


@dataclass
class LoggerValues:
    """What the logger sends: per cycle, every DBC field's values and its timestamp."""

    time_s: np.ndarray  # the drive's sample times [s]
    ticks: np.ndarray  # the logger's timestamps [DBC ticks], unwrapped
    fields: dict[str, np.ndarray]  # SensorFrame field -> (n, k) values [SI]
    saturated: int = 0  # values limited to a channel's full scale

    def __len__(self) -> int:
        return int(self.time_s.size)

    def cycle(self, k: int) -> dict[str, list[float]]:
        return {f: self.fields[f][k].tolist() for f in self.fields}


def logger_values(drive: Any, dbc: DaqDbc, start_ticks: int = DEFAULT_START_TICKS) -> LoggerValues:
    """The drive's samples as the logger of ``dbc`` would send them (see the module doc)."""
    t = np.asarray(drive.time_s, dtype=float)
    n = t.size
    saturated = 0
    fields: dict[str, np.ndarray] = {}
    for fld, specs in dbc.signals.items():
        if fld in drive.frames:
            raw = np.asarray(drive.frames[fld], dtype=float).reshape(n, -1)
        else:
            extra = next((e for e, f in SPEED_EXTRAS.items() if f == fld), None)
            src = drive.extras.get(extra) if extra is not None else None
            raw = np.full((n, 1), math.nan) if src is None else np.asarray(src, dtype=float).reshape(n, 1)
        raw = raw.copy()
        if fld == "imu_euler_rad":
            raw = (raw + math.pi) % (2.0 * math.pi) - math.pi
        lo = np.array([s.minimum for s in specs])
        hi = np.array([s.maximum for s in specs])
        with np.errstate(invalid="ignore"):
            over = (raw < lo) | (raw > hi)
        saturated += int(over.sum())
        limited = np.clip(raw, lo, hi)  # NaN stays NaN (a channel not measured)
        fields[fld] = limited
    ticks = start_ticks + np.round((t - t[0]) / dbc.timestamp_tick_s).astype(np.int64)
    return LoggerValues(t, ticks, fields, saturated)


@dataclass
class Played:
    """When each cycle's first and last frame went onto the bus [s, the player's clock]."""

    first_s: list[float] = field(default_factory=list)
    last_s: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


class LoggerPlayer:
    """Sends the cycles of ``values`` on ``bus`` in real time, in a thread (see the module doc)."""

    def __init__(
        self,
        dbc: DaqDbc,
        bus: Any,
        values: LoggerValues,
        stop_after_cycles: int | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.dbc = dbc
        self.bus = bus
        self.values = values
        self.cycles = len(values) if stop_after_cycles is None else min(int(stop_after_cycles), len(values))
        self.played = Played()
        self._clock = clock
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="logger_player", daemon=True)
        self.done = threading.Event()
        # every cycle's frames built before the clock starts: the player's timing is the bus's
        self._frames = [self._messages(k) for k in range(self.cycles)]

    def _messages(self, k: int) -> list[Any]:
        import can

        v = self.values
        return [
            can.Message(arbitration_id=fid, data=data, is_extended_id=False)
            for fid, data in self.dbc.encode_cycle(v.cycle(k), int(v.ticks[k]), k % 16)
        ]

    def start(self) -> LoggerPlayer:
        self._thread.start()
        return self

    def _run(self) -> None:
        import can

        t = self.values.time_s
        t0 = self._clock()
        try:
            for k in range(self.cycles):
                if self._stop.is_set():
                    break
                wait = t0 + (t[k] - t[0]) - self._clock()
                if wait > 0.0:
                    self._stop.wait(wait)
                first = None
                for msg in self._frames[k]:
                    try:
                        self.bus.send(msg)
                    except can.CanError as exc:  # pragma: no cover - the virtual bus does not fail
                        self.played.errors.append(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
                    if first is None:
                        first = self._clock()
                self.played.first_s.append(first if first is not None else self._clock())
                self.played.last_s.append(self._clock())
        finally:
            self.done.set()

    def close(self, timeout_s: float = 1.0) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=timeout_s)
