"""The rendered systemd units carry every directive the car needs, from deploy.yaml, and
baja-deploy writes only units it wrote."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

from baja_control.deploy import owned
from baja_control.deploy.cli import main
from baja_control.deploy.params import DeployParams, load_deploy_params
from baja_control.deploy.units import Install, render_units
from baja_control.errors import ConfigError

REPO = Path(__file__).resolve().parents[3]


def directives(text: str) -> list[tuple[str, str, str]]:
    """(section, key, value) in order; systemd allows a key more than once."""
    out, section = [], ""
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith(("#", ";")):
            continue
        if line.startswith("["):
            section = line.strip("[]")
            continue
        key, _, value = line.partition("=")
        out.append((section, key, value))
    return out


def values_of(text: str, key: str) -> list[str]:
    return [v for _, k, v in directives(text) if k == key]


def unescape(value: str) -> str:
    """What systemd passes on: '$$' -> '$', '%%' -> '%'."""
    return value.replace("$$", "$").replace("%%", "%")


@pytest.fixture
def prefix(tmp_path: Path) -> Path:
    p = tmp_path / "install"
    (p / "baja" / "share" / "baja" / "config" / "dds").mkdir(parents=True)
    (p / "setup.bash").write_text("# colcon\n")
    return p


@pytest.fixture
def settings(tmp_path: Path) -> Path:
    doc = yaml.safe_load((REPO / "config" / "systemd" / "deploy.yaml").read_text())
    doc.update(
        ros_domain_id=17,
        rt_priority=47,
        cpu_affinity=[0, 2],
        control_cpus=[3],
        state_dir="/srv/baja",
        discovery_range="SUBNET",
    )
    path = tmp_path / "deploy.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def rendered(settings: Path, prefix: Path) -> dict[str, str]:
    return render_units(load_deploy_params(settings), Install(prefix, "pilot", "car", settings))


def test_the_vehicle_unit_has_every_directive(settings: Path, prefix: Path) -> None:
    unit = rendered(settings, prefix)["baja-vehicle.service"]
    assert not re.search(r"@[a-z_]+@", unit)
    assert values_of(unit, "User") == ["pilot"] and values_of(unit, "Group") == ["car"]
    assert values_of(unit, "LimitMEMLOCK") == ["infinity"]
    assert values_of(unit, "LimitRTPRIO") == ["47"]
    assert values_of(unit, "CPUAffinity") == ["0 2"]
    env = dict(v.split("=", 1) for v in values_of(unit, "Environment"))
    assert env["ROS_DOMAIN_ID"] == "17"
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(prefix / "baja/share/baja/config/dds/fastdds_shm.xml")
    assert env["RMW_IMPLEMENTATION"] == "rmw_fastrtps_cpp"  # the profile is a Fast DDS one
    assert env["NUMBA_CACHE_DIR"] == "/srv/baja/numba" and env["ROS_LOG_DIR"] == "/var/log/baja/ros"
    assert values_of(unit, "KillSignal") == ["SIGINT"]  # the controller's fail-safe on stop
    assert values_of(unit, "WantedBy") == ["multi-user.target"]
    pre = values_of(unit, "ExecStartPre")
    assert pre[0].startswith("+/usr/bin/install -d -o pilot -g car ") and "/srv/baja/numba" in pre[0]
    assert "+-/sbin/ip link set can0 type can bitrate 500000" in pre and "+/sbin/ip link set can0 up" in pre
    assert any("baja-deploy prewarm --cache-dir /srv/baja/numba" in p for p in pre)
    assert any(f"baja-deploy rotate --config {settings}" in p for p in pre)


def test_the_launch_prefix_puts_only_the_control_stack_at_sched_fifo(settings: Path, prefix: Path) -> None:
    (start,) = values_of(rendered(settings, prefix)["baja-vehicle.service"], "ExecStart")
    argv = shlex.split(unescape(start))
    assert argv[:2] == ["/bin/bash", "-c"]
    script = argv[2]
    assert script.startswith(f"source {prefix}/setup.bash && exec ros2 launch ")
    launch = shlex.split(script.split("exec ", 1)[1])
    opts = dict(zip(launch[2:6:2], launch[3:6:2]))
    assert shlex.split(opts["--launch-prefix"]) == ["chrt", "-f", "47", "taskset", "-c", "3"]
    # launch applies the prefix to executables whose basename re.match-es the filter
    pattern = opts["--launch-prefix-filter"]
    assert re.match(pattern, "control_stack") and not re.match(pattern, "recorder")
    assert not re.match(pattern, "control_stack_other")
    assert launch[6:8] == ["baja", "baja_vehicle.launch.py"]
    assert launch[8].startswith("bag:=/srv/baja/bags/run_")
    assert script.endswith(" bag:=/srv/baja/bags/run_$(date -u +%Y%m%dT%H%M%SZ)")  # a new bag per start


def test_the_rotation_timer_and_service(settings: Path, prefix: Path) -> None:
    units = rendered(settings, prefix)
    assert values_of(units["baja-rotate.service"], "Type") == ["oneshot"]
    assert f"rotate --config {settings}" in values_of(units["baja-rotate.service"], "ExecStart")[0]
    assert values_of(units["baja-rotate.timer"], "OnUnitActiveSec") == ["1h"]
    assert values_of(units["baja-rotate.timer"], "WantedBy") == ["timers.target"]


def test_without_pinning_or_can_the_lines_are_left_out(tmp_path: Path, prefix: Path) -> None:
    path = tmp_path / "d.yaml"
    path.write_text("cpu_affinity: []\ncontrol_cpus: []\ncan_interface: ''\n")
    unit = render_units(load_deploy_params(path), Install(prefix, "pilot", "pilot", path))["baja-vehicle.service"]
    assert values_of(unit, "CPUAffinity") == [] and not any("ip link" in p for p in values_of(unit, "ExecStartPre"))
    assert '--launch-prefix "chrt -f 50"' in values_of(unit, "ExecStart")[0]


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="systemd-analyze not installed")
def test_systemd_analyze_verify_accepts_the_units(tmp_path: Path, prefix: Path) -> None:
    path = tmp_path / "d.yaml"
    # verify checks that every ExecStartPre program exists: keep the CAN lines where ip is
    path.write_text("{}\n" if Path("/sbin/ip").exists() else "can_interface: ''\n")
    units = render_units(load_deploy_params(path), Install(prefix, "root", "root", path))
    for name, text in units.items():
        (tmp_path / name).write_text(owned.marked(text))
    names = [f"./{n}" for n in units]
    ok = subprocess.run(["systemd-analyze", "verify", *names], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    # bash and install exist here; the prefix's baja-deploy is not executed by verify
    assert ok.returncode == 0 and "baja" not in ok.stderr, ok.stderr
    # control: a misspelt directive is reported
    (tmp_path / "broken.service").write_text(units["baja-rotate.service"].replace("Type=", "Tpye="))
    bad = subprocess.run(
        ["systemd-analyze", "verify", "./broken.service"], cwd=tmp_path, capture_output=True, text=True, timeout=60
    )
    assert "Tpye" in bad.stderr


def test_bad_settings_name_the_key(tmp_path: Path) -> None:
    for text, key in (
        ("rt_priority: 99\n", "rt_priority"),
        ("state_dir: var/lib\n", "state_dir"),
        ("discovery_range: WAN\n", "discovery_range"),
        ("can_interface: 'can 0'\n", "can_interface"),
        ("ros_domain_id: 300\n", "ros_domain_id"),
        ("bag_budget: 3\n", "bag_budget"),
    ):
        path = tmp_path / "d.yaml"
        path.write_text(text)
        with pytest.raises(ConfigError, match=key):
            load_deploy_params(path)
    assert DeployParams().rt_priority == 50


def install_args(settings: Path, prefix: Path, units: Path, *extra: str) -> list[str]:
    return [
        "systemd",
        "--config",
        str(settings),
        "--prefix",
        str(prefix),
        "--user",
        "pilot",
        "--unit-dir",
        str(units),
        *extra,
    ]


def test_install_writes_only_its_own_units(
    settings: Path, prefix: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    units = tmp_path / "units"
    assert main(install_args(settings, prefix, units, "--dry-run")) == 0
    assert not units.exists()  # dry run: nothing written
    assert "[Service]" in capsys.readouterr().out
    assert main(install_args(settings, prefix, units)) == 0
    vehicle = units / "baja-vehicle.service"
    assert owned.owner_state(vehicle) == "ours"
    assert main(install_args(settings, prefix, units)) == 0
    assert "unchanged" in capsys.readouterr().out
    # a hand edit is kept: refused without --force
    vehicle.write_text(vehicle.read_text() + "Nice=-5\n")
    assert main(install_args(settings, prefix, units)) == 2
    err = capsys.readouterr().err
    assert "edited" in err and str(vehicle) in err and len(err.strip().splitlines()) == 1
    assert vehicle.read_text().endswith("Nice=-5\n")
    # a unit someone else wrote is refused; nothing of the batch is written before the check
    timer = units / "baja-rotate.timer"
    timer.write_text("[Timer]\nOnCalendar=daily\n")
    assert main(install_args(settings, prefix, units)) == 2
    assert timer.read_text() == "[Timer]\nOnCalendar=daily\n"
    assert main(install_args(settings, prefix, units, "--force")) == 0
    assert owned.owner_state(timer) == "ours" and owned.owner_state(vehicle) == "ours"
    assert not list(units.glob(".*.tmp"))


def test_install_refuses_a_prefix_without_setup_bash(
    settings: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(install_args(settings, tmp_path, tmp_path / "u")) == 2
    assert "setup.bash" in capsys.readouterr().err
