"""Child process: the damper driver node and the simulated board, the driver's CAN adapter
unplugged for a while (a lost device: ENODEV on receive, ENXIO on send, no open while it is
gone), then plugged in again.

    python faulty_bus_driver.py FAULT_AFTER_S FAULT_S --ros-args ...

The fault starts FAULT_AFTER_S after the first command and lasts FAULT_S [s] (monotonic clock).
"""

from __future__ import annotations

import errno
import sys
import time

import can

from baja_control.errors import ConfigError
from baja_control.nodes.params_bridge import run_node
from baja_sim.sim_nodes.damper_driver_sim import SimulatedBoardDriverNode


class Adapter:
    """The USB CAN adapter: present, except for FAULT_S after the fault starts."""

    def __init__(self, channel: str, fault_after_s: float, fault_s: float) -> None:
        self.channel = channel
        self.fault_after_s, self.fault_s = fault_after_s, fault_s
        self.t_active: float | None = None

    def gone(self) -> bool:
        if self.t_active is None:
            return False
        t = time.monotonic() - self.t_active
        return self.fault_after_s <= t < self.fault_after_s + self.fault_s

    def open(self) -> UnpluggableBus:
        if self.gone():
            raise ConfigError(f"bus.channel = {self.channel!r}: cannot open the CAN bus: [Errno 19] No such device")
        return UnpluggableBus(can.Bus(interface="virtual", channel=self.channel, receive_own_messages=False), self)


class UnpluggableBus:
    def __init__(self, inner: can.BusABC, adapter: Adapter) -> None:
        self.inner, self.adapter = inner, adapter

    def recv(self, timeout=None):
        if self.adapter.gone():
            raise can.CanOperationError("Failed to receive: No such device", errno.ENODEV)
        return self.inner.recv(timeout=timeout)

    def send(self, msg, timeout=None):
        if self.adapter.gone():
            raise can.CanOperationError("Failed to transmit: No such device or address", errno.ENXIO)
        self.inner.send(msg, timeout=timeout)

    def shutdown(self) -> None:
        self.inner.shutdown()


FAULT = (float(sys.argv[1]), float(sys.argv[2]))


class FaultyBusDriverNode(SimulatedBoardDriverNode):
    def _configure(self) -> None:
        super()._configure()
        self.adapter = Adapter(self.params.bus.channel, *FAULT)
        self.driver.link.close()  # the plain virtual bus: replaced by the unpluggable one
        self.driver.link.opener = self.adapter.open
        self.driver.set_bus(self.adapter.open())

    def on_command(self, msg) -> None:
        if self.adapter.t_active is None:
            self.adapter.t_active = time.monotonic()
        super().on_command(msg)


if __name__ == "__main__":
    raise SystemExit(run_node(FaultyBusDriverNode, sys.argv[3:]))
