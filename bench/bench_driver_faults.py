"""Fail-safe time of the damper driver for each fault, on a simulated clock.

The car's driver core (:class:`baja_control.drivers.damper_can.DamperCanDriver`) and the
simulated board (:class:`baja_sim.hardware.sim_board.SimBoard`) on python-can's in-process
virtual bus, stepped on one simulated clock: commands at the control rate (10 ms), the
driver polled at its node's ``graph.poll_period_s``, the board stepped every 0.5 ms. After
1 s of nominal commands each fault is injected at t0 and the time to the first command
frame carrying the fail-safe current is measured (the driver's own detection: its timeouts,
the board's status period and the poll; the node's scheduling on a real computer comes on
top). Prints a table, or JSON with ``--json``. No wall clock is read.
"""

from __future__ import annotations

import json
import sys
import uuid
from collections.abc import Callable
from typing import Any

import can
import numpy as np

from baja_control.drivers.damper_can import CAN_ERR_BUSOFF, DamperCanDriver, DriverState
from baja_control.drivers.damper_frames import DamperDbc
from baja_control.drivers.params import DamperDriverNodeParams, DamperDriverParams
from baja_control.params.paths import resolve_config
from baja_control.vehicle import MrDamperLimits
from baja_sim.hardware.sim_board import SimBoard

BOARD_STEP_S = 0.0005
CONTROL_PERIOD_S = 0.01
COMMAND_A = np.array([1.0, 1.2, 0.8, 1.5])


class _Rig:
    def __init__(self) -> None:
        dbc = DamperDbc(resolve_config("can/damper_driver.dbc"))
        rating = MrDamperLimits()
        channel = f"faults-{uuid.uuid4().hex[:8]}"
        self.drv_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
        self.board_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
        self.params = DamperDriverParams()
        self.poll_s = DamperDriverNodeParams().graph.poll_period_s
        self.driver = DamperCanDriver(self.params, rating, dbc, self.drv_bus)
        self.board = SimBoard(dbc, rating, self.board_bus)
        self.t = 0.0
        self.commanding = True
        self._next_cmd = 0.0
        self._next_poll = 0.0

    def run_until(self, t_end: float, stop: Callable[[], bool] = lambda: False) -> bool:
        while self.t < t_end:
            self.t = round(self.t + BOARD_STEP_S, 9)
            self.board.step(self.t)
            if self.commanding and self.t >= self._next_cmd:
                self.driver.request(COMMAND_A, self.t)
                self._next_cmd += CONTROL_PERIOD_S
            if self.t >= self._next_poll:
                self.driver.tick(self.t)
                self._next_poll += self.poll_s
            if stop():
                return True
        return False

    def failsafe_sent(self) -> bool:
        return self.driver.state != DriverState.OK and np.array_equal(self.driver.commanded_a, self.driver.fail_safe_a)

    def close(self) -> None:
        self.drv_bus.shutdown()
        self.board_bus.shutdown()


def _busoff(r: _Rig) -> None:
    r.driver.receive(can.Message(arbitration_id=CAN_ERR_BUSOFF, is_error_frame=True, data=bytes(8)), r.t)


def _undervoltage(r: _Rig) -> None:
    r.board.supply_voltage_v = 8.0


FAULTS: dict[str, Callable[[_Rig], None]] = {
    "command stale (no damper_current)": lambda r: setattr(r, "commanding", False),
    "board missing (silent board)": lambda r: setattr(r.board, "silent", True),
    "feedback stale (bad checksums)": lambda r: setattr(r.board, "corrupt_checksum", True),
    "feedback stale (frozen counter)": lambda r: setattr(r.board, "freeze_counter", True),
    "board fault: open coil (FR)": lambda r: r.board.open_coil.__setitem__(1, True),
    "board fault: over-temperature (RL)": lambda r: r.board.set_coil_temperature(2, 95.0),
    "board fault: undervoltage (8 V)": _undervoltage,
    "bus-off error frame": _busoff,
}


def measure(name: str, inject: Callable[[_Rig], None]) -> dict[str, Any]:
    r = _Rig()
    try:
        r.run_until(1.0)
        if r.driver.state != DriverState.OK:
            return {"fault": name, "error": f"not OK before the fault: {r.driver.state.name}"}
        t0 = r.t
        inject(r)
        hit = r.run_until(t0 + 1.0, r.failsafe_sent)
        return {
            "fault": name,
            "failsafe_ms": (r.t - t0) * 1e3 if hit else None,
            "state": r.driver.state.name,
            "reason": r.driver.reason,
        }
    finally:
        r.close()


def main() -> int:
    rows = [measure(n, f) for n, f in FAULTS.items()]
    if "--json" in sys.argv[1:]:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'fault':40s} {'fail-safe [ms]':>15s}  state")
    for row in rows:
        ms = row.get("failsafe_ms")
        print(f"{row['fault']:40s} {'-' if ms is None else f'{ms:.1f}':>15s}  {row.get('state', row.get('error'))}")
    return 0 if all(r.get("failsafe_ms") is not None for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
