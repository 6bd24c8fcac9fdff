"""Controller replay: a bag's sensor samples through the real controller processes, on sim time.

:func:`replay_controller` starts ``damper_controller`` and ``system_controller`` (each
a separate process, ``use_sim_time:=true``) and the :mod:`baja_sim.sim_nodes.bag_player`
node, which plays the samples in lockstep (clock, four sensor messages, wait for the
current command) and records the controllers' outputs to ``<work>/outputs``. Then
:func:`compare_commands` compares them with the commands already in the bag, by stamp.

Parameters: a bag recorded by ``baja graph run`` carries ``run/overrides.yaml`` and
``run/vehicle.yaml``; they are used (the vehicle file path rewritten to the bag's copy)
on top of the bag's own copies of control.yaml / sensors.yaml / graph.yaml
(``run/NN-*.yaml``, written by ``baja graph run``) or, for bags without them, those of
the config search path (then a changed config changes the replay). Other bags (imports) use
the configuration files as ``baja graph run`` would.
Extra ``params_files`` go last (e.g. another control law: "what would it command"); with
``vehicle_files`` the controllers run on the recorded car with those files laid over it.

The controllers are deterministic functions of their inputs and parameters, so a
replay of a recorded lockstep run reproduces its commands; the stated tolerance
(default 1e-6 A, 1e-6 N) only absorbs float formatting of parameter files.
The replay starts at the first sample the recorded controller answered (the bag's
first force demand), so both see the same input sequence.

Pure Python (subprocess); the nodes are the ROS part.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from baja_control.errors import BajaError, DataError
from baja_sim.bag.measured import load_measured, topic_name
from baja_sim.bag.reader import open_reader, read_messages

CONTROLLERS = ("damper_controller", "system_controller")
#: What a controller replay writes into its work directory (and only this is ever cleared).
WORK_ENTRIES = ("run", "logs", "outputs", "bag_overrides.yaml", "vehicle.yaml", "vehicle_link.yaml")

#: Time between two "playing" lines while the bag plays [s].
PROGRESS_INTERVAL_S = 5.0


def commands_by_stamp(bag: str | Path, topic: str) -> dict[int, Any]:
    """Messages of ``topic`` keyed by header stamp [ns]; the last one wins (a watchdog
    command can share a stamp with the demand-driven one that follows it)."""
    out: dict[int, Any] = {}
    for m in read_messages(bag, [topic]):
        st = m.msg.header.stamp
        out[st.sec * 1_000_000_000 + st.nanosec] = m.msg
    return out


def first_command_ns(bag: str | Path, namespace: str = "") -> int | None:
    topic = topic_name("control/force_demand", namespace)
    reader = open_reader(bag)
    try:
        if not any(c.topic == topic for c in reader.connections):
            return None
    finally:
        reader.close()
    stamps = sorted(commands_by_stamp(bag, topic))
    return stamps[0] if stamps else None


def compare_commands(
    recorded_bag: str | Path,
    replayed_bag: str | Path,
    namespace: str = "",
    tolerance_a: float = 1e-6,
    tolerance_n: float = 1e-6,
    until_ns: int | None = None,
) -> dict[str, Any]:
    """Per-stamp differences between the recorded and replayed current commands and force demands
    (only stamps before ``until_ns`` when given: e.g. up to the first input sample the bag lost)."""
    out: dict[str, Any] = {"tolerance_a": tolerance_a, "tolerance_n": tolerance_n}
    ok = True
    for key, topic, field, tol in (
        ("current", "control/damper_current", "current_a", tolerance_a),
        ("force_demand", "control/force_demand", "mr_axial_force_n", tolerance_n),
    ):
        rec = commands_by_stamp(recorded_bag, topic_name(topic, namespace))
        rep = commands_by_stamp(replayed_bag, topic_name(topic, namespace))
        common = sorted(s for s in set(rec) & set(rep) if until_ns is None or s < until_ns)
        if not common:
            out[key] = {"recorded": len(rec), "replayed": len(rep), "common": 0}
            ok = False
            continue
        a = np.array([getattr(rec[s], field) for s in common], dtype=float)
        b = np.array([getattr(rep[s], field) for s in common], dtype=float)
        diff = np.abs(a - b)
        worst = int(np.argmax(diff.max(axis=1)))
        entry: dict[str, Any] = {
            "recorded": len(rec),
            "replayed": len(rep),
            "common": len(common),
            "only_recorded": len(set(rec) - set(rep)),
            "only_replayed": len(set(rep) - set(rec)),
            "max_abs_diff": float(diff.max()),
            "rms_diff": float(np.sqrt(np.mean(diff**2))),
            "worst_stamp_s": common[worst] * 1e-9,
            "within_tolerance": bool(diff.max() <= tol),
        }
        if key == "current":
            sat = [np.array(rec[s].saturated_high) != np.array(rep[s].saturated_high) for s in common]
            entry["saturation_flag_mismatches"] = int(np.sum(sat))
        ok = ok and entry["within_tolerance"]
        out[key] = entry
    out["reproduced"] = ok
    return out


def commanded(replayed_bag: str | Path, stamps_ns: set[int], namespace: str = "") -> dict[str, Any]:
    """What the controllers commanded on the drive: currents, saturation, fail-safe, mode switches."""
    cur = commands_by_stamp(replayed_bag, topic_name("control/damper_current", namespace))
    dem = commands_by_stamp(replayed_bag, topic_name("control/force_demand", namespace))
    keys = sorted(s for s in cur if s in stamps_ns)
    if not keys:
        return {"commands": 0}
    c = np.array([cur[s].current_a for s in keys], dtype=float)
    hi = np.array([cur[s].saturated_high for s in keys], dtype=bool)
    lo = np.array([cur[s].saturated_low for s in keys], dtype=bool)
    dkeys = sorted(s for s in dem if s in stamps_ns)
    modes = [(dem[s].control_mode, dem[s].strategy_state) for s in dkeys]
    switches = sum(1 for a, b in pairwise(modes) if a != b)
    return {
        "commands": len(keys),
        "mean_current_a": c.mean(axis=0),
        "max_current_a": c.max(axis=0),
        "rms_current_a": np.sqrt(np.mean(c**2, axis=0)),
        "saturated_high_pct": 100.0 * hi.mean(axis=0),
        "saturated_low_pct": 100.0 * lo.mean(axis=0),
        "failsafe_commands": int(sum(cur[s].failsafe_state != 0 for s in keys)),
        "mode_switches": switches,
        "modes_seen": sorted({f"mode {m}/strategy {s}" for m, s in modes}),
    }


def vehicle_link(files: list[Path], work: Path, overlays: tuple[Path, ...]) -> Path:
    """``work/vehicle_link.yaml``: every node that reads ``graph.vehicle_file`` pointed at
    ``work/vehicle.yaml``, the car the run's files name (``graph.vehicle_file`` of the system
    controller's ``files``, later files winning) with ``overlays`` laid over it in order
    (:mod:`baja_sim.desk_graph.vehicle_link`)."""
    from baja_control.params import node_section, read_yaml
    from baja_sim.desk_graph.vehicle_link import merged_car, write_vehicle_link

    named = None
    for f in files:
        try:
            graph = node_section(read_yaml(f) or {}, "system_controller", str(f)).get("graph")
        except BajaError:  # no section for the node in this file
            continue
        if isinstance(graph, dict) and graph.get("vehicle_file"):
            named = Path(str(graph["vehicle_file"]))
    if named is None:
        raise DataError(f"{work}: the run's parameter files name no graph.vehicle_file for the --vehicle overlays")
    return write_vehicle_link(merged_car([named, *overlays]), work, force=True)  # work: this tool's own directory


def _param_files(
    bag: Path, work: Path, extra: tuple[Path, ...], overlays: tuple[Path, ...] = ()
) -> dict[str, list[Path]]:
    """Each node's parameter files of a replay of ``bag`` (see the module doc), ``extra`` last;
    with vehicle ``overlays`` the controllers' car is the run's with them laid over it
    (:func:`vehicle_link`, after ``extra``)."""
    from baja_sim.desk_graph.bringup import GraphRun, write_run_files

    files = write_run_files(GraphRun(bag=work / "unused"), work / "run")
    over = bag / "run" / "overrides.yaml"
    if over.is_file():
        from baja_control.params.loader import read_yaml

        data = read_yaml(over) or {}
        if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
            raise DataError(f"{over}: expected a parameter file ('/<node>: {{ros__parameters: ...}}')")
        vehicle = bag / "run" / "vehicle.yaml"
        for node in data.values():
            graph = (node.get("ros__parameters") or {}).get("graph")
            if isinstance(graph, dict) and "vehicle_file" in graph:
                if not vehicle.is_file():
                    raise DataError(f"{bag}: run/overrides.yaml names a vehicle file, but run/vehicle.yaml is missing")
                graph["vehicle_file"] = str(vehicle.resolve())
        rewritten = work / "bag_overrides.yaml"
        rewritten.write_text(yaml.safe_dump(data, sort_keys=False))
        default_over = work / "run" / "overrides.yaml"
        copies = sorted((bag / "run").glob("[0-9][0-9]-*.yaml"))
        if copies:  # the bag kept the configuration files it was recorded with: use them
            files = {n: [*copies, rewritten] for n in files}
        else:
            files = {n: [rewritten if f == default_over else f for f in fs] for n, fs in files.items()}
    files = {n: [*fs, *extra] for n, fs in files.items()}
    if overlays:
        link = vehicle_link(files["system_controller"], work, overlays)
        files = {n: [*fs, link] for n, fs in files.items()}
    return files


def replay_controller(
    bag: str | Path,
    work: str | Path | None = None,
    params_files: tuple[Path, ...] = (),
    namespace: str = "",
    vehicle_files: tuple[Path, ...] = (),
    tolerance_a: float = 1e-6,
    tolerance_n: float = 1e-6,
    sample_timeout_s: float = 5.0,
    startup_timeout_s: float = 60.0,
    allow_incomplete: bool = False,
    python: str = sys.executable,
    force: bool = False,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Replay ``bag`` through the controllers; ``work`` (default: in the state directory,
    :func:`baja_sim.bag.workdir.default_work_dir`)
    holds the run files, logs and outputs. Only what an earlier replay wrote there is
    cleared (:mod:`baja_sim.bag.workdir`): an existing directory of the user's is
    refused unless ``force`` (then nothing in it is deleted), and never one overlapping the bag.
    ``progress`` receives a line per stage and, while the bag plays, one per
    :data:`PROGRESS_INTERVAL_S`."""
    from baja_sim.bag.workdir import default_work_dir, prepare_work_dir
    from baja_sim.desk_graph.bringup import NODE_MODULES, activate_managed
    from baja_sim.process_group import ProcessGroup, ros_env

    bag = Path(bag).resolve()
    start = first_command_ns(bag, namespace)
    drive = load_measured(bag, namespace, start_ns=start, allow_incomplete=allow_incomplete)  # checks first
    work = prepare_work_dir(
        work if work is not None else default_work_dir(bag, "replay"),
        WORK_ENTRIES,
        "replay",
        protected=[bag],
        force=force,
    )
    files = _param_files(bag, work, tuple(Path(p) for p in params_files), tuple(Path(p) for p in vehicle_files))
    ns_args = ["-r", f"__ns:=/{namespace.strip('/')}"] if namespace.strip("/") else []
    from baja_sim.bag.measured import DAQ_TOPIC, sensor_topics
    from baja_sim.bag.measured import topic_name as _full

    reader = open_reader(bag)
    try:  # the system controller listens where the bag's samples are
        sensor_input = (
            "daq" if _full(DAQ_TOPIC, namespace) in sensor_topics(reader.connections, namespace) else "per_sensor"
        )
    finally:
        reader.close()
    out_bag = work / "outputs"
    t0 = time.monotonic()
    say = progress or (lambda text: None)
    group = ProcessGroup(work / "logs")
    try:
        say(f"starting {', '.join(CONTROLLERS)} (work directory {work})")
        for node in CONTROLLERS:
            cmd = [python, "-m", NODE_MODULES[node], "--ros-args", *ns_args]
            for f in files[node]:
                cmd += ["--params-file", str(f)]
            extra = ["-p", "graph.max_future_stamp_s:=1.0"]  # sim time: stamps may lead the /clock received
            if node == "system_controller":  # lockstep replay must not lose a sample: reliable sensor input
                extra += ["-p", f"graph.sensor_input:={sensor_input}"]
                for rel in ("sensors/daq", "sensors/suspension", "sensors/accelerometers", "imu/data", "gyro/data"):
                    extra += ["-p", f"qos_overrides.{_full(rel, namespace)}.subscription.reliability:=reliable"]
            group.start(node, [*cmd, "-p", "use_sim_time:=true", *extra], env=ros_env())
        activate_managed(("damper_controller",), python, namespace, startup_timeout_s)  # a managed node
        player_cmd = [
            python,
            "-m",
            "baja_sim.sim_nodes.bag_player",
            "--bag",
            str(bag),
            "--out",
            str(out_bag),
            "--namespace",
            namespace,
            "--sample-timeout",
            str(sample_timeout_s),
            "--startup-timeout",
            str(startup_timeout_s),
        ]
        if start is not None:
            player_cmd += ["--start-ns", str(start)]
        if allow_incomplete:
            player_cmd += ["--allow-incomplete"]
        say(f"controllers active; playing {len(drive)} samples in lockstep")
        player = group.start("bag_player", [*player_cmd, "--ros-args", *ns_args], env=ros_env())
        budget = startup_timeout_s + 30.0 + len(drive) * (sample_timeout_s + 0.05)
        t_play = t_said = time.monotonic()
        while player.poll() is None and time.monotonic() - t0 < budget:
            if time.monotonic() - t_said >= PROGRESS_INTERVAL_S:
                t_said = time.monotonic()
                say(f"playing: {t_said - t_play:.0f} s elapsed")
            for node, proc in zip(CONTROLLERS, group._procs):
                if proc[1].poll() is not None:
                    raise BajaError(
                        f"replay: {node} exited early (code {proc[1].returncode}):\n{group.log(node)[-2000:]}"
                    )
            time.sleep(0.1)
        if player.poll() is None:
            raise BajaError(
                f"replay: the player did not finish within {budget:.0f} s:\n{group.log('bag_player')[-2000:]}"
            )
        log = group.log("bag_player")
        if player.returncode != 0:
            raise BajaError(f"replay: bag_player failed (code {player.returncode}):\n{log[-3000:]}")
    finally:
        group.close()
    lines = [ln for ln in log.splitlines() if ln.startswith("{")]
    played = json.loads(lines[-1]) if lines else {}
    result: dict[str, Any] = {
        "bag": str(bag),
        "outputs": str(out_bag),
        "samples": len(drive),
        "start_s": drive.time_s[0],
        "end_s": drive.time_s[-1],
        "player": played,
        "skipped_incomplete_samples_s": [s * 1e-9 for s in drive.skipped_ns],
        "missing_sample_holes_s": list(drive.holes_s),
        "wall_s": time.monotonic() - t0,
        "parameter_files": {n: [str(f) for f in fs] for n, fs in files.items() if n in CONTROLLERS},
    }
    say("the player finished; comparing the commands")
    stamps = {int(s) for s in drive.stamps_ns}
    result["commanded"] = commanded(out_bag, stamps, namespace)
    if start is not None:
        result["regression"] = compare_commands(bag, out_bag, namespace, tolerance_a, tolerance_n)
        losses = [int(round(a * 1e9)) for a, _b in drive.holes_s] + list(drive.skipped_ns)
        if losses:  # the recorded controller saw samples the bag lost: it can only agree up to there
            first = min(losses)
            result["regression_before_first_input_loss"] = {
                "until_s": first * 1e-9,
                **compare_commands(bag, out_bag, namespace, tolerance_a, tolerance_n, first),
            }
    return result
