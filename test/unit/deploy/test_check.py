"""baja-deploy check: each finding from the contents the machine reports, and the command on this machine."""

from __future__ import annotations

import json
import resource
from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from baja_control.deploy.can_buses import uncovered_channels
from baja_control.deploy.check import (
    FAIL,
    OK,
    WARN,
    check_can,
    check_channels,
    check_cpus,
    check_governors,
    check_isolation,
    check_memlock,
    check_rt_throttling,
    check_rtprio,
    cmdline_cpus,
    exit_code,
    parse_cpu_list,
)
from baja_control.deploy.cli import main
from baja_control.deploy.params import CAR_CAN_INTERFACES, CanInterfaceParams, DeployParams, load_deployment
from baja_control.deploy.realtime import max_priority, rt_cpus
from baja_control.graph.car_graph import CarGraph, load_car_graph

REPO = Path(__file__).resolve().parents[3]
INF = resource.RLIM_INFINITY


def levels(findings: list) -> list[str]:
    return [f.level for f in findings]


def test_rt_and_memory_limits() -> None:
    assert check_rtprio(INF, INF, 50).level == OK
    assert check_rtprio(50, 99, 50).level == OK
    low = check_rtprio(0, 0, 50)
    assert low.level == WARN and "LimitRTPRIO" in low.text and "chrt -f 50" in low.text
    assert check_rtprio(0, 0, 50, root=True).level == OK
    assert check_memlock(INF).level == OK
    assert check_memlock(8 * 1024 * 1024).level == WARN
    assert check_rt_throttling("-1\n", "1000000\n").level == OK
    assert "95 %" in check_rt_throttling("950000\n", "1000000\n").text
    assert check_rt_throttling("0\n", "1000000\n").level == FAIL


def test_cpu_lists_as_the_kernel_writes_them() -> None:
    assert parse_cpu_list("0-3,8,10-11\n") == {0, 1, 2, 3, 8, 10, 11}
    assert parse_cpu_list("managed_irq,domain,2-3") == {2, 3}
    assert parse_cpu_list("") == set()
    line = "BOOT_IMAGE=/vmlinuz ro quiet isolcpus=nohz,domain,1 nohz_full=1-2 rcu_nocbs=1"
    assert cmdline_cpus(line, "isolcpus") == {1} and cmdline_cpus(line, "nohz_full") == {1, 2}
    assert cmdline_cpus("ro quiet", "isolcpus") is None


def graph_of(**cpus: tuple[int, ...]) -> CarGraph:
    """The shipped car graph with the named processes' realtime.cpus replaced."""
    g = load_car_graph(REPO / "config" / "car" / "car_graph.yaml", REPO / "config")
    procs = tuple(
        replace(p, realtime=replace(p.realtime, cpus=cpus[p.name])) if p.name in cpus else p for p in g.processes
    )
    return replace(g, processes=procs)


def test_isolation_and_pinning_against_the_car_graph_cpus() -> None:
    params = DeployParams(cpu_affinity=(0,))
    g = graph_of(control_stack=(1,), damper_driver=(1,), daq_bridge=(2,))
    rt = rt_cpus(g, params)
    assert rt == {1, 2}  # the recorder (priority 0) is not real time
    assert levels(check_isolation(rt, "ro isolcpus=1-2 nohz_full=1,2")) == [OK, OK]
    findings = check_isolation(rt, "ro isolcpus=1 nohz_full=1-3")
    assert levels(findings) == [WARN, OK] and "isolcpus=1,2" in findings[0].text
    # a real-time process that pins to nothing runs on the unit's CPUs ...
    assert rt_cpus(graph_of(daq_bridge=()), params) == {0, 1}
    # ... or anywhere, when the unit does not pin either
    anywhere = rt_cpus(graph_of(daq_bridge=()), DeployParams())
    assert anywhere == set() and levels(check_isolation(anywhere, "ro isolcpus=1")) == [WARN]
    found = check_cpus(params, g, "0-1\n")
    by_topic = {f.topic: f for f in found}
    assert by_topic["daq_bridge cpus"].level == FAIL and "[2]" in by_topic["daq_bridge cpus"].text
    assert by_topic["cpu_affinity"].level == by_topic["control_stack cpus"].level == OK
    assert "recorder cpus" not in by_topic  # pins to nothing


def test_the_rtprio_check_wants_the_car_graph_highest_priority() -> None:
    g = load_car_graph(REPO / "config" / "car" / "car_graph.yaml", REPO / "config")
    top = max_priority(g)
    assert top == max(p.realtime.priority for p in g.processes) > 0
    assert check_rtprio(top, top, top).level == OK and check_rtprio(top - 1, top - 1, top).level == WARN
    assert check_rtprio(0, 0, 0).level == OK  # nothing at SCHED_FIFO


