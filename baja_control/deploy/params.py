"""The settings of the car's systemd units (``config/systemd/deploy.yaml``), typed and checked."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from baja_control.errors import ConfigError
from baja_control.params import Params, param
from baja_control.safe_yaml import load_file

DISCOVERY_RANGES = ("LOCALHOST", "SUBNET", "OFF", "SYSTEM_DEFAULT")
_IFACE = re.compile(r"^[A-Za-z0-9_.-]{0,15}$")  # Linux IFNAMSIZ - 1; empty = none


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
        50, unit="1", lo=1, hi=98, source="docs/hardware.md measured budget (control stack at SCHED_FIFO 50)"
    )
    cpu_affinity: tuple[int, ...] = param(
        (), unit="", lo=0, hi=1023, source="user choice: CPUs of every process of the unit; empty = all"
    )
    control_cpus: tuple[int, ...] = param(
        (), unit="", lo=0, hi=1023, source="user choice: CPUs of the control stack alone; empty = the unit's"
    )
    state_dir: str = param("/var/lib/baja", unit="", source="FHS: variable state of the service")
    log_dir: str = param("/var/log/baja", unit="", source="FHS: the service's logs")
    dds_profile: str = param(
        "config/dds/fastdds_shm.xml",
        unit="",
        source="the shipped Fast DDS profile, relative to the installed share/baja",
    )
    can_interface: str = param("can0", unit="", source="SocketCAN interface of the damper driver; empty = none")
    can_bitrate: int = param(
        500000, unit="bit/s", lo=10000, hi=1000000, source="config/can/damper_driver.dbc assumption: 500 kbit/s"
    )
    bag_budget_bytes: int = param(20_000_000_000, unit="B", lo=1, hi=2**62, source="assumption: 20 GB of a 32 GB card")
    bag_budget_count: int = param(200, unit="1", lo=1, hi=100000, source="assumption: 200 runs")
    log_budget_bytes: int = param(500_000_000, unit="B", lo=1, hi=2**62, source="assumption: 500 MB")
    log_max_age_s: float = param(2592000.0, unit="s", lo=0.0, hi=3.2e8, source="assumption: 30 days")

    def __post_init__(self) -> None:
        super().__post_init__()
        for key in ("state_dir", "log_dir"):
            value = getattr(self, key)
            if not Path(value).is_absolute():
                raise ConfigError(f"deploy.{key}: '{value}' is relative; expected an absolute path")
        if Path(self.dds_profile).is_absolute() or ".." in Path(self.dds_profile).parts:
            raise ConfigError(f"deploy.dds_profile: '{self.dds_profile}'; expected a path inside share/baja")
        if not _IFACE.match(self.can_interface):
            raise ConfigError(
                f"deploy.can_interface: '{self.can_interface}'; expected an interface name "
                "(up to 15 letters, digits, '_', '.', '-') or empty"
            )

    @property
    def numba_cache_dir(self) -> Path:
        return Path(self.state_dir) / "numba"

    @property
    def bag_dir(self) -> Path:
        return Path(self.state_dir) / "bags"

    @property
    def ros_log_dir(self) -> Path:
        return Path(self.log_dir) / "ros"


def load_deploy_params(path: str | Path) -> DeployParams:
    """DeployParams from a plain YAML mapping; ConfigError naming the file and key."""
    path = Path(path)
    document = load_file(path, "deploy settings")
    if document is None:
        document = {}
    if not isinstance(document, dict):
        raise ConfigError(f"{path}: expected a mapping of deploy settings, got {type(document).__name__}")
    params = DeployParams.from_mapping(document, origin=str(path))
    assert isinstance(params, DeployParams)  # from_mapping returns cls
    return params
