"""Typed parameters of the damper driver over CAN (``/damper_driver`` in config/can.yaml).

The coil's ratings (maximum current, resistance line, supply) are the MR damper's, in the
vehicle file's ``mr_damper`` group (:class:`baja_control.vehicle.MrDamperLimits`); the frame
layout is the DBC's. Times are on the driver's monotonic clock (CAN runs in real time).
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.errors import ConfigError
from baja_control.params import Params, group, param

#: python-can interfaces the node accepts: SocketCAN on the car, the in-process virtual bus
#: in tests and with the simulated board, socketcand (CAN over loopback TCP) to the desk
#: side's simulated boards in another process (the car graph's rehearsal).
CAN_INTERFACES: tuple[str, ...] = ("socketcan", "virtual", "socketcand")
#: Where a socketcand server may be: this machine only (the rehearsal's simulated boards).
SOCKETCAND_HOSTS: tuple[str, ...] = ("127.0.0.1", "::1")


@dataclass(frozen=True)
class CanBusParams(Params):
    """Which CAN bus the driver opens (python-can ``Bus(interface=..., channel=...)``)."""

    interface: str = param(
        "socketcan",
        unit="",
        choices=CAN_INTERFACES,
        source="socketcan: the vehicle computer's CAN controller; virtual: python-can's "
        "in-process bus (tests, simulated board): no traffic leaves the process",
    )
    channel: str = param(
        "can0",
        unit="",
        source="assumption: the board on the first CAN port (ip link set can0 up type can bitrate 500000)",
    )
    host: str = param(
        "127.0.0.1",
        unit="",
        choices=SOCKETCAND_HOSTS,
        source="socketcand only: the server's address, loopback (the rehearsal's simulated boards)",
    )
    port: int = param(
        29536, unit="", lo=1, hi=65535, source="socketcand only: the server's TCP port (29536: socketcand's default)"
    )


@dataclass(frozen=True)
class DamperDriverParams(Params):
    """The damper driver's core (:class:`baja_control.drivers.damper_can.DamperCanDriver`)."""

    dbc_file: str = param(
        "can/damper_driver.dbc",
        unit="",
        source="config/can/damper_driver.dbc: the board's frames (the project's design)",
    )
    fail_safe_current_a: float = param(
        0.0,
        unit="A",
        lo=0.0,
        hi=2.0,
        source="seed Ch. 5.4 ride mode: 0 A = MR off, the damper controller's 'soft' fail-safe; applied to all "
        "four channels while the driver is not OK (a single soft corner would be asymmetric)",
    )
    heartbeat_period_s: float = param(
        0.02,
        unit="s",
        lo=0.001,
        hi=0.05,
        source="assumption: the command frame is re-sent at least this often; below the board's own command "
        "timeout (40 ms, the DBC's BoardCommandTimeout; checked when the DBC is loaded), so a heartbeat may be "
        "lost before the board drops to its safe current",
    )
    command_timeout_s: float = param(
        0.035,
        unit="s",
        lo=0.005,
        hi=1.0,
        source="assumption: no control/damper_current for 3 control periods (100 Hz, seed Ch. 4.4.1) plus "
        "margin, as the damper controller's watchdog (35 ms): the damper controller is gone (while it runs "
        "it commands every period, its fail-safe included), so the driver commands the fail-safe itself, "
        "within 50 ms of the last command with its 5 ms poll",
    )
    board_timeout_s: float = param(
        0.05,
        unit="s",
        lo=0.005,
        hi=1.0,
        source="assumption: 5 status periods (10 ms, DBC) without any frame from the board = board missing",
    )
    feedback_timeout_s: float = param(
        0.05,
        unit="s",
        lo=0.005,
        hi=1.0,
        source="assumption: 5 status periods without a valid frame of each status message = feedback stale",
    )
    recovery_hold_s: float = param(
        0.1,
        unit="s",
        lo=0.0,
        hi=10.0,
        source="assumption: every cause must stay clear this long (10 status periods) before the driver "
        "leaves the fail-safe, so an intermittent fault cannot toggle the dampers at the status rate",
    )
    bus: CanBusParams = group(CanBusParams)

    def validate(self) -> None:
        if not self.heartbeat_period_s < self.command_timeout_s:
            raise ConfigError(
                f"key 'heartbeat_period_s': value {self.heartbeat_period_s!r} is not below command_timeout_s = "
                f"{self.command_timeout_s!r}; expected heartbeat_period_s < command_timeout_s [s]"
            )


@dataclass(frozen=True)
class DriverLinks(Params):
    """What the node needs of the rest of the graph (``graph.*`` parameters)."""

    vehicle_file: str = param(
        "vehicle.yaml",
        unit="",
        source="config/vehicle.yaml: the MR damper's ratings (mr_damper: 2 A, 5 -> 7 ohm, 12 V)",
        description="vehicle parameter file (section /vehicle_simulator)",
    )
    poll_period_s: float = param(
        0.005,
        unit="s",
        lo=0.0005,
        hi=0.05,
        source="assumption: the bus is read this often (half the 10 ms status period, DBC), so feedback is "
        "at most 5 ms old when published and a timeout is seen within 5 ms",
    )
    status_rate_hz: float = param(10.0, unit="Hz", lo=0.1, hi=1000.0, source="assumption: /diagnostics rate")
    bus_retry_period_s: float = param(
        1.0,
        unit="s",
        lo=0.1,
        hi=60.0,
        source="assumption: a CAN bus that cannot be opened (link not up yet at boot) is tried again this often; "
        "meanwhile the driver reports BUS_OFF",
    )


@dataclass(frozen=True)
class DamperDriverNodeParams(DamperDriverParams):
    """The ``/damper_driver`` node: the core's parameters plus ``graph.*``."""

    graph: DriverLinks = group(DriverLinks)
