"""The package builds with colcon as on a ROS 2 Jazzy machine, and every
executable it declares lands where `ros2 run baja <exe>` looks and starts.

Builds a copy of the tracked sources in a temporary workspace (both packages:
colcon stops descending at the root package.xml, hence --base-paths . baja_msgs).
"""

from __future__ import annotations

import configparser
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from baja_sim.testing.processes import ProcessGroup, ros_env

REPO = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent
COLCON = VENV_BIN / "colcon"


def tracked_files() -> list[str]:
    out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, capture_output=True, text=True)
    if out.returncode != 0:  # not a git checkout: copy the package directories
        return [str(p.relative_to(REPO)) for p in REPO.rglob("*") if p.is_file() and ".venv" not in p.parts]
    return [line for line in out.stdout.splitlines() if line and (REPO / line).is_file()]


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    if not COLCON.exists():
        pytest.fail(f"colcon is not installed in {VENV_BIN}; `make setup` installs it")
    ws = tmp_path_factory.mktemp("colcon_ws")
    for rel in tracked_files():
        if rel.startswith(("test/", "bench/", "bags/", "docs/")):
            continue
        dst = ws / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / rel, dst)
    env = dict(os.environ, AMENT_PREFIX_PATH=str(VENV_BIN.parent), CMAKE_PREFIX_PATH=str(VENV_BIN.parent),
               PATH=f"{VENV_BIN}:{os.environ.get('PATH', '')}")
    proc = subprocess.run(
        [str(COLCON), "build", "--base-paths", ".", "baja_msgs",
         "--cmake-args", f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF"],
        cwd=ws, env=env, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return ws


def declared_executables(ws: Path) -> list[str]:
    (egg,) = (ws / "install" / "baja" / "lib").glob("python3*/site-packages/baja-*.egg-info")
    cfg = configparser.ConfigParser()
    cfg.read(egg / "entry_points.txt")
    return sorted(cfg["console_scripts"])


def sourced(ws: Path, command: str) -> list[str]:
    return ["bash", "-c", f"source {ws}/install/setup.bash && {command}"]


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(900)
def test_both_packages_install_where_ros2_run_looks(workspace: Path) -> None:
    install = workspace / "install"
    assert (install / "baja" / "share" / "ament_index" / "resource_index" / "packages" / "baja").exists()
    assert (install / "baja_msgs" / "share" / "ament_index" / "resource_index" / "packages" / "baja_msgs").exists()
    assert (install / "baja" / "share" / "baja" / "package.xml").exists()
    assert (install / "baja" / "share" / "baja" / "config" / "vehicle.yaml").exists()
    executables = declared_executables(workspace)
    assert {"baja", "vehicle_simulator", "sensor_emulator", "system_controller", "damper_controller",
            "recorder"} <= set(executables)
    for exe in executables:
        path = install / "baja" / "lib" / "baja" / exe
        assert path.exists() and os.access(path, os.X_OK), f"{exe} not at {path}"


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(300)
def test_every_declared_executable_starts_from_the_install(workspace: Path, tmp_path: Path) -> None:
    lib = workspace / "install" / "baja" / "lib" / "baja"
    out = subprocess.run(sourced(workspace, f"{lib}/baja --version"), capture_output=True, text=True,
                         timeout=60, env=ros_env())
    assert out.returncode == 0 and "baja 0.1.0" in out.stdout, out.stderr
    # ROS nodes: start each, let it come up, stop it by PID; it must not die on its own.
    with ProcessGroup(tmp_path / "logs") as group:
        for exe in declared_executables(workspace):
            if exe == "baja":
                continue
            # cwd in tmp: the recorder writes its default bag there, nowhere else.
            proc = group.start(exe, sourced(workspace, f"exec {lib}/{exe}"), env=ros_env(), cwd=tmp_path)
            time.sleep(4.0)
            assert proc.poll() is None, f"{exe} exited early: {group.log(exe)[-2000:]}"
            code = group.stop(proc)
            assert code is not None, f"{exe} did not stop"
    # The interface package is importable from the workspace install alone.
    probe = subprocess.run(
        sourced(workspace, f"{sys.executable} -c 'import baja_msgs.msg, sys; print(baja_msgs.msg.__file__)'"),
        capture_output=True, text=True, timeout=60, env=ros_env(),
    )
    assert probe.returncode == 0, probe.stderr
    assert str(workspace) in probe.stdout, probe.stdout


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(900)
def test_the_installed_command_reads_the_installed_config(workspace: Path, tmp_path: Path) -> None:
    """Outside a checkout, `baja ride` reads share/baja/config of the install (found through the
    ament index) and says so; it does not run on the parameters' code defaults."""
    lib = workspace / "install" / "baja" / "lib" / "baja"
    share = workspace / "install" / "baja" / "share" / "baja" / "config"
    vehicle = share / "vehicle.yaml"
    # an edited installed file must be what the command runs on
    vehicle.write_text(vehicle.read_text().replace("      c_fac: 1.0 ", "      c_fac: 0.5 ", 1))
    out = subprocess.run(sourced(workspace, f"{lib}/baja ride --road flat --duration 1.5 --json"),
                         capture_output=True, text=True, timeout=600, cwd=tmp_path,
                         env=dict(ros_env(), NUMBA_CACHE_DIR=str(tmp_path / "numba")))
    assert out.returncode == 0, out.stderr[-2000:]
    summary = json.loads(out.stdout)
    assert summary["config"] == [str(vehicle)] and summary["c_fac"] == 0.5
