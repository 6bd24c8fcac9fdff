"""A namespaced node reads its ``/**/node`` section, and ``qos_overrides`` are honoured;
without overrides the sensor subscription is best effort (sensor-data QoS, so standard
drivers' publishers match)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup, ros_env

HERE = Path(__file__).resolve().parent


def _probe(args: list[str]) -> dict:
    out = subprocess.run(
        [sys.executable, str(HERE / "graph_probe.py"), *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=ros_env(),
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_namespaced_node_uses_its_file_and_the_qos_overrides(tmp_path: Path) -> None:
    params = tmp_path / "car1.yaml"
    params.write_text(
        "/**/system_controller:\n"
        "  ros__parameters:\n"
        "    law:\n"
        "      gain_nspm: 777.0\n"
        "    qos_overrides:\n"
        "      /car1/sensors/daq:\n"
        "        subscription:\n"
        "          reliability: reliable\n"
        "          depth: 42\n"
    )
    with ProcessGroup(tmp_path / "logs") as group:
        group.python(
            "system_controller",
            [
                "-m",
                "baja_control.nodes.system_controller",
                "--ros-args",
                "-r",
                "__ns:=/car1",
                "--params-file",
                str(params),
            ],
            env=ros_env(),
        )
        got = _probe(["/car1/system_controller", "/car1/sensors/daq", "law.gain_nspm", "law.law"])
    assert got["params"] == {"law.gain_nspm": 777.0, "law.law": "skyhook"}  # the file's value, not the default 1200
    assert got["reliability"] == "reliable"  # (history depth is not visible through discovery)


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_sensor_subscription_defaults_to_sensor_data_qos(tmp_path: Path) -> None:
    with ProcessGroup(tmp_path / "logs") as group:
        group.python("system_controller", ["-m", "baja_control.nodes.system_controller"], env=ros_env())
        got = _probe(["/system_controller", "/sensors/daq", "law.gain_nspm"])
    assert got["reliability"] == "best_effort"
    assert got["params"]["law.gain_nspm"] == 1200.0
