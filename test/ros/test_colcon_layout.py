"""The install commands of README.md and docs/hardware.md work in a normal colcon workspace.

A copy of the tracked sources is laid out as a user's clone would be (`ws/src/baja`, with
`baja_msgs` nested inside it) and the commands are read from the documents' install block
(between `<!-- install-commands` and `<!-- /install-commands -->`), so the documents and
this test cannot drift:

- colcon: the documented `colcon list`/`colcon build --base-paths ...` finds and builds both
  packages (and plain `colcon list` finds only `baja`, the reason for the base paths); every
  executable lands where `ros2 run baja <exe>` looks and starts.
- rosdep: the documented `--from-paths` crawls both packages (`rosdep keys`: baja_msgs is
  source, not a key, and its own build keys are listed); and, with a copy of the ROS rosdep
  database and the Jazzy distribution file (`BAJA_ROSDISTRO`: a ros/rosdistro checkout or
  bare clone; there is no network here), the documented `rosdep update` and
  `rosdep install ... --simulate` resolve every key for Ubuntu 24.04 (Jazzy's platform).
  Not proven here: that apt/pip actually install those packages (the install itself is
  simulated), and `sudo rosdep init` (it only downloads the default sources list).
"""

from __future__ import annotations

import configparser
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup, ros_env

REPO = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent
COLCON = VENV_BIN / "colcon"
ROSDEP = VENV_BIN / "rosdep"
DOCS = (REPO / "README.md", REPO / "docs" / "hardware.md")
BLOCK = re.compile(r"<!-- install-commands.*?-->\s*```sh\n(.*?)```\s*<!-- /install-commands -->", re.DOTALL)
#: Build options of this machine only (ROS from the venv's wheels), appended to the doc's line.
LOCAL_CMAKE_ARGS = ["--cmake-args", f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF"]


def install_block(doc: Path) -> list[str]:
    found = BLOCK.findall(doc.read_text())
    assert len(found) == 1, f"{doc}: expected one install-commands block, found {len(found)}"
    return [line.split(" # ")[0].strip() for line in found[0].splitlines() if line.strip()]


def documented(prefix: str) -> list[str]:
    """The one documented command line that starts with ``prefix``, as argv."""
    lines = [line for line in install_block(DOCS[0]) if line.startswith(prefix)]
    assert len(lines) == 1, f"README.md: expected one `{prefix}` line, found {lines}"
    return shlex.split(lines[0])


def base_paths(argv: list[str], option: str) -> list[str]:
    i = argv.index(option) + 1
    out = []
    while i < len(argv) and not argv[i].startswith("-"):
        out.append(argv[i])
        i += 1
    return out


def tracked_files() -> list[str]:
    out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, capture_output=True, text=True)
    if out.returncode != 0:  # not a git checkout: copy the package directories
        return [str(p.relative_to(REPO)) for p in REPO.rglob("*") if p.is_file() and ".venv" not in p.parts]
    return [line for line in out.stdout.splitlines() if line and (REPO / line).is_file()]


def colcon_env() -> dict[str, str]:
    return dict(
        os.environ,
        AMENT_PREFIX_PATH=str(VENV_BIN.parent),
        CMAKE_PREFIX_PATH=str(VENV_BIN.parent),
        PATH=f"{VENV_BIN}:{os.environ.get('PATH', '')}",
    )


