"""What real time needs on the vehicle computer, checked: one :class:`Finding` per question.

Pure functions of what the machine reports (the text of /proc and /sys files, rlimit
values, the JSON of ``ip -details -json link show``), so each is tested with the contents of
those files; :func:`gather` reads them on this machine. FAIL: the unit cannot work as
configured (a CPU it pins to is absent, a CAN interface is missing, down, at another bit
rate or in bus-off). WARN: it works, with less margin than it could (RT throttling on, no CPU
isolation, a power-saving governor, limits the unit sets but this shell lacks).
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.deploy.params import CanInterfaceParams, DeployParams
from baja_control.deploy.realtime import max_priority, rt_cpus
from baja_control.graph.car_graph import CarGraph

OK, WARN, FAIL = "OK", "WARN", "FAIL"


@dataclass(frozen=True)
class Finding:
    level: str  # OK, WARN or FAIL
    topic: str  # what was checked, e.g. 'rtprio', 'can can0'
    text: str

    def line(self) -> str:
        return f"{self.level:<4} {self.topic}: {self.text}"


def _limit(value: int) -> str:
    return "unlimited" if value == resource.RLIM_INFINITY else str(value)


def check_rtprio(soft: int, hard: int, wanted: int, root: bool = False) -> Finding:
    """RLIMIT_RTPRIO of this process against ``wanted``, the highest SCHED_FIFO priority of the car graph."""
    have = f"RLIMIT_RTPRIO {_limit(soft)} (hard {_limit(hard)})"
    if wanted == 0:
        return Finding(OK, "rtprio", f"{have}; no process of the car graph runs at SCHED_FIFO")
    if soft == resource.RLIM_INFINITY or soft >= wanted:
        return Finding(OK, "rtprio", f"{have} allows SCHED_FIFO {wanted}")
    if root:
        return Finding(
            OK, "rtprio", f"{have}, but root (CAP_SYS_NICE) may use SCHED_FIFO {wanted}; the unit sets LimitRTPRIO"
        )
    return Finding(
        WARN,
        "rtprio",
        f"{have} < the car graph's highest priority {wanted}: this user cannot run `chrt -f {wanted}` from a "
        f"shell; the unit sets its LimitRTPRIO (rt_priority, at least {wanted}) itself (for a manual run: a "
        "line in /etc/security/limits.d/)",
    )


def check_memlock(soft: int) -> Finding:
    """RLIMIT_MEMLOCK of this process (the unit sets LimitMEMLOCK=infinity for mlockall)."""
    if soft == resource.RLIM_INFINITY:
        return Finding(OK, "memlock", "RLIMIT_MEMLOCK unlimited: mlockall can lock the whole process")
    return Finding(
        WARN,
        "memlock",
        f"RLIMIT_MEMLOCK {soft} B: mlockall of a ROS process (~100 MB) fails here; "
        "the unit sets LimitMEMLOCK=infinity itself",
    )


def check_rt_throttling(runtime_us: str | None, period_us: str | None) -> Finding:
    """/proc/sys/kernel/sched_rt_runtime_us and sched_rt_period_us."""
    if runtime_us is None:
        return Finding(WARN, "rt throttling", "/proc/sys/kernel/sched_rt_runtime_us unreadable")
    runtime = int(runtime_us.strip())
    if runtime == -1:
        return Finding(OK, "rt throttling", "off (sched_rt_runtime_us = -1)")
    if runtime == 0:
        return Finding(FAIL, "rt throttling", "sched_rt_runtime_us = 0: no SCHED_FIFO task may run at all")
    period = int(period_us.strip()) if period_us else 1_000_000
    return Finding(
        OK,
        "rt throttling",
        f"SCHED_FIFO tasks get at most {runtime} us of every {period} us ({100.0 * runtime / period:.0f} %); "
        "the control stack needs far less",
    )


def parse_cpu_list(text: str) -> set[int]:
    """A kernel CPU list ('1-3,5', flags such as 'managed_irq,domain,' skipped) as a set."""
    out: set[int] = set()
    for part in text.strip().split(","):
        part = part.strip()
        if not part or not part[0].isdigit():
            continue  # isolcpus flags
        lo, _, hi = part.partition("-")
        hi, _, _stride = hi.partition(":")
        out |= set(range(int(lo), int(hi or lo) + 1))
    return out


def cmdline_cpus(cmdline: str, key: str) -> set[int] | None:
    """The CPU list of ``key=`` (isolcpus, nohz_full, rcu_nocbs) in /proc/cmdline; None if absent."""
    for word in cmdline.split():
        if word.startswith(f"{key}="):
            return parse_cpu_list(word.split("=", 1)[1])
    return None


def check_cpus(params: DeployParams, graph: CarGraph, online: str) -> list[Finding]:
    """The CPUs the unit (cpu_affinity) and each pinned car-graph process (realtime.cpus) run on exist."""
    present = parse_cpu_list(online)
    pinned = [("cpu_affinity", tuple(params.cpu_affinity))]
    pinned += [(f"{p.name} cpus", p.realtime.cpus) for p in graph.processes]
    out = []
    for topic, listed in pinned:
        cpus = set(listed)
        missing = sorted(cpus - present)
        if missing:
            out.append(Finding(FAIL, topic, f"CPUs {missing} are not online (online: {online.strip()})"))
        elif cpus:
            out.append(Finding(OK, topic, f"CPUs {sorted(cpus)} online"))
    return out


def check_isolation(rt: set[int], cmdline: str) -> list[Finding]:
    """isolcpus / nohz_full of /proc/cmdline against the CPUs of the real-time processes (:func:`rt_cpus`)."""
    if not rt:
        return [
            Finding(
                WARN,
                "isolation",
                "a real-time process of the car graph may run on every CPU (realtime.cpus and cpu_affinity empty): "
                "it shares them with everything else",
            )
        ]
    out = []
    for key, good, bad in (
        ("isolcpus", "the scheduler keeps other tasks off them", "other tasks may be scheduled there"),
        ("nohz_full", "no periodic timer tick on them", "the timer tick interrupts them"),
    ):
        cpus = cmdline_cpus(cmdline, key)
        if cpus is not None and rt <= cpus:
            out.append(Finding(OK, key, f"real-time CPUs {sorted(rt)} in {key}: {good}"))
        else:
            held = "absent" if cpus is None else f"= {sorted(cpus)}"
            out.append(
                Finding(
                    WARN,
                    key,
                    f"real-time CPUs {sorted(rt)} not in {key} ({held}): {bad}; "
                    f"add {key}={','.join(str(c) for c in sorted(rt))} to the kernel command line",
                )
            )
    return out


def check_governors(governors: Mapping[int, str | None], cpus: Iterable[int]) -> list[Finding]:
    """scaling_governor of each CPU in ``cpus`` (None: no cpufreq, the frequency is fixed)."""
    out = []
    for cpu in sorted(set(cpus)):
        gov = governors.get(cpu)
        if gov is None:
            out.append(Finding(OK, f"governor cpu{cpu}", "no cpufreq (fixed frequency or a VM)"))
        elif gov.strip() == "performance":
            out.append(Finding(OK, f"governor cpu{cpu}", "performance"))
        else:
            out.append(
                Finding(
                    WARN,
                    f"governor cpu{cpu}",
                    f"'{gov.strip()}': the frequency ramps up only under load, a control period may start slow; "
                    "expected 'performance'",
                )
            )
    return out


def _by_name(links: Any) -> dict[str, Mapping[str, Any]]:
    if not isinstance(links, list):
        return {}
    return {str(link.get("ifname")): link for link in links if isinstance(link, Mapping)}


def check_can(interfaces: Sequence[CanInterfaceParams], ip_json: str | None) -> list[Finding]:
    """Each interface of deploy.yaml against ``ip -details -json link show``: present, up, bit rate, settings."""
    if not interfaces:
        return [Finding(OK, "can", "no CAN interface configured (can_interfaces empty)")]
    if ip_json is None:
        return [Finding(FAIL, "can", "`ip -details -json link show` could not run; expected iproute2")]
    try:
        links = _by_name(json.loads(ip_json))
    except json.JSONDecodeError as exc:
        return [Finding(FAIL, "can", f"`ip -details -json link show` output is not JSON ({exc.msg})")]
    out = []
    for can in interfaces:
        topic = f"can {can.name}"
        link = links.get(can.name)
        if link is None:
            out.append(Finding(FAIL, topic, f"no such interface (present: {sorted(links)})"))
            continue
        info = link.get("linkinfo") or {}
        kind = info.get("info_kind")
        if kind != "can":
            out.append(Finding(FAIL, topic, f"link kind '{kind}', not a CAN controller (no bit rate to set)"))
            continue
        data = info.get("info_data") or {}
        flags = link.get("flags") or []
        problems: list[tuple[str, str]] = []
        if "UP" not in flags:
            problems.append((FAIL, "down"))
        bitrate = (data.get("bittiming") or {}).get("bitrate")
        if bitrate != can.bitrate:
            problems.append((FAIL, f"bit rate {bitrate} bit/s, expected {can.bitrate}"))
        state = data.get("state")
        if state == "BUS-OFF":
            problems.append((FAIL, "in bus-off"))
        elif state in ("ERROR-PASSIVE", "ERROR-WARNING"):
            problems.append((WARN, f"state {state} (bus errors)"))
        if data.get("restart_ms") != can.restart_ms:
            problems.append((WARN, f"restart-ms {data.get('restart_ms')}, expected {can.restart_ms}"))
        berr = "BERR-REPORTING" in (data.get("ctrlmode") or [])
        if berr != can.berr_reporting:
            problems.append((WARN, f"berr-reporting {'on' if berr else 'off'}, expected the other"))
        if not problems:
            out.append(Finding(OK, topic, f"up, {bitrate} bit/s, restart-ms {can.restart_ms}, state {state}"))
        else:
            level = FAIL if any(p[0] == FAIL for p in problems) else WARN
            out.append(Finding(level, topic, "; ".join(p[1] for p in problems)))
    return out


def check_channels(problems: Sequence[str]) -> list[Finding]:
    """The result of :func:`baja_control.deploy.can_buses.uncovered_channels` as findings."""
    if not problems:
        return [Finding(OK, "can.yaml", "every socketcan bus.channel is in can_interfaces")]
    return [Finding(FAIL, "can.yaml", p) for p in problems]


# -- reading this machine -------------------------------------------------------------------


def _read(path: str | Path) -> str | None:
    try:
        return Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None


def read_governors(root: Path = Path("/sys/devices/system/cpu")) -> dict[int, str | None]:
    out: dict[int, str | None] = {}
    for cpu_dir in sorted(root.glob("cpu[0-9]*")):
        out[int(cpu_dir.name[3:])] = _read(cpu_dir / "cpufreq" / "scaling_governor")
    return out


def ip_links() -> str | None:
    """``ip -details -json link show`` (None when ip is missing or fails)."""
    try:
        done = subprocess.run(
            ["ip", "-details", "-json", "link", "show"], capture_output=True, text=True, timeout=10, check=False
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout if done.returncode == 0 else None


def gather(
    params: DeployParams,
    graph: CarGraph,
    interfaces: Sequence[CanInterfaceParams],
    channel_problems: Sequence[str],
) -> list[Finding]:
    """Every finding for this machine; real-time priorities and CPUs are the car graph's."""
    soft, hard = resource.getrlimit(resource.RLIMIT_RTPRIO)
    mem_soft, _ = resource.getrlimit(resource.RLIMIT_MEMLOCK)
    online = _read("/sys/devices/system/cpu/online") or f"0-{(os.cpu_count() or 1) - 1}"
    governors = read_governors()
    rt = rt_cpus(graph, params)
    return [
        check_rtprio(soft, hard, max_priority(graph), root=os.geteuid() == 0),
        check_memlock(mem_soft),
        check_rt_throttling(
            _read("/proc/sys/kernel/sched_rt_runtime_us"), _read("/proc/sys/kernel/sched_rt_period_us")
        ),
        *check_cpus(params, graph, online),
        *check_isolation(rt, _read("/proc/cmdline") or ""),
        *check_governors(governors, rt or set(governors)),
        *check_channels(channel_problems),
        *check_can(interfaces, ip_links()),
    ]


def exit_code(findings: Iterable[Finding]) -> int:
    """1 if any finding is FAIL, else 0."""
    return 1 if any(f.level == FAIL for f in findings) else 0
