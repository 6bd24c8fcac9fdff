"""A node started with bad ROS arguments or a file that does not name it says so in one
line (exit 2) or a warning, never a traceback. Starts real node processes (bounded, killed by PID)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from baja_sim.process_group import ros_env

REPO = Path(__file__).resolve().parents[3]
NODE = "baja_control.nodes.damper_controller"

pytestmark = pytest.mark.ros


def _env() -> dict[str, str]:
    return ros_env({"PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", "")})


@pytest.mark.parametrize(
    "ros_args", [["-p"], ["--params-file", "/nonexistent/params.yaml"], ["--bogus-flag"], ["-r", "::=::"]]
)
def test_bad_ros_arguments_give_one_line_and_exit_2(ros_args: list[str]) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", NODE, "--ros-args", *ros_args], env=_env(), capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    errors = [ln for ln in proc.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "ROS arguments" in errors[0]


def test_node_warns_when_its_file_names_other_nodes(tmp_path: Path) -> None:
    path = tmp_path / "typo.yaml"
    path.write_text("/damper_controler:\n  ros__parameters:\n    watchdog:\n      stale_timeout_s: 0.05\n")
    proc = subprocess.Popen(
        [sys.executable, "-m", NODE, "--ros-args", "--params-file", str(path)],
        env=_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: list[str] = []
    try:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "typo.yaml" in line:
                break
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=5)
    text = "".join(lines)
    warnings = [ln for ln in lines if "WARN" in ln and "typo.yaml" in ln]
    assert warnings and "/damper_controler" in warnings[0], text