@pytest.fixture(scope="module")
def checkout(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ws/ with the sources at ws/src/baja, as `git clone <repo> src/baja` leaves them."""
    ws = tmp_path_factory.mktemp("colcon_ws")
    for rel in tracked_files():
        if rel.startswith(("test/", "bench/", "bags/", "docs/")):
            continue
        dst = ws / "src" / "baja" / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / rel, dst)
    return ws


#: A hang guard for the cold colcon build [s], not a speed check: the build of baja_msgs
#: (rosidl generation and C compiles) took about 7 min on the shared 2-core machine and more
#: than 10 min with a CPU hog on both cores beside it, so twice the loaded figure and more.
BUILD_TIMEOUT_S = 1800


@pytest.fixture(scope="module")
def workspace(checkout: Path) -> Path:
    if not COLCON.exists():
        pytest.fail(f"colcon is not installed in {VENV_BIN}; `make setup` installs it")
    argv = documented("colcon build")
    proc = subprocess.run(
        [str(COLCON), *argv[1:], *LOCAL_CMAKE_ARGS],
        cwd=checkout,
        env=colcon_env(),
        capture_output=True,
        text=True,
        timeout=BUILD_TIMEOUT_S,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return checkout


def test_both_documents_give_the_same_install_commands() -> None:
    readme, hardware = (install_block(d) for d in DOCS)
    assert readme == hardware
    build, install = documented("colcon build"), documented("rosdep install")
    assert base_paths(build, "--base-paths") == base_paths(install, "--from-paths")
    assert "--ignore-src" in install


@pytest.mark.ros
def test_colcon_finds_both_packages_only_with_the_documented_base_paths(checkout: Path) -> None:
    def listed(*args: str) -> dict[str, str]:
        out = subprocess.run(
            [str(COLCON), "list", *args], cwd=checkout, env=colcon_env(), capture_output=True, text=True, timeout=120
        )
        assert out.returncode == 0, out.stderr
        return {line.split()[0]: line.split()[1] for line in out.stdout.splitlines() if line.strip()}

    assert listed() == {"baja": "src/baja"}  # colcon stops at the root package.xml
    paths = base_paths(documented("colcon build"), "--base-paths")
    assert listed("--base-paths", *paths) == {"baja": "src/baja", "baja_msgs": "src/baja/baja_msgs"}


def rosdep_env(home: Path, sources: Path, index: Path) -> dict[str, str]:
    return dict(
        os.environ,
        ROS_HOME=str(home),
        ROSDEP_SOURCE_PATH=str(sources),
        ROSDISTRO_INDEX_URL=index.as_uri(),
        ROS_DISTRO="jazzy",
        ROS_PYTHON_VERSION="3",
    )


def jazzy_index(root: Path, distribution: Path) -> Path:
    """A rosdistro index naming only Jazzy (the real one also names caches on the network)."""
    index = root / "index-v4.yaml"
    index.write_text(
        "%YAML 1.1\n---\ndistributions:\n  jazzy:\n"
        f"    distribution: [{distribution.relative_to(root)}]\n"
        "    distribution_status: active\n    distribution_type: ros2\n    python_version: 3\n"
        "type: index\nversion: 4\n"
    )
    return index


def registered_source(ws: Path) -> str:
    """The source line that the documented `echo ... | sudo tee .../50-baja.list` registers."""
    (line,) = [x for x in install_block(DOCS[0]) if x.startswith("echo ") and "50-baja.list" in x]
    text = shlex.split(line.split("|")[0])[1]
    return text.replace("$PWD", str(ws))


def run_rosdep(argv: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(ROSDEP), *argv[1:]], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.mark.ros
def test_rosdep_crawls_both_packages_with_the_documented_paths(checkout: Path, tmp_path: Path) -> None:
    if not ROSDEP.exists():
        pytest.fail(f"rosdep is not installed in {VENV_BIN}; `make setup` installs it (the test extra)")
    # An initialised database holding only the project's keys and an empty Jazzy: `rosdep keys`
    # reads package.xml files, but refuses to run before `rosdep update`.
    (tmp_path / "jazzy").mkdir()
    dist = tmp_path / "jazzy" / "distribution.yaml"
    dist.write_text(
        "%YAML 1.1\n---\nrepositories: {}\nrelease_platforms:\n  ubuntu: [noble]\ntype: distribution\nversion: 2\n"
    )
    sources = tmp_path / "sources.list.d"
    sources.mkdir()
    (sources / "50-baja.list").write_text(registered_source(checkout) + "\n")
    env = rosdep_env(tmp_path / "home", sources, jazzy_index(tmp_path, dist))
    update = run_rosdep(documented("rosdep update"), checkout, env)
    assert update.returncode == 0, update.stdout + update.stderr

    paths = base_paths(documented("rosdep install"), "--from-paths")
    keys = run_rosdep(["rosdep", "keys", "--from-paths", *paths, "--ignore-src"], checkout, env)
    assert keys.returncode == 0, keys.stderr
    crawled = set(keys.stdout.split())
    assert "baja_msgs" not in crawled  # found as source
    assert {"rosidl_default_generators", "rclpy", "python3-numba", "python3-mcap-pip"} <= crawled
    # The failure the documented paths avoid: from src alone, baja_msgs is an unknown key.
    alone = run_rosdep(["rosdep", "keys", "--from-paths", "src", "--ignore-src"], checkout, env)
    assert "baja_msgs" in alone.stdout.split() and "rosidl_default_generators" not in alone.stdout.split()


def rosdistro_files(dst: Path) -> Path | None:
    """rosdep/base.yaml, rosdep/python.yaml and jazzy/distribution.yaml of BAJA_ROSDISTRO."""
    src = os.environ.get("BAJA_ROSDISTRO", "").strip()
    if not src:
        return None
    files = ("rosdep/base.yaml", "rosdep/python.yaml", "jazzy/distribution.yaml")
    for rel in files:
        out = dst / rel
        out.parent.mkdir(parents=True, exist_ok=True)
        if (Path(src) / rel).is_file():
            shutil.copy2(Path(src) / rel, out)
            continue
        shown = subprocess.run(["git", "-C", src, "show", f"HEAD:{rel}"], capture_output=True, timeout=60)
        if shown.returncode != 0:
            pytest.fail(f"BAJA_ROSDISTRO={src}: no {rel} (expected a ros/rosdistro checkout or clone)")
        out.write_bytes(shown.stdout)
    return dst


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(600)
def test_rosdep_install_resolves_every_key_against_the_ros_database(checkout: Path, tmp_path: Path) -> None:
    data = rosdistro_files(tmp_path / "rosdistro")
    if data is None:
        pytest.skip("BAJA_ROSDISTRO (a ros/rosdistro checkout) is not set: key resolution not proven")
    sources = tmp_path / "sources.list.d"
    sources.mkdir()
    (sources / "20-default.list").write_text(
        f"yaml {(data / 'rosdep' / 'base.yaml').as_uri()}\nyaml {(data / 'rosdep' / 'python.yaml').as_uri()}\n"
    )
    (sources / "50-baja.list").write_text(registered_source(checkout) + "\n")
    env = rosdep_env(tmp_path / "home", sources, jazzy_index(data, data / "jazzy" / "distribution.yaml"))
    update = run_rosdep(documented("rosdep update"), checkout, env)
    assert update.returncode == 0, update.stdout + update.stderr
    argv = [a for a in documented("rosdep install") if a != "-y"]
    out = run_rosdep([*argv, "--simulate", "--reinstall", "--os=ubuntu:noble"], checkout, env)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    # --reinstall lists every key's installer command, installed here or not.
    installed = {line.split()[-1] for line in out.stdout.splitlines() if line.strip().startswith(("apt-get", "pip3"))}
    for expected in (
        "ros-jazzy-rclpy",
        "ros-jazzy-launch-ros",
        "ros-jazzy-lifecycle-msgs",
        "python3-numba",
        "ros-jazzy-rosidl-default-generators",
        "mcap",
        "cantools",
        "rosbags",
    ):
        assert expected in installed, f"{expected!r} not in the simulated install:\n{out.stdout}"


def declared_executables(ws: Path) -> list[str]:
    (egg,) = (ws / "install" / "baja" / "lib").glob("python3*/site-packages/baja-*.egg-info")
    cfg = configparser.ConfigParser()
    cfg.read(egg / "entry_points.txt")
    return sorted(cfg["console_scripts"])


def sourced(ws: Path, command: str) -> list[str]:
    return ["bash", "-c", f"source {ws}/install/setup.bash && {command}"]


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(BUILD_TIMEOUT_S + 300)  # the module's build runs in the first test's setup
def test_both_packages_install_where_ros2_run_looks(workspace: Path) -> None:
    install = workspace / "install"
    assert (install / "baja" / "share" / "ament_index" / "resource_index" / "packages" / "baja").exists()
    assert (install / "baja_msgs" / "share" / "ament_index" / "resource_index" / "packages" / "baja_msgs").exists()
    assert (install / "baja" / "share" / "baja" / "package.xml").exists()
    assert (install / "baja" / "share" / "baja" / "config" / "vehicle.yaml").exists()
    assert (install / "baja" / "share" / "baja" / "config" / "rosdep" / "baja.yaml").exists()
    executables = declared_executables(workspace)
    assert {
        "baja",
        "baja-deploy",
        "vehicle_simulator",
        "sensor_emulator",
        "system_controller",
        "damper_controller",
        "recorder",
    } <= set(executables)
    for exe in executables:
        path = install / "baja" / "lib" / "baja" / exe
        assert path.exists() and os.access(path, os.X_OK), f"{exe} not at {path}"


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(BUILD_TIMEOUT_S + 300)  # run alone, the build is in its setup
def test_every_declared_executable_starts_from_the_install(workspace: Path, tmp_path: Path) -> None:
    lib = workspace / "install" / "baja" / "lib" / "baja"
    out = subprocess.run(
        sourced(workspace, f"{lib}/baja --version"), capture_output=True, text=True, timeout=60, env=ros_env()
    )
    assert out.returncode == 0 and "baja 0.1.0" in out.stdout, out.stderr
    deploy = subprocess.run(
        sourced(workspace, f"{lib}/baja-deploy --help"), capture_output=True, text=True, timeout=60, env=ros_env()
    )
    assert deploy.returncode == 0 and "systemd" in deploy.stdout, deploy.stderr
    # The lifecycle manager is a one-shot client (it drives transitions and exits), not a node.
    manager = subprocess.run(
        sourced(workspace, f"{lib}/lifecycle_manager --help"), capture_output=True, text=True, timeout=60, env=ros_env()
    )
    assert manager.returncode == 0 and "--transitions" in manager.stdout, manager.stderr
    # ROS nodes: start each, let it come up, stop it by PID; it must not die on its own.
    with ProcessGroup(tmp_path / "logs") as group:
        for exe in declared_executables(workspace):
            if exe in ("baja", "baja-deploy", "lifecycle_manager"):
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
        capture_output=True,
        text=True,
        timeout=60,
        env=ros_env(),
    )
    assert probe.returncode == 0, probe.stderr
    assert str(workspace) in probe.stdout, probe.stdout


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(BUILD_TIMEOUT_S + 900)  # run alone, the build is in its setup
def test_the_installed_command_reads_the_installed_config(workspace: Path, tmp_path: Path) -> None:
    """Outside a checkout, `baja ride` reads share/baja/config of the install (found through the
    ament index) and says so; it does not run on the parameters' code defaults."""
    lib = workspace / "install" / "baja" / "lib" / "baja"
    share = workspace / "install" / "baja" / "share" / "baja" / "config"
    vehicle = share / "vehicle.yaml"
    # an edited installed file must be what the command runs on
    vehicle.write_text(vehicle.read_text().replace("      c_fac: 1.0 ", "      c_fac: 0.5 ", 1))
    out = subprocess.run(
        sourced(workspace, f"{lib}/baja ride --road flat --duration-s 1.5 --json"),
        capture_output=True,
        text=True,
        timeout=600,
        cwd=tmp_path,
        env=dict(ros_env(), NUMBA_CACHE_DIR=str(tmp_path / "numba")),
    )
    assert out.returncode == 0, out.stderr[-2000:]
    summary = json.loads(out.stdout)
    assert summary["config"] == [str(vehicle)] and summary["c_fac"] == 0.5
