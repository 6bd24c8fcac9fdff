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

from baja_control.deploy.params import DeployParams
from baja_control.errors import ConfigError
from baja_control.params.paths import resolve_config

#: unit file name -> template (under config/)
TEMPLATES: dict[str, str] = {
    "baja-vehicle.service": "systemd/baja-vehicle.service.in",
    "baja-rotate.service": "systemd/baja-rotate.service.in",
    "baja-rotate.timer": "systemd/baja-rotate.timer.in",
}
_PLACEHOLDER = re.compile(r"@([a-z_]+)@")
_USER = re.compile(r"^[a-z_][a-z0-9_-]{0,31}$")  # useradd's portable names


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
    """ConfigError naming the option whose value cannot work."""
    for name, value in (("--user", install.user), ("--group", install.group)):
        if not _USER.match(value):
            raise ConfigError(f"{name}: '{value}' is not a user/group name; expected [a-z_][a-z0-9_-]*")
    for option, path in (("--prefix", install.prefix), ("--config", install.config)):
        if not path.is_absolute():
            raise ConfigError(f"{option}: '{path}' is relative; expected an absolute path (systemd has no cwd)")
    if not install.setup.is_file():
        raise ConfigError(
            f"--prefix: '{install.prefix}' has no setup.bash; expected a colcon install directory "
            "(e.g. ~/baja_ws/install)"
        )
    for path in (install.prefix, install.config):
        if re.search(r"[\s'\"\\$%]", str(path)):
            raise ConfigError(
                f"'{path}': spaces, quotes, '$', '%' or backslashes in a path the units run; expected a plain path"
            )


def control_prefix(params: DeployParams) -> str:
    """The launch prefix of the control stack: SCHED_FIFO, pinned when control_cpus is set."""
    words = ["chrt", "-f", str(params.rt_priority)]
    if params.control_cpus:
        words += ["taskset", "-c", ",".join(str(c) for c in params.control_cpus)]
    return " ".join(words)


def values(params: DeployParams, install: Install) -> dict[str, str]:
    can = ""
    if params.can_interface:
        # The bit rate cannot change while the link is up ('-': a link already up keeps its rate).
        can = (
            f"ExecStartPre=+-/sbin/ip link set {params.can_interface} type can bitrate {params.can_bitrate}\n"
            f"ExecStartPre=+/sbin/ip link set {params.can_interface} up"
        )
    affinity = " ".join(str(c) for c in params.cpu_affinity)
    return {
        "user": install.user,
        "group": install.group,
        "setup": str(install.setup),
        "lib": str(install.lib),
        "config": str(install.config),
        "rt_priority": str(params.rt_priority),
        "cpu_affinity_line": f"CPUAffinity={affinity}" if affinity else "# CPUAffinity: all CPUs (cpu_affinity empty)",
        "ros_domain_id": str(params.ros_domain_id),
        "discovery_range": params.discovery_range,
        "dds_profile": str(install.share / params.dds_profile),
        "numba_cache_dir": str(params.numba_cache_dir),
        "ros_log_dir": str(params.ros_log_dir),
        "bag_dir": str(params.bag_dir),
        "can_lines": can or "# no CAN interface (can_interface empty)",
        "control_prefix": control_prefix(params),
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


def render_units(params: DeployParams, install: Install) -> dict[str, str]:
    """Unit file name -> text, for every template."""
    table = values(params, install)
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
