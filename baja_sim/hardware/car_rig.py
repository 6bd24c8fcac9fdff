"""The car's hardware on the desk, for the car graph's rehearsal: one process that serves
virtual CAN over loopback (:mod:`baja_sim.hardware.can_hub`) with the simulated damper board
on the damper driver's channel and a recorded drive, looped, as the data logger's frames on
the bridge's channel.

    python -m baja_sim.hardware.car_rig --bag BAG --board-channel can0 --logger-channel can1 \
        --ready READY.json --record RECORD.jsonl

``READY.json`` (written once the server listens): ``{"port": N, "pid": P}``. ``RECORD.jsonl``:
one JSON object per line, times on the machine's monotonic clock [s] (the same clock in every
process): ``{"t", "ev": "cmd", "mode", "a": [4 currents, A]}`` per command frame the board
accepted, ``{"t", "ev": "board_timeout"}`` when the board fell back to its own safe current,
``{"t", "ev": "fault", "words": [...]}`` per fault applied, ``{"t", "ev": "logger", "cycles": n}``
every second; at the end ``{"ev": "end", "board": {...}, "hub": {...}, "logger_cycles": n}``.
SIGINT/SIGTERM: the record is completed and the process exits 0.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from baja_control.atomic import write_text_atomic
from baja_sim.hardware.sim_board import SimBoard

#: How often the record is flushed and the logger's progress noted [s].
FLUSH_PERIOD_S = 1.0


class Record:
    """The rig's events, appended from several threads, written by one."""

    def __init__(self, path: Path) -> None:
        self._fh: IO[str] = path.open("w", encoding="utf-8")
        self._lock = threading.Lock()
        self._rows: list[dict[str, Any]] = []

    def add(self, row: dict[str, Any]) -> None:
        with self._lock:
            self._rows.append(row)

    def flush(self) -> None:
        with self._lock:
            rows, self._rows = self._rows, []
        for r in rows:
            self._fh.write(json.dumps(r, separators=(",", ":")) + "\n")
        self._fh.flush()

    def close(self) -> None:
        self.flush()
        self._fh.close()


class RecordingBoard(SimBoard):
    """The simulated board, each accepted command and each fall-back to its safe current noted."""

    record: Record

    def receive(self, msg: Any, now_s: float) -> None:
        accepted = self.stats["accepted"]
        was = self.timed_out
        super().receive(msg, now_s)
        self._note_timeout(was, now_s)
        if self.stats["accepted"] != accepted:
            self.record.add(
                {"t": now_s, "ev": "cmd", "mode": int(self.mode), "a": [round(float(x), 4) for x in self.command_a]}
            )

    def step(self, now_s: float, arrival_s: Callable[[Any], float] | None = None) -> None:
        was = self.timed_out
        super().step(now_s, arrival_s)
        self._note_timeout(was, now_s)

    def _note_timeout(self, was: bool, now_s: float) -> None:
        if self.timed_out and not was:
            t = self._t_valid + self.command_timeout_s  # when it timed out, not when seen
            self.record.add({"t": min(t, now_s), "ev": "board_timeout"})


class LoopingLogger:
    """The drive's logger cycles sent in real time, looped for as long as the rig runs.

    Cycle k (from 0) carries sample k mod n of the drive and the timestamp
    ``ticks[0] + k * period + step`` (``step``: the clock steps applied, in ticks), counter
    k mod 16; cycles while silent are skipped (the bus stays quiet, the time base goes on)."""

    def __init__(self, dbc: Any, bus: Any, values: Any) -> None:
        self.dbc, self.bus, self.values = dbc, bus, values
        self.period_s = float(dbc.period_s)
        self.period_ticks = round(self.period_s / dbc.timestamp_tick_s)
        self.step_ticks = 0
        self.silent = False
        self.cycles_sent = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="looping_logger", daemon=True)

    def start(self) -> LoopingLogger:
        self._thread.start()
        return self

    def _run(self) -> None:
        import can

        n = len(self.values)
        t0 = time.monotonic()
        k = 0
        while not self._stop.is_set():
            due = t0 + k * self.period_s
            wait = due - time.monotonic()
            if wait > 0.0:
                self._stop.wait(wait)
            elif wait < -1.0:  # a paused process: skip ahead rather than burst old cycles
                k = math.floor((time.monotonic() - t0) / self.period_s)
                continue
            if not self.silent:
                ticks = int(self.values.ticks[0]) + k * self.period_ticks + self.step_ticks
                for fid, data in self.dbc.encode_cycle(self.values.cycle(k % n), ticks, k % 16):
                    try:
                        self.bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
                    except can.CanError:
                        pass
                self.cycles_sent += 1
            k += 1

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)


