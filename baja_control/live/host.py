"""The address the live view's WebSocket server listens on: valid, and loopback or not."""

from __future__ import annotations

import ipaddress
import re

from baja_control.errors import ConfigError

#: Names that resolve to the loopback interface on every host (RFC 6761).
LOOPBACK_NAMES = ("localhost",)
_LABEL = r"[A-Za-z0-9](?:[A-Za-z0-9-]{0,61}[A-Za-z0-9])?"
_HOSTNAME = re.compile(rf"^{_LABEL}(?:\.{_LABEL})*\.?$")


def is_loopback_host(host: str, where: str = "host") -> bool:
    """True when ``host`` (an IP address or a host name) is loopback only; False when the server
    may be reachable from the network (any other address, a wildcard, a name other than
    ``localhost``). ConfigError naming ``where`` for a value that is neither an address nor a
    host name."""
    text = host.strip()
    if not text or text != host:
        raise ConfigError(
            f"parameter '{where}': value {host!r} is not an address; expected an IP address or "
            "a host name without spaces, e.g. '127.0.0.1'"
        )
    try:
        return ipaddress.ip_address(text).is_loopback
    except ValueError:
        pass
    if len(text) > 253 or not _HOSTNAME.match(text):
        raise ConfigError(
            f"parameter '{where}': value {host!r} is neither an IP address nor a host name; "
            "expected e.g. '127.0.0.1' (loopback only) or '0.0.0.0' (every interface)"
        )
    return text.lower().rstrip(".") in LOOPBACK_NAMES


def network_warning(host: str, port: int) -> str:
    """The warning a non-loopback address gets: who can reach the view."""
    return (
        f"live view listening on {host}:{port}, not loopback: anyone on the car's network can connect "
        "and see every topic (no authentication); use the default host 127.0.0.1 and an SSH tunnel "
        "from the pit instead"
    )
