"""Render the car's systemd units from the templates in ``config/systemd/*.in``.

A template names each setting as ``@name@``; every one must have a value and every value
must be used (a typo in either fails here, not at boot). The values come from
:class:`DeployParams`, the colcon install prefix and the service user. Rendering is pure:
:mod:`baja_control.deploy.owned` writes the result.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from baja_control.deploy.params import CanInterfaceParams, Deployment
from baja_control.deploy.unit_values import check_name, check_path, environment, exec_word
from baja_control.errors import ConfigError
from baja_control.params.paths import resolve_config

#: unit file name -> template (under config/)
TEMPLATES: dict[str, str] = {
    "baja-vehicle.service": "systemd/baja-vehicle.service.in",
    "baja-rotate.service": "systemd/baja-rotate.service.in",
    "baja-rotate.timer": "systemd/baja-rotate.timer.in",
}
_PLACEHOLDER = re.compile(r"@([a-z_]+)@")
_USER = re.compile(r"^[a-z_][a-z0-9_-]{0,31}\Z")  # useradd's portable names
IP = "/sbin/ip"


@dataclass(frozen=True)
class Install:
    """Where the software is and who runs it."""

    prefix: Path  # the colcon install base (holds setup.bash and baja/)
    user: str
    group: str
    config: Path  # the deploy settings file the units read (rotation)

    @property
    def setup(self) -> Path:
        return self.prefix / "setup.bash"

    @property
    def share(self) -> Path:
        return self.prefix / "baja" / "share" / "baja"

    @property
    def lib(self) -> Path:
        return self.prefix / "baja" / "lib" / "baja"


def check_install(install: Install) -> None:
    """ConfigError naming the option whose value cannot work (or could inject into a unit)."""
    for name, value in (("--user", install.user), ("--group", install.group)):
        check_name(name, value, _USER, "a user/group name [a-z_][a-z0-9_-]* (at most 32 characters)")
    for option, path in (("--prefix", install.prefix), ("--config", install.config)):
        check_path(option, str(path))
    if not install.setup.is_file():
        raise ConfigError(
            f"--prefix: '{install.prefix}' has no setup.bash; expected a colcon install directory "
            "(e.g. ~/baja_ws/install)"
        )


def can_lines(interfaces: tuple[CanInterfaceParams, ...]) -> str:
    """The ExecStartPre lines (as root) that bring every interface down, configure it and bring it up.

    Down first: the kernel refuses a new bit timing on a link that is up (EBUSY), so a link left
    up by an earlier start would keep whatever rate it had.
    """
    lines = []
    for can in interfaces:
        name = exec_word(can.name)
        berr = "on" if can.berr_reporting else "off"
        timing = f"bitrate {can.bitrate} restart-ms {can.restart_ms} berr-reporting {berr}"
        lines += [
            f"ExecStartPre=+{IP} link set {name} down",
            f"ExecStartPre=+{IP} link set {name} type can {timing}",
            f"ExecStartPre=+{IP} link set {name} up",
        ]
    return "\n".join(lines) or "# no CAN interface (can_interfaces empty)"


def values(deployment: Deployment, install: Install) -> dict[str, str]:
    """Placeholder -> text. Paths and names are checked (DeployParams, check_install) and quoted."""
    params = deployment.settings
    check_install(install)
    affinity = " ".join(str(c) for c in params.cpu_affinity)
    word = exec_word
    return {
        "user": install.user,
        "group": install.group,
        "setup": word(str(install.setup)),
        "lib": word(str(install.lib)),
        "config": word(str(install.config)),
        "rt_priority": str(params.rt_priority),
        "cpu_affinity_line": f"CPUAffinity={affinity}" if affinity else "# CPUAffinity: all CPUs (cpu_affinity empty)",
        "ros_domain_id": str(params.ros_domain_id),
        "discovery_range": params.discovery_range,
        "env_dds_profile": environment("FASTRTPS_DEFAULT_PROFILES_FILE", str(install.share / params.dds_profile)),
        "env_numba_cache_dir": environment("NUMBA_CACHE_DIR", str(params.numba_cache_dir)),
        "env_ros_log_dir": environment("ROS_LOG_DIR", str(params.ros_log_dir)),
        "state_dir": word(params.state_dir),
        "log_dir": word(params.log_dir),
        "numba_cache_dir": word(str(params.numba_cache_dir)),
        "ros_log_dir": word(str(params.ros_log_dir)),
        "bag_dir": word(str(params.bag_dir)),
        "can_lines": can_lines(deployment.can_interfaces),
    }


def render(template: str, table: dict[str, str], origin: str) -> str:
    """``template`` with every ``@name@`` replaced; ConfigError for an unknown name."""
    unknown = sorted(set(_PLACEHOLDER.findall(template)) - set(table))
    if unknown:
        raise ConfigError(f"{origin}: placeholders {unknown} have no value; expected only {sorted(table)}")
    for name, value in table.items():
        if "\n" in value and not name.endswith("_lines"):
            raise ConfigError(f"{origin}: value of @{name}@ spans lines: {shlex.quote(value)}")
    return _PLACEHOLDER.sub(lambda m: table[m.group(1)], template)


def render_units(deployment: Deployment, install: Install) -> dict[str, str]:
    """Unit file name -> text, for every template."""
    table = values(deployment, install)
    out: dict[str, str] = {}
    used: set[str] = set()
    for name, rel in TEMPLATES.items():
        path = resolve_config(rel, "template")
        text = path.read_text(encoding="utf-8")
        used |= set(_PLACEHOLDER.findall(text))
        out[name] = render(text, table, str(path))
    unused = sorted(set(table) - used)
    if unused:
        raise ConfigError(f"config/systemd templates: values {unused} are used by no template")
    return out
