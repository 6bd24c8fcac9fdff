"""Where ROS 2 discovery may look: this machine unless the user names a range.

rcl reads ``ROS_AUTOMATIC_DISCOVERY_RANGE``; a variable that is set but empty is not a
range, and rcl then falls back to its default (multicast discovery on every network the
machine is on). Every place that sets the project's default (the tests, the process
helpers, the launch files) uses :func:`env_default`, so an empty value counts as unset.
"""

from __future__ import annotations

from collections.abc import Mapping, MutableMapping

from baja_control.errors import ConfigError, brief

KEY = "ROS_AUTOMATIC_DISCOVERY_RANGE"
#: The range used unless the user names one (on the vehicle, SUBNET may be legitimate).
DEFAULT_RANGE = "LOCALHOST"


def env_default(env: MutableMapping[str, str], key: str, value: str) -> str:
    """Set ``env[key] = value`` unless it holds a non-blank value; return what it holds."""
    if not env.get(key, "").strip():
        env[key] = value
    return env[key]


def discovery_range(environ: Mapping[str, str]) -> str:
    """The discovery range to run with: the user's, or LOCALHOST when unset or blank."""
    return environ.get(KEY, "").strip() or DEFAULT_RANGE


DOMAIN_ID_KEY = "ROS_DOMAIN_ID"
#: Largest ROS_DOMAIN_ID the middleware can map to UDP ports: Fast DDS (and the ROS 2
#: domain-id guide) use port 7400 + 250 x id + offsets, which passes 65535 above 232.
MAX_DOMAIN_ID = 232


def check_domain_id(environ: Mapping[str, str]) -> None:
    """ConfigError naming ``ROS_DOMAIN_ID`` unless it is blank or an integer 0..232."""
    text = environ.get(DOMAIN_ID_KEY, "").strip()
    if not text:
        return
    if not (text.isascii() and text.isdigit() and int(text) <= MAX_DOMAIN_ID):
        raise ConfigError(
            f"{DOMAIN_ID_KEY} = {brief(text)}; expected an integer 0..{MAX_DOMAIN_ID} "
            "(above it the middleware's ports would pass 65535)"
        )
