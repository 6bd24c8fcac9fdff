"""Open the CAN bus the driver parameters name (python-can), with a one-line error."""

from __future__ import annotations

from typing import Any

from baja_control.drivers.params import CanBusParams
from baja_control.errors import ConfigError


def open_bus(params: CanBusParams, interface: str | None = None) -> Any:
    """``can.Bus`` on ``params.interface`` (or ``interface``) / ``params.channel``; ConfigError
    naming both if it cannot be opened (no such interface, SocketCAN link down, no permission)."""
    import can

    interface = interface or params.interface
    try:
        if interface == "socketcand":  # CAN over loopback TCP (no receive_own_messages there)
            import logging

            # python-can logs a warning per TCP segment that splits a frame: not an event here
            logging.getLogger("can.interfaces.socketcand.socketcand").setLevel(logging.ERROR)
            return can.Bus(interface=interface, channel=params.channel, host=params.host, port=params.port)
        return can.Bus(interface=interface, channel=params.channel, receive_own_messages=False)
    except (can.CanError, OSError, ValueError, ImportError) as exc:
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise ConfigError(
            f"parameters 'bus.interface' = {interface!r}, 'bus.channel' = {params.channel!r}: "
            f"cannot open the CAN bus: {first}"
        ) from None


def open_or_report(params: CanBusParams, interface: str | None, retry_period_s: float, logger: Any) -> tuple[Any, str]:
    """(bus, "") if the bus opens, else (None, the one-line reason); the reason is logged on
    ``logger`` (an rclpy logger) at most every 10 s while the caller retries every
    ``retry_period_s``."""
    try:
        return open_bus(params, interface), ""
    except ConfigError as exc:
        logger.error(f"{exc}; retrying every {retry_period_s} s", throttle_duration_sec=10.0)
        return None, str(exc)
