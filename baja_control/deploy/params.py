"""The settings of the car's systemd units (``config/systemd/deploy.yaml``), typed and checked.

The file holds the unit settings (:class:`DeployParams`) and ``can_interfaces``, a list of
the SocketCAN interfaces the unit brings up (:class:`CanInterfaceParams` each);
:func:`load_deployment` reads both into a :class:`Deployment`. Every value that reaches a
unit file is checked as hostile input (:mod:`baja_control.deploy.unit_values`).
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from baja_control.deploy.unit_values import check_name, check_path
from baja_control.errors import ConfigError, ConfigTypeError, brief
from baja_control.params import Params, param
from baja_control.safe_yaml import load_file

DISCOVERY_RANGES = ("LOCALHOST", "SUBNET", "OFF", "SYSTEM_DEFAULT")
#: A Linux interface name (IFNAMSIZ - 1 characters) of the plain alphabet; no '/' or ':' (alias).
_IFACE = re.compile(r"^[A-Za-z0-9_.-]{1,15}\Z")
_IFACE_WHAT = "an interface name of 1 to 15 letters, digits, '_', '.', '-'"
#: Directories of the system, never the service's own: the unit makes state_dir and log_dir
#: root's with mode 0755 and rotation works below them (log_dir /opt would rotate /opt/ros).
SYSTEM_DIRS = frozenset(
    "/ /bin /boot /dev /etc /home /lib /lib64 /media /mnt /opt /proc /root /run /sbin /srv /sys /tmp /usr "
    "/usr/lib /usr/local /usr/share /var /var/cache /var/lib /var/log /var/opt /var/spool /var/tmp".split()
)


@dataclass(frozen=True)
class CanInterfaceParams(Params):
    """One SocketCAN interface the unit configures and brings up before the stack."""

    name: str = param("can0", unit="", source="config/can.yaml: the damper driver's bus.channel")
    bitrate: int = param(
        500000,
        unit="bit/s",
        lo=10000,
        hi=1000000,
        source="config/can/damper_driver.dbc assumption: the board at 500 kbit/s (classic CAN: at most 1 Mbit/s)",
    )
    restart_ms: int = param(
        100,
        unit="ms",
        lo=1,
        hi=60000,
        source="assumption: a controller in bus-off rejoins after 100 ms (0, no automatic restart, would make a "
        "bus-off permanent); the board's own 40 ms timeout (DBC) holds its fail-safe meanwhile",
    )
    berr_reporting: bool = param(
        True, unit="", source="assumption: bus errors reported as error frames, so the driver can count them"
    )

    def validate(self) -> None:
        check_name("key 'name'", self.name, _IFACE, _IFACE_WHAT)


#: The car's buses (config/can.yaml): the damper board on can0, the sensor logger on can1.
CAR_CAN_INTERFACES = (
    CanInterfaceParams(name="can0", bitrate=500000),
    CanInterfaceParams(name="can1", bitrate=1000000),
)


@dataclass(frozen=True)
class DeployParams(Params):
    ros_domain_id: int = param(
        0,
        unit="1",
        lo=0,
        hi=101,
        source="assumption: one car per network, ROS default domain; 0..101 are safe on Linux (REP-2005 port ranges)",
    )
    discovery_range: str = param(
        "LOCALHOST",
        unit="",
        choices=DISCOVERY_RANGES,
        source="every node on the vehicle computer; SUBNET for a second computer",
    )
    rt_priority: int = param(
        50,
        unit="1",
        lo=1,
        hi=98,
        source="docs/hardware.md measured budget (control stack at SCHED_FIFO 50): the unit's LimitRTPRIO, the "
        "cap of every car-graph process's realtime.priority (config/car/car_graph.yaml)",
    )
    cpu_affinity: tuple[int, ...] = param(
        (),
        unit="",
        lo=0,
        hi=1023,
        source="user choice: the unit's CPUAffinity, the CPUs of its processes that do not pin themselves (launch, "
        "supervisor, recorder); a SCHED_FIFO process's realtime.cpus (car_graph.yaml) may lie outside it and "
        "must be online; empty = all",
    )
    state_dir: str = param("/var/lib/baja", unit="", source="FHS: variable state of the service")
    log_dir: str = param("/var/log/baja", unit="", source="FHS: the service's logs")
    dds_profile: str = param(
        "config/dds/fastdds_shm.xml",
        unit="",
        source="the shipped Fast DDS profile, relative to the installed share/baja",
    )
    bag_budget_bytes: int = param(20_000_000_000, unit="B", lo=1, hi=2**62, source="assumption: 20 GB of a 32 GB card")
    bag_budget_count: int = param(200, unit="1", lo=1, hi=100000, source="assumption: 200 runs")
    log_budget_bytes: int = param(500_000_000, unit="B", lo=1, hi=2**62, source="assumption: 500 MB")
    log_max_age_s: float = param(2592000.0, unit="s", lo=0.0, hi=3.2e8, source="assumption: 30 days")

    def validate(self) -> None:
        for key in ("state_dir", "log_dir"):
            value = check_path(f"key '{key}'", getattr(self, key))
            if os.path.normpath(value) in SYSTEM_DIRS:
                raise ConfigError(
                    f"key '{key}': value '{value}' is a directory of the system; expected one of the service's "
                    "own (e.g. /var/lib/baja, /var/log/baja)"
                )
        check_path("key 'dds_profile'", self.dds_profile, relative=True)

    @property
    def numba_cache_dir(self) -> Path:
        return Path(self.state_dir) / "numba"

    @property
    def bag_dir(self) -> Path:
        return Path(self.state_dir) / "bags"

    @property
    def ros_log_dir(self) -> Path:
        return Path(self.log_dir) / "ros"


@dataclass(frozen=True)
class Deployment:
    """Everything deploy.yaml holds: the unit settings and the CAN interfaces to bring up."""

    settings: DeployParams = field(default_factory=DeployParams)
    can_interfaces: tuple[CanInterfaceParams, ...] = CAR_CAN_INTERFACES

    def __post_init__(self) -> None:
        names = [c.name for c in self.can_interfaces]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ConfigError(f"key 'can_interfaces': {twice} listed more than once; expected each interface once")


def _can_interfaces(value: Any, origin: str) -> tuple[CanInterfaceParams, ...]:
    where = f"{origin}: key 'can_interfaces'"
    if not isinstance(value, list):
        raise ConfigTypeError(
            f"{where}: value {brief(value)} is not a list; expected a list of "
            "{name, bitrate, restart_ms, berr_reporting} mappings ([] = none)"
        )
    out = []
    for i, item in enumerate(value):
        if not isinstance(item, Mapping):
            raise ConfigTypeError(
                f"{where}[{i}]: value {brief(item)} is not a mapping; expected {{name, bitrate, ...}}"
            )
        if "name" not in item:
            raise ConfigError(f"{where}[{i}]: no 'name'; expected the interface name (e.g. can0)")
        check_name(f"{origin}: key 'can_interfaces[{i}].name'", item["name"], _IFACE, _IFACE_WHAT)
        out.append(CanInterfaceParams.from_mapping(item, origin, prefix=f"can_interfaces[{i}]."))
    return tuple(out)


def deployment_from_mapping(document: Any, origin: str) -> Deployment:
    """A Deployment from a parsed deploy.yaml; ConfigError naming ``origin`` and the key."""
    if document is None:
        document = {}
    if not isinstance(document, dict):
        raise ConfigError(f"{origin}: expected a mapping of deploy settings, got {type(document).__name__}")
    rest = dict(document)
    if "can_interface" in rest or "can_bitrate" in rest:
        raise ConfigError(
            f"{origin}: keys 'can_interface'/'can_bitrate' are replaced by 'can_interfaces', a list of "
            "{name, bitrate, restart_ms, berr_reporting}; expected that list"
        )
    if "control_cpus" in rest:
        raise ConfigError(
            f"{origin}: key 'control_cpus' is not a deploy setting; the CPUs of each car-side process are its "
            "realtime.cpus in config/car/car_graph.yaml (expected that key removed here)"
        )
    can = _can_interfaces(rest.pop("can_interfaces"), origin) if "can_interfaces" in rest else CAR_CAN_INTERFACES
    settings = DeployParams.from_mapping(rest, origin=origin)
    try:
        return Deployment(settings, can)
    except ConfigError as exc:
        raise ConfigError(f"{origin}: {exc}") from None


def load_deployment(path: str | Path) -> Deployment:
    """The Deployment of a deploy.yaml; ConfigError naming the file and key."""
    path = Path(path)
    return deployment_from_mapping(load_file(path, "deploy settings"), str(path))


def load_deploy_params(path: str | Path) -> DeployParams:
    """The unit settings of a deploy.yaml (its CAN interfaces checked too)."""
    return load_deployment(path).settings