def test_governors() -> None:
    found = check_governors({0: "performance\n", 1: "powersave\n", 2: None}, [0, 1, 2])
    assert levels(found) == [OK, WARN, OK] and "powersave" in found[1].text


def can_link(name: str, bitrate: int = 500000, up: bool = True, **data: object) -> dict:
    info = {
        "ctrlmode": ["BERR-REPORTING"],
        "state": "ERROR-ACTIVE",
        "restart_ms": 100,
        "bittiming": {"bitrate": bitrate, "sample_point": "0.875"},
    }
    info.update(data)
    flags = ["NOARP", "UP", "LOWER_UP"] if up else ["NOARP"]
    return {"ifname": name, "flags": flags, "linkinfo": {"info_kind": "can", "info_data": info}}


def test_can_interfaces_as_ip_reports_them() -> None:
    links = [can_link("can0"), can_link("can1", 1000000), {"ifname": "lo", "flags": ["UP"]}]
    assert levels(check_can(CAR_CAN_INTERFACES, json.dumps(links))) == [OK, OK]
    wrong = [can_link("can0", 250000), can_link("can1", 1000000, up=False)]
    found = check_can(CAR_CAN_INTERFACES, json.dumps(wrong))
    assert levels(found) == [FAIL, FAIL] and "250000" in found[0].text and "down" in found[1].text
    soft = [can_link("can0", restart_ms=0, ctrlmode=[]), can_link("can1", 1000000, state="BUS-OFF")]
    found = check_can(CAR_CAN_INTERFACES, json.dumps(soft))
    assert levels(found) == [WARN, FAIL] and "restart-ms 0" in found[0].text and "bus-off" in found[1].text
    vcan = [{"ifname": "can0", "flags": ["UP"], "linkinfo": {"info_kind": "vcan"}}]
    found = check_can(CAR_CAN_INTERFACES, json.dumps(vcan))
    assert levels(found) == [FAIL, FAIL] and "vcan" in found[0].text and "no such interface" in found[1].text
    assert levels(check_can(CAR_CAN_INTERFACES, None)) == [FAIL]
    assert levels(check_can(CAR_CAN_INTERFACES, "not json")) == [FAIL]
    assert levels(check_can((), None)) == [OK]


def test_every_bus_of_can_yaml_is_brought_up_by_the_unit() -> None:
    can_yaml = yaml.safe_load((REPO / "config" / "can.yaml").read_text())
    shipped = load_deployment(REPO / "config" / "systemd" / "deploy.yaml").can_interfaces
    assert uncovered_channels(can_yaml, shipped, "config/can.yaml") == []
    # and the shipped bit rates are the buses' (the board 500 kbit/s, the logger 1 Mbit/s)
    assert {c.name: c.bitrate for c in shipped} == {"can0": 500000, "can1": 1000000}
    # control: without the logger's interface its channel is reported
    only_board = (CanInterfaceParams(name="can0"),)
    (problem,) = uncovered_channels(can_yaml, only_board, "config/can.yaml")
    assert "daq_bridge" in problem and "'can1'" in problem
    assert levels(check_channels([problem])) == [FAIL] and levels(check_channels([])) == [OK]
    # a virtual bus needs no interface
    virtual = {"/**/damper_driver": {"ros__parameters": {"bus": {"interface": "virtual", "channel": "sim"}}}}
    assert uncovered_channels(virtual, (), "x") == []


def test_exit_code_is_non_zero_on_a_fail(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from baja_control.deploy.check import Finding

    assert exit_code([Finding(OK, "a", ""), Finding(WARN, "b", "")]) == 0
    assert exit_code([Finding(OK, "a", ""), Finding(FAIL, "b", "")]) == 1
    # on this machine: no can0/can1 (FAIL), one line per finding
    code = main(
        ["check", "--config", str(REPO / "config/systemd/deploy.yaml"), "--can-config", str(REPO / "config/can.yaml")]
    )
    lines = capsys.readouterr().out.strip().splitlines()
    assert all(line.split()[0] in (OK, WARN, FAIL) for line in lines)
    topics = {line.split(":")[0].split(maxsplit=1)[1] for line in lines}
    assert {"rtprio", "memlock", "isolcpus", "nohz_full", "can can0", "can can1", "can.yaml"} <= topics
    assert "control_stack cpus" in topics  # the pinning is the car graph's
    assert code == (1 if any(line.startswith(FAIL) for line in lines) else 0)
