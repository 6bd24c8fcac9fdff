"""Where ROS 2 discovery may look: this machine unless the user names a range.

rcl reads ``ROS_AUTOMATIC_DISCOVERY_RANGE``; a variable that is set but empty is not a
range, and rcl then falls back to its default (multicast discovery on every network the
machine is on). Every place that sets the project's default (the tests, the process
helpers, the launch files) uses :func:`env_default`, so an empty value counts as unset.
"""

from __future__ import annotations

from collections.abc import Mapping, MutableMapping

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
