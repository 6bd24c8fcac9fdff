"""Typed parameters of the sensor bridge over CAN (``/daq_bridge``).

Frame layout, scaling, channel ranges and the logger's period are the DBC's
(``config/can/daq_logger.dbc``); these are the receiver's rules. Times are on the
bridge's clock (ROS time of the node: the stamps it publishes are on it).
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.drivers.params import CanBusParams
from baja_control.params import Params, group, param


@dataclass(frozen=True)
class DaqBusParams(CanBusParams):
    """Which CAN bus the bridge opens (python-can ``Bus(interface=..., channel=...)``)."""

    channel: str = param(
        "can1",
        unit="",
        source="assumption: the logger on its own CAN port at 1 Mbit/s "
        "(config/can/daq_logger.dbc: 13 frames per 10 ms, ~16 % load)",
    )


@dataclass(frozen=True)
class DaqBridgeParams(Params):
    """The decoder core (:class:`baja_control.drivers.daq_decoder.DaqDecoder`)."""

    dbc_file: str = param(
        "can/daq_logger.dbc", unit="", source="config/can/daq_logger.dbc: the logger's frames (the project's design)"
    )
    cycle_timeout_s: float = param(
        0.02,
        unit="s",
        lo=0.0005,
        hi=0.1,
        source="assumption: a cycle still missing frames 2 logger periods (10 ms, DBC) after its first frame is "
        "incomplete (a logger that stopped mid-cycle); the 13 frames take ~1.7 ms at 1 Mbit/s, and the next "
        "cycle's first frame closes an incomplete cycle sooner. Longer than a period, so a sender's pause "
        "between the frames of one cycle does not split it",
    )
    stale_timeout_s: float = param(
        0.05,
        unit="s",
        lo=0.005,
        hi=5.0,
        source="assumption: 5 logger periods without a complete sample = the logger's data are stale "
        "(/diagnostics ERROR; the damper controller's own watchdog commands the fail-safe at 35 ms)",
    )
    rate_tolerance_s: float = param(
        0.002,
        unit="s",
        lo=0.0,
        hi=0.01,
        source="assumption: consecutive samples' logger timestamps differ by the counter's cycles x the DBC "
        "period within 2 ms (20 % of 10 ms); beyond it a timing error is counted",
    )
    max_clock_drift: float = param(
        1.0e-3,
        unit="s/s",
        lo=0.0,
        hi=0.1,
        source="assumption: the logger's clock and the vehicle computer's differ in rate by at most 1000 ppm "
        "(crystals ~50 ppm, NTP slews up to 500 ppm): the offset may grow this fast",
    )
    max_stamp_lag_s: float = param(
        0.05,
        unit="s",
        lo=0.001,
        hi=10.0,
        source="assumption: frames delivered more than this beyond the smallest delay seen, for "
        "resync_cycles cycles in a row, mean the clocks stepped: the offset is measured again",
    )
    resync_cycles: int = param(
        10,
        unit="1",
        lo=1,
        hi=10000,
        source="assumption: 10 cycles (100 ms) in a row late; one late delivery (a "
        "scheduling pause) does not move the offset",
    )
    bus: DaqBusParams = group(DaqBusParams)


@dataclass(frozen=True)
class DaqBridgeLinks(Params):
    """What the node needs of the rest of the graph (``graph.*`` parameters)."""

    output: str = param(
        "daq",
        unit="",
        choices=("daq", "per_sensor"),
        source="daq: one sensors/daq message per sample (the controllers' default input); "
        "per_sensor: sensors/suspension + sensors/accelerometers + imu/data + gyro/data + "
        "sensors/extra (graph.sensor_input per_sensor)",
    )
    status_rate_hz: float = param(10.0, unit="Hz", lo=0.1, hi=1000.0, source="assumption: /diagnostics rate")
    bus_retry_period_s: float = param(
        1.0,
        unit="s",
        lo=0.1,
        hi=60.0,
        source="assumption: a CAN bus that cannot be opened (link not up yet at boot) is tried again this often",
    )


@dataclass(frozen=True)
class DaqBridgeNodeParams(DaqBridgeParams):
    """The ``/daq_bridge`` node: the core's parameters plus ``graph.*``."""

    graph: DaqBridgeLinks = group(DaqBridgeLinks)
