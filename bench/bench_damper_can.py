"""Benchmark: the damper driver over CAN on python-can's virtual bus (in-process).

Prints, per 100 Hz control cycle, the CPU of one command (clamp + encode with cantools +
CRC + send) and of taking one status pair (two frames: receive, CRC, counter, decode,
state update), against a baseline measured in the same run (a pre-encoded frame sent on
the same bus: python-can's own cost), and the command's share of the 10 ms period. Then a
live round trip with the simulated board in its thread: command sent -> accepted by the
board [ms], and command sent -> the first status frame the board sent after taking it,
read by the driver polling every 0.5 ms [ms] (bounded by the board's 10 ms status period, DBC).
"""

from __future__ import annotations

import json
import sys
import time
import uuid

import can
import numpy as np

from baja_control.drivers.damper_can import DamperCanDriver
from baja_control.drivers.damper_frames import DamperDbc
from baja_control.drivers.params import DamperDriverParams
from baja_control.params.paths import resolve_config
from baja_control.vehicle import MrDamperLimits
from baja_sim.hardware.sim_board import BoardThread, SimBoard

N = 3000
PERIOD_S = 0.01


def _best(fn, n: int, repeats: int = 5) -> float:
    """Best per-call CPU time over ``repeats`` chunks [us] (least disturbed by other processes)."""
    for k in range(50):
        fn(k)
    best = float("inf")
    chunk = n // repeats
    for r in range(repeats):
        t0 = time.process_time()
        for k in range(r * chunk, (r + 1) * chunk):
            fn(k)
        best = min(best, (time.process_time() - t0) / chunk)
    return best * 1e6


def main() -> int:
    dbc = DamperDbc(resolve_config("can/damper_driver.dbc"))
    rating = MrDamperLimits()
    channel = f"bench-{uuid.uuid4().hex[:8]}"
    drv_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    sink = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    drv = DamperCanDriver(DamperDriverParams(), rating, dbc, drv_bus)
    rng = np.random.default_rng(0)
    currents = rng.uniform(0.0, 2.0, (N + 100, 4))
    payload = dbc.encode_command(currents[0], 1, 0)

    def drain() -> None:
        while sink.recv(timeout=0.0) is not None:
            pass

    def baseline(k: int) -> None:
        drv_bus.send(can.Message(arbitration_id=dbc.command_id, data=payload, is_extended_id=False))
        if k % 100 == 0:
            drain()

    def command(k: int) -> None:
        drv.request(currents[k], k * PERIOD_S)
        if k % 100 == 0:
            drain()

    base_us = _best(baseline, N)
    cmd_us = _best(command, N)
    # status pairs: what the board sends, fed to the driver
    cur = [dbc.encode_current_status(k % 16, 1, currents[k] * 0.99) for k in range(N + 100)]
    coil = [dbc.encode_coil_status(k % 16, 12.0, [5.0, 5.1, 5.2, 5.3]) for k in range(N + 100)]
    msgs = [
        (
            can.Message(arbitration_id=dbc.current_status_id, data=a, is_extended_id=False),
            can.Message(arbitration_id=dbc.coil_status_id, data=b, is_extended_id=False),
        )
        for a, b in zip(cur, coil)
    ]

    def status(k: int) -> None:
        a, b = msgs[k]
        drv.receive(a, k * PERIOD_S)
        drv.receive(b, k * PERIOD_S)
        drv.update(k * PERIOD_S)

    status_us = _best(status, N)
    drain()
    drv_bus.shutdown()
    sink.shutdown()

    # live round trip with the simulated board in its thread (monotonic clock)
    channel = f"bench-{uuid.uuid4().hex[:8]}"
    drv_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    board = SimBoard(
        dbc, rating, can.Bus(interface="virtual", channel=channel, receive_own_messages=False), start_s=time.monotonic()
    )
    accepted: list[float] = []
    receive = board.receive

    def timed_receive(msg, now_s):
        before = board.stats["accepted"]
        receive(msg, now_s)
        if board.stats["accepted"] > before:
            accepted.append(time.monotonic())

    board.receive = timed_receive  # type: ignore[method-assign]
    thread = BoardThread(board).start()
    drv = DamperCanDriver(DamperDriverParams(), rating, dbc, drv_bus)
    one_way, back = [], []
    t_end = time.monotonic() + 3.0
    k = 0
    level = 0.0
    while time.monotonic() < t_end:
        level = 0.5 if level != 0.5 else 1.0
        n_acc = len(accepted)
        t_send = time.monotonic()
        drv.request([level] * 4, t_send)
        seen_acc = seen_back = False
        while time.monotonic() < t_send + PERIOD_S * 2:
            now = time.monotonic()
            drv.tick(now)
            if not seen_acc and len(accepted) > n_acc:
                one_way.append(accepted[n_acc] - t_send)
                seen_acc = True
            if seen_acc and not seen_back and drv.status_time_s > accepted[n_acc]:
                back.append(drv.status_time_s - t_send)  # the first status sent after the board took it
                seen_back = True
            time.sleep(0.0005)
        k += 1
    thread.close()
    board.bus.shutdown()
    drv_bus.shutdown()
    out = {
        "baseline_send_us": round(base_us, 1),
        "command_encode_send_us": round(cmd_us, 1),
        "command_vs_baseline": round(cmd_us / base_us, 2),
        "command_share_of_period_pct": round(cmd_us * 1e-6 / PERIOD_S * 100, 3),
        "status_pair_decode_us": round(status_us, 1),
        "status_pair_vs_baseline": round(status_us / base_us, 2),
        "board_accept_ms_p50": round(float(np.median(one_way)) * 1e3, 3) if one_way else None,
        "board_accept_ms_p99": round(float(np.percentile(one_way, 99)) * 1e3, 3) if one_way else None,
        "status_back_ms_p50": round(float(np.median(back)) * 1e3, 2) if back else None,
        "status_back_ms_max": round(float(np.max(back)) * 1e3, 2) if back else None,
        "round_trips": len(one_way),
    }
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
