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
from baja_control.deploy.params import DeployParams, load_deployment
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
        rt_priority=60,
        cpu_affinity=[0, 2],
        state_dir="/srv/baja",
        discovery_range="SUBNET",
    )
    path = tmp_path / "deploy.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def rendered(settings: Path, prefix: Path) -> dict[str, str]:
    return render_units(load_deployment(settings), Install(prefix, "pilot", "car", settings))


def test_the_vehicle_unit_has_every_directive(settings: Path, prefix: Path) -> None:
    unit = rendered(settings, prefix)["baja-vehicle.service"]
    assert not re.search(r"@[a-z_]+@", unit)
    assert values_of(unit, "User") == ["pilot"] and values_of(unit, "Group") == ["car"]
    assert values_of(unit, "LimitMEMLOCK") == ["infinity"]
    assert values_of(unit, "LimitRTPRIO") == ["60"]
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
    # the parents as root (the service user cannot plant a symlink in them), then its own directories
    assert pre[0] == "+/usr/bin/install -d -o root -g root -m 0755 /srv/baja /var/log/baja"
    assert pre[1].startswith("+/usr/bin/install -d -o pilot -g car ")
    assert pre[1].split()[-3:] == ["/srv/baja/numba", "/srv/baja/bags", "/var/log/baja/ros"]
    # every CAN interface of deploy.yaml (config/can.yaml: the board on can0, the logger on can1)
    for name, rate in (("can0", 500000), ("can1", 1000000)):
        i = pre.index(f"+/sbin/ip link set {name} down")
        assert pre[i + 1 : i + 3] == [
            f"+/sbin/ip link set {name} type can bitrate {rate} restart-ms 100 berr-reporting on",
            f"+/sbin/ip link set {name} up",
        ]
    scripts = [shlex.split(unescape(p.lstrip("-"))) for p in pre[8:]]
    assert scripts[0][-1] == "/srv/baja/numba" and "prewarm --cache-dir" in scripts[0][2]
    assert scripts[1][-1] == str(settings) and "rotate --config" in scripts[1][2]
    assert pre[9].startswith("-/bin/bash")  # a failed rotation does not keep the car from starting


def test_the_unit_restarts_the_stack_and_stops_it_with_one_sigint(settings: Path, prefix: Path) -> None:
    unit = rendered(settings, prefix)["baja-vehicle.service"]
    service = {k: v for s, k, v in directives(unit) if s == "Service"}
    assert service["Restart"] == "always"  # launch may end with 0 after a required node died
    assert service["KillMode"] == "mixed" and service["KillSignal"] == "SIGINT"
    # systemd's SIGKILL comes after launch's own SIGINT -> SIGTERM -> SIGKILL (5 s + 5 s)
    assert float(service["TimeoutStopSec"]) > 10.0
    assert float(service["RestartSec"]) > 0.0
    unit_section = {k: v for s, k, v in directives(unit) if s == "Unit"}
    assert unit_section["StartLimitIntervalSec"] == "0"  # never gives up on the car


def test_the_unit_starts_the_launch_file_without_a_prefix_of_its_own(settings: Path, prefix: Path) -> None:
    # each process's chrt/taskset is the car graph's (the launch file applies it): none here
    (start,) = values_of(rendered(settings, prefix)["baja-vehicle.service"], "ExecStart")
    launch = run_script(start, prefix)
    assert launch[:4] == ["ros2", "launch", "baja", "baja_vehicle.launch.py"]
    assert re.fullmatch(r"bag:=/srv/baja/bags/run_[0-9]{8}T[0-9]{6}Z", launch[4])  # a new bag per start
    assert len(launch) == 5
    assert not any(w in start for w in ("--launch-prefix", "chrt", "taskset"))


def run_script(line: str, prefix: Path) -> list[str]:
    """Run an ``Exec*=`` line as systemd would (its unescaping, its word splitting), with a
    setup.bash that puts a stand-in ``ros2`` and ``baja-deploy`` on PATH; the argv they got."""
    bindir = prefix / "fakebin"
    bindir.mkdir(exist_ok=True)
    log = prefix / "argv.txt"
    stand_in = f'#!/bin/bash\nprintf \'%s\\0\' "$(basename "$0")" "$@" > {log}\n'
    for name in ("ros2", "baja-deploy"):
        (bindir / name).write_text(stand_in)
        (bindir / name).chmod(0o755)
    lib = prefix / "baja" / "lib" / "baja"
    lib.mkdir(parents=True, exist_ok=True)
    (lib / "baja-deploy").write_text(stand_in)
    (lib / "baja-deploy").chmod(0o755)
    (prefix / "setup.bash").write_text(f"export PATH={bindir}:$PATH\n")
    argv = shlex.split(unescape(line.lstrip("+-")))
    assert argv[:2] == ["/bin/bash", "-c"]
    subprocess.run(argv, check=True, timeout=30, env={"PATH": "/usr/bin:/bin"})
    return log.read_text().split("\0")[:-1]


def test_the_scripts_get_every_value_as_an_argument(settings: Path, prefix: Path) -> None:
    unit = rendered(settings, prefix)["baja-vehicle.service"]
    for line in values_of(unit, "ExecStartPre") + values_of(unit, "ExecStart"):
        if line.lstrip("+-").startswith("/bin/bash"):
            script = shlex.split(unescape(line.lstrip("+-")))[2]
            # the script is constant text: no value of deploy.yaml or the install in it
            for value in ("/srv/baja", str(prefix), str(settings), "chrt"):
                assert value not in script, (value, script)
    prewarm, rotate = (p for p in values_of(unit, "ExecStartPre") if "/bin/bash" in p)
    assert run_script(prewarm, prefix) == ["baja-deploy", "prewarm", "--cache-dir", "/srv/baja/numba"]
    assert run_script(rotate, prefix) == ["baja-deploy", "rotate", "--config", str(settings)]


