"""Was a graph run what it claims? Counts, losses and timeouts of one run, from the
simulator's report, the recorder's report and the bag's own summary.

A lockstep run claims that every sample was answered in order: each per-sample topic holds
one message per simulated sample, every command is nominal, no lockstep wait timed out and
the recorder lost nothing. A real-time run claims the same of the recorder; its late or
fail-safe answers are counted and reported (they are what a real-time run measures), not a
failure. :func:`check_run` returns the findings; ``problems`` lists what makes the run not
what it claims (``baja graph run`` then exits non-zero).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

#: Topics with one message per control sample (relative names).
PER_SAMPLE = ("sim/state", "sim/truth_block", "control/force_demand")


def _read_yaml(path: Path) -> dict[str, Any]:
    from baja_control.errors import BajaError
    from baja_control.safe_yaml import load_file

    try:
        data = load_file(path, what="run report")
    except BajaError:
        return {}
    return data if isinstance(data, dict) else {}


def bag_counts(bag: Path) -> dict[str, int]:
    """Messages per topic from the MCAP summary (no message is read)."""
    from mcap.reader import make_reader

    counts: dict[str, int] = {}
    from baja_control.infile import open_regular
    from baja_sim.bag.integrity import bag_files

    found = bag_files(bag)  # the one resolver of a bag's files, as every reader
    names = found[1] if found is not None else sorted(Path(bag).glob("*.mcap"))
    for mcap_file in (f for f in names if f.suffix == ".mcap" and f.exists()):
        with open_regular(mcap_file, what="bag file") as fh:
            summary = make_reader(fh).get_summary()
        if summary is None or summary.statistics is None:
            continue
        for cid, n in summary.statistics.channel_message_counts.items():
            topic = summary.channels[cid].topic
            counts[topic] = counts.get(topic, 0) + n
    return counts


def nominal_commands(bag: Path, topic: str) -> tuple[int, dict[int, int]]:
    """(nominal commands, count per fail-safe state) on a DamperCurrentCommand topic."""
    from baja_sim.bag.reader import read_messages

    states: dict[int, int] = {}
    for m in read_messages(bag, [topic]):
        states[int(m.msg.failsafe_state)] = states.get(int(m.msg.failsafe_state), 0) + 1
    return states.pop(0, 0), states


def check_run(bag: Path, run_dir: Path, mode: str, namespace: str = "") -> dict[str, Any]:
    """The findings of one run (see the module docstring)."""
    ns = f"/{namespace.strip('/')}" if namespace.strip("/") else ""
    sim = _read_yaml(run_dir / "simulator_report.yaml")
    from baja_control.errors import FileFormatError
    from baja_control.recording.report import read_report

    problems: list[str] = []
    try:
        rec = read_report(bag)
    except FileFormatError as exc:
        rec = {}
        problems.append(f"the recorder's report is missing or unreadable ({exc}): its losses are unknown")
    counts = bag_counts(bag)
    samples = int(sim.get("samples", -1))
    if samples < 0:
        problems.append("the simulator wrote no report (it did not finish its scenario)")
    lost_total = int(rec.get("lost_total", 0) or 0)
    if lost_total:
        lost = {t: v.get("lost", 0) for t, v in (rec.get("topics") or {}).items() if v.get("lost", 0)}
        problems.append(f"the recorder lost {lost_total} messages: {lost}")
    if int(sim.get("rejected_commands", 0)):
        problems.append(f"the simulator rejected {sim['rejected_commands']} non-finite commands")
    current_topic = f"{ns}/control/damper_current"
    nominal, failsafe = nominal_commands(bag, current_topic) if current_topic in counts else (0, {})
    if mode == "lockstep" and samples >= 0:
        if int(sim.get("lockstep_timeouts", 0)):
            problems.append(f"{sim['lockstep_timeouts']} lockstep waits timed out: stale commands were applied")
        for rel in PER_SAMPLE:
            got = counts.get(f"{ns}/{rel}", 0)
            if got != samples:
                problems.append(f"{ns}/{rel}: {got} messages for {samples} samples")
        if nominal != samples:
            problems.append(
                f"{current_topic}: {nominal} nominal commands for {samples} samples "
                f"(fail-safe commands by state: {failsafe})"
            )
    return {
        "mode": mode,
        "samples": samples,
        "simulator": sim,
        "recorder": rec,
        "messages": counts,
        "nominal_commands": nominal,
        "failsafe_commands": failsafe,
        "problems": problems,
    }


def write_report(path: Path, report: dict[str, Any]) -> None:
    """Write ``report`` as YAML atomically (temp file + rename)."""
    tmp = path.with_name(path.name + ".part")
    tmp.write_text(yaml.safe_dump(report, sort_keys=False), encoding="utf-8")
    tmp.replace(path)