def parse(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="car_rig", description=__doc__.splitlines()[0])
    p.add_argument("--bag", required=True, help="the drive the logger plays (looped)")
    p.add_argument("--namespace", default="", help="the bag's namespace")
    p.add_argument("--board-channel", default="can0")
    p.add_argument("--logger-channel", default="can1")
    p.add_argument("--vehicle", default="vehicle.yaml", help="the MR damper's ratings (the board's coils)")
    p.add_argument("--ready", required=True, help="JSON file written once the server listens")
    p.add_argument("--record", required=True, help="JSON lines record of the board and the faults")
    p.add_argument("--port", type=int, default=0, help="TCP port on 127.0.0.1 (0: any free one)")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    from baja_control.drivers.damper_frames import DamperDbc
    from baja_control.drivers.daq_frames import DaqDbc
    from baja_control.errors import BajaError
    from baja_control.params.paths import resolve_config
    from baja_control.vehicle import load_vehicle_description
    from baja_sim.bag.measured import load_measured
    from baja_sim.hardware.can_hub import CanHub, HubError
    from baja_sim.hardware.daq_logger_sim import logger_values
    from baja_sim.hardware.sim_board import BoardThread

    args = parse(list(sys.argv[1:] if argv is None else argv))
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    try:
        daq_dbc = DaqDbc(resolve_config("can/daq_logger.dbc", "logger DBC"))
        board_dbc = DamperDbc(resolve_config("can/damper_driver.dbc", "board DBC"))
        rating = load_vehicle_description(args.vehicle, key="--vehicle").mr_damper
        values = logger_values(load_measured(args.bag, args.namespace), daq_dbc)
        hub = CanHub(port=args.port)
    except (BajaError, HubError, OSError) as exc:
        print(f"error: car_rig: {exc}", file=sys.stderr)
        return 2
    record = Record(Path(args.record))
    board = RecordingBoard(board_dbc, rating, hub.bus(args.board_channel), start_s=time.monotonic())
    board.record = record
    board_thread = BoardThread(board).start()
    logger = LoopingLogger(daq_dbc, hub.bus(args.logger_channel), values)

    def on_fault(kind: str, words: list[str]) -> None:
        if kind == "logger_silent":
            if words not in (["on"], ["off"]):
                raise HubError("expected 'logger_silent on|off'")
            logger.silent = words == ["on"]
        elif kind == "clock_step":
            try:
                step = float(words[0]) if len(words) == 1 else math.nan
            except ValueError:
                step = math.nan
            if not math.isfinite(step) or abs(step) > 3600.0:
                raise HubError("expected 'clock_step SECONDS' (|s| <= 3600)")
            logger.step_ticks += round(step / daq_dbc.timestamp_tick_s)

    def applied(words: list[str]) -> None:
        record.add({"t": time.monotonic(), "ev": "fault", "words": words})

    hub.on_fault = on_fault
    original = hub.fault

    def fault(words: list[str]) -> None:
        original(words)
        applied(words)

    hub.fault = fault  # type: ignore[method-assign]
    logger.start()
    write_text_atomic(Path(args.ready), json.dumps({"port": hub.port, "pid": _pid()}))
    print(
        f"car_rig: socketcand on 127.0.0.1:{hub.port}; board on {args.board_channel}, "
        f"logger ({len(values)} samples, looped) on {args.logger_channel}",
        flush=True,
    )
    try:
        while not stop.wait(FLUSH_PERIOD_S):
            record.add({"t": time.monotonic(), "ev": "logger", "cycles": logger.cycles_sent})
            record.flush()
    finally:
        logger.close()
        board_thread.close()
        hub.close()
        with board_thread.lock:
            stats = dict(board.stats)
        record.add({"ev": "end", "board": stats, "hub": hub.stats, "logger_cycles": logger.cycles_sent})
        record.close()
    return 0


def _pid() -> int:
    import os

    return os.getpid()


if __name__ == "__main__":
    raise SystemExit(main())