def test_the_rotation_timer_and_service(settings: Path, prefix: Path) -> None:
    units = rendered(settings, prefix)
    assert values_of(units["baja-rotate.service"], "Type") == ["oneshot"]
    (start,) = values_of(units["baja-rotate.service"], "ExecStart")
    assert run_script(start, prefix) == ["baja-deploy", "rotate", "--config", str(settings)]
    assert values_of(units["baja-rotate.timer"], "OnUnitActiveSec") == ["1h"]
    assert values_of(units["baja-rotate.timer"], "WantedBy") == ["timers.target"]


def test_without_pinning_or_can_the_lines_are_left_out(tmp_path: Path, prefix: Path) -> None:
    path = tmp_path / "d.yaml"
    path.write_text("cpu_affinity: []\ncan_interfaces: []\n")
    unit = render_units(load_deployment(path), Install(prefix, "pilot", "pilot", path))["baja-vehicle.service"]
    assert values_of(unit, "CPUAffinity") == [] and not any("ip link" in p for p in values_of(unit, "ExecStartPre"))


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="systemd-analyze not installed")
def test_systemd_analyze_verify_accepts_the_units(tmp_path: Path, prefix: Path) -> None:
    path = tmp_path / "d.yaml"
    # verify checks that every ExecStartPre program exists: keep the CAN lines where ip is
    path.write_text("{}\n" if Path("/sbin/ip").exists() else "can_interfaces: []\n")
    units = render_units(load_deployment(path), Install(prefix, "root", "root", path))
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
        ("can_interfaces: [{name: 'can 0'}]\n", "can_interfaces[0].name"),
        ("can_interfaces: [{name: can0, bitrate: 2000000}]\n", "can_interfaces[0].bitrate"),
        ("can_interfaces: [{name: can0, restart_ms: 0}]\n", "can_interfaces[0].restart_ms"),
        ("can_interfaces: [{name: can0, berr_reporting: 1}]\n", "can_interfaces[0].berr_reporting"),
        ("can_interfaces: [{name: can0}, {name: can0}]\n", "can_interfaces"),
        ("can_interfaces: [{bitrate: 500000}]\n", "can_interfaces"),
        ("can_interfaces: can0\n", "can_interfaces"),
        ("can_interface: can0\n", "can_interface"),
        ("ros_domain_id: 300\n", "ros_domain_id"),
        ("bag_budget: 3\n", "bag_budget"),
        ("control_cpus: [1]\n", "car_graph.yaml"),  # the CPUs are the car graph's
    ):
        path = tmp_path / "d.yaml"
        path.write_text(text)
        with pytest.raises(ConfigError, match=re.escape(key)):
            load_deployment(path)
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


def car_graph_with(tmp_path: Path, process: str, **realtime: object) -> Path:
    """The shipped car graph with ``process``'s realtime changed (parameter files: the repository's)."""
    doc = yaml.safe_load((REPO / "config" / "car" / "car_graph.yaml").read_text())
    (entry,) = [p for p in doc["processes"] if p["name"] == process]
    entry["realtime"].update(realtime)
    path = tmp_path / "car_graph.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_the_shipped_car_graph_is_within_the_shipped_unit_limits() -> None:
    from baja_control.deploy.realtime import check_graph_limits, max_priority, rt_cpus
    from baja_control.graph.car_graph import load_car_graph

    params = load_deployment(REPO / "config" / "systemd" / "deploy.yaml").settings
    graph = load_car_graph(REPO / "config" / "car" / "car_graph.yaml", REPO / "config")
    check_graph_limits(graph, params, "deploy.yaml")
    assert max_priority(graph) <= params.rt_priority
    # the real-time processes on their own CPU, off the unit's (launch, supervisor, recorder)
    assert rt_cpus(graph, params) and not rt_cpus(graph, params) & set(params.cpu_affinity)


@pytest.mark.parametrize(
    "process,realtime,needle",
    [
        ("daq_bridge", {"priority": 70}, "'daq_bridge' realtime.priority 70 exceeds"),
        ("recorder", {"cpus": [1]}, "'recorder' (normal priority) realtime.cpus [1] are outside"),
    ],
)
def test_install_refuses_a_car_graph_beyond_the_unit_limits(
    tmp_path: Path,
    settings: Path,
    prefix: Path,
    capsys: pytest.CaptureFixture[str],
    process: str,
    realtime: dict,
    needle: str,
) -> None:
    graph = car_graph_with(tmp_path, process, **realtime)
    units = tmp_path / "units"
    assert main([*install_args(settings, prefix, units), "--car-graph", str(graph)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err and str(graph) in err
    # both values on the line: the graph's and the unit's
    assert ("rt_priority 60" in err) if "priority" in realtime else ("cpu_affinity [0, 2]" in err)
    assert not units.exists() or not any(units.iterdir())  # nothing written


def test_a_real_time_process_may_pin_outside_the_unit_affinity(tmp_path: Path, settings: Path, prefix: Path) -> None:
    # CPUAffinity= is a scheduler affinity: taskset in a child re-pins it (the check only needs them online)
    graph = car_graph_with(tmp_path, "control_stack", cpus=[3], priority=60)
    assert main([*install_args(settings, prefix, tmp_path / "u"), "--car-graph", str(graph), "--dry-run"]) == 0
