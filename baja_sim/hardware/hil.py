"""Hardware-in-the-loop rehearsal without the simulator: a recorded drive as CAN logger
frames -> the car's daq_bridge -> control_stack -> the car's damper_driver -> the board's
command frames, checked against the offline control chain on the same samples.

:func:`run_hil` starts two processes (every one stopped by PID at the end, loopback only):
``control_stack`` (the composed controllers, as on the car, with the bag's parameter files:
those ``baja replay --mode controller`` uses) and the rig (:mod:`baja_sim.hardware.hil_rig`:
simulated logger, ``daq_bridge``, ``damper_driver`` and the simulated board in one process,
because python-can's ``virtual`` bus links only the buses of one process). The rig's record
is then evaluated by :func:`evaluate`:

- the offline chain (:func:`baja_control.graph.chain.build_chain`, built as the two nodes
  build theirs) is stepped on exactly the samples the bridge published (their values and
  stamps), with the node's own checks (``frame_problem``): the expected current per stamp;
- each command frame the driver put on the bus is tied to the command that caused it (its
  stamp), so sample and frame are aligned exactly, never by position; the frame's currents
  (decoded with the board's DBC) are compared with the expected ones:
  ``max_current_diff_a``. Its bound is the frame's round-off: the DBC's 1 mA step, rounded
  to nearest, so at most 0.5 mA (:func:`current_tolerance_a`);
- ``latency_p50_ms`` / ``latency_p99_ms``: from the moment the last frame of a logger cycle
  was put on the bus to the moment the command frame answering that sample was, both on the
  rig's monotonic clock;
- ``failsafe_commands``: command frames carrying a fail-safe (the damper controller's, or
  the driver's own) while the drive was still being played; after the last logger frame
  the watchdog's fail-safe is expected, and ``failsafe_after_stop_ms`` says when its first
  frame went out.
"""

from __future__ import annotations

import json
import sys
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from baja_control.errors import BajaError, DataError, missing_file

#: What a HIL run writes into its work directory (and only this is ever cleared).
WORK_ENTRIES = (
    "run",
    "logs",
    "record.json",
    "bag_overrides.yaml",
    "hil_params.yaml",
    "vehicle.yaml",
    "vehicle_link.yaml",
)
#: Time between two "playing" lines while the rig plays the drive [s].
PROGRESS_INTERVAL_S = 5.0
NOMINAL = 0  # baja_msgs/DamperCurrentCommand STATE_NOMINAL
DRIVER_OK = 0  # baja_control.drivers.damper_can.DriverState.OK


def current_tolerance_a(dbc: Any) -> float:
    """The most a command frame's current can differ from the command [A]: half the DBC's
    step (cantools rounds to nearest), plus float round-off."""
    return 0.5 * float(dbc.current_resolution_a) + 1e-9


def _node_params(files: list[Path], cls: Any, node: str) -> Any:
    from baja_control.params.loader import load_params_files

    return load_params_files(list(files), cls, node)


def offline_currents(published: list[dict[str, Any]], files: dict[str, list[Path]]) -> dict[int, np.ndarray]:
    """The offline chain's current [A] per stamp [ns] for the published samples, in order.

    Built as the nodes build theirs: the system controller's estimator and law from its
    parameters (``build_chain(vehicle, control=...)``), the damper controller's core from its
    own (``build_chain(vehicle, damper=...)``); a sample the system controller would reject
    (``frame_problem``) gets no current, as on the car."""
    from baja_control.control.params import SystemControllerParams
    from baja_control.damper_controller import DamperControllerParams, DamperDemand
    from baja_control.estimation import StateEstimator
    from baja_control.graph.chain import build_chain
    from baja_control.graph.node_params import DamperControllerNodeParams, SystemControllerNodeParams
    from baja_control.graph.validation import frame_problem
    from baja_control.sensing import SensorFrame
    from baja_control.vehicle import load_vehicle_description

    sp = _node_params(files["system_controller"], SystemControllerNodeParams, "system_controller")
    dp = _node_params(files["damper_controller"], DamperControllerNodeParams, "damper_controller")
    sp = sp.replace(graph=sp.graph.replace(estimator="sensors"))
    system_chain = build_chain(
        load_vehicle_description(sp.graph.vehicle_file), control=sp.narrow(SystemControllerParams), estimator="sensors"
    )
    damper = build_chain(
        load_vehicle_description(dp.graph.vehicle_file), damper=dp.narrow(DamperControllerParams)
    ).damper
    est_core, system = system_chain.estimator, system_chain.system
    if not isinstance(est_core, StateEstimator):  # build_chain(estimator="sensors") gives one
        raise BajaError("hil: the offline chain has no sensor estimator")
    out: dict[int, np.ndarray] = {}
    for row in published:
        v = row["values"]
        stamp = int(row["stamp_ns"])
        t = stamp // 1_000_000_000 + (stamp % 1_000_000_000) * 1e-9  # as convert.to_seconds reads the stamp
        frame = SensorFrame(
            time_s=t,
            body_accel_mps2=np.asarray(v["body_accel_mps2"], dtype=float).reshape(3, 3),
            wheel_accel_mps2=np.asarray(v["wheel_accel_mps2"], dtype=float),
            damper_pot_m=np.asarray(v["damper_pot_m"], dtype=float),
            rack_pot_m=float(v["rack_pot_m"]),
            gyro_radps=np.asarray(v["gyro_radps"], dtype=float),
            imu_euler_rad=np.asarray(v["imu_euler_rad"], dtype=float),
            imu_rate_radps=np.asarray(v["imu_rate_radps"], dtype=float),
            imu_accel_mps2=np.asarray(v["imu_accel_mps2"], dtype=float),
        )
        if frame_problem(frame, sp.graph.limits) is not None:
            continue
        est = est_core.step(frame)
        cmd = system.step(est)
        accel = getattr(est, "damper_accel_mps2", None)
        dcmd = damper.step(
            DamperDemand(
                t,
                t,
                np.asarray(cmd.mr_force_axial_n, dtype=float),
                np.asarray(est.damper_velocity_mps, dtype=float),
                np.zeros(4) if accel is None else np.asarray(accel, dtype=float),
            )
        )
        out[stamp] = np.asarray(dcmd.current_a, dtype=float)
    return out


def _percentile_ms(values: list[float], q: float) -> float | None:
    return float(np.percentile(np.asarray(values) * 1e3, q)) if values else None


def evaluate(record: dict[str, Any], files: dict[str, list[Path]], damper_dbc: Any) -> dict[str, Any]:
    """The figures of a rig record (see the module doc)."""
    expected = offline_currents(record["published"], files)
    played = record["played"]
    last_in = dict(zip((int(t) for t in played["ticks"]), played["last_s"]))
    in_of_stamp = {int(r["stamp_ns"]): last_in.get(int(r["ticks"])) for r in record["published"]}
    t_stop = played["last_s"][-1] if played["last_s"] else None
    answered: dict[int, tuple[float, np.ndarray]] = {}
    during = {"damper_controller": 0, "damper_driver": 0}
    after_stop = []
    for t, stamp, state, driver_state, data in record["frames"]:
        cmd = damper_dbc.decode_command(bytes.fromhex(data))
        driver_failsafe = driver_state != DRIVER_OK and stamp is not None
        if (state not in (None, NOMINAL)) or driver_failsafe:
            if t_stop is not None and t <= t_stop:
                during["damper_driver" if driver_failsafe else "damper_controller"] += 1
            elif state not in (None, NOMINAL):
                after_stop.append((t, cmd.current_a))
            continue
        if stamp is not None and stamp not in answered:
            answered[stamp] = (t, np.asarray(cmd.current_a, dtype=float))
    last_stamp = int(record["published"][-1]["stamp_ns"]) if record["published"] else None
    diffs, latencies = [], []
    for stamp, (t, current) in answered.items():
        want = expected.get(stamp)
        if want is None:
            continue
        diffs.append(float(np.max(np.abs(current - want))))
        t_in = in_of_stamp.get(stamp)
        if t_in is not None:
            latencies.append(t - t_in)
    cpu = record.get("cpu", {})
    start, end = cpu.get("start", {}), cpu.get("end", {})
    cycles = max(int(record["cycles_played"]), 1)
    period_ms = float(record["period_s"]) * 1e3

    def per_period(key: str) -> float | None:
        if start.get(key) is None or end.get(key) is None:
            return None
        return (end[key] - start[key]) * 1e3 / cycles

    wall = (end.get("wall_s", 0.0) - start.get("wall_s", 0.0)) if start and end else None
    rig_ms, stack_ms = per_period("rig_s"), per_period("control_stack_s")
    out: dict[str, Any] = {
        "samples": len(diffs),
        "max_current_diff_a": max(diffs) if diffs else None,
        "latency_p50_ms": _percentile_ms(latencies, 50),
        "latency_p99_ms": _percentile_ms(latencies, 99),
        "failsafe_commands": sum(during.values()),
        "failsafe_commands_by_source": during,
        "current_tolerance_a": current_tolerance_a(damper_dbc),
        "cycles_played": record["cycles_played"],
        "samples_in_drive": record["samples_in_drive"],
        "samples_published": len(record["published"]),
        "samples_expected": len(expected),
        "samples_unanswered": len([s for s in expected if s not in answered]),
        "latency_max_ms": max(latencies) * 1e3 if latencies else None,
        "failsafe_after_stop_ms": (after_stop[0][0] - t_stop) * 1e3 if after_stop and t_stop is not None else None,
        "failsafe_after_last_stamp_ms": (
            (after_stop[0][0] - (last_stamp - record["clock_offset_ns"]) * 1e-9) * 1e3
            if after_stop and last_stamp is not None and "clock_offset_ns" in record
            else None
        ),
        "failsafe_current_a": list(after_stop[0][1]) if after_stop else None,
        "failsafe_frames_after_stop": len(after_stop),
        "cpu_ms_per_period": {"rig": rig_ms, "control_stack": stack_ms, "period_ms": period_ms},
        "cpu_percent_of_a_core": {
            "rig": None if rig_ms is None else 100.0 * rig_ms / period_ms,
            "control_stack": None if stack_ms is None else 100.0 * stack_ms / period_ms,
        },
        "play_wall_s": wall,
        "bridge_counters": record["bridge"],
        "driver_counters": record["driver"],
        "board": record["board"],
        "driver_transitions": record.get("driver_transitions", []),
        "saturated_values": record["saturated_values"],
    }
    return out


def run_hil(
    bag: str | Path,
    work: str | Path | None = None,
    stop_after_s: float | None = None,
    tail_s: float = 0.5,
    startup_timeout_s: float = 120.0,
    namespace: str = "",
    force: bool = False,
    params_files: tuple[str | Path, ...] = (),
    python: str = sys.executable,
    vehicle_files: tuple[str | Path, ...] = (),
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Play ``bag`` through the car's CAN nodes and controllers; the figures (see the module
    doc). ``work`` (default: in the state directory, :func:`baja_sim.bag.workdir.default_work_dir`)
    holds the run files, the logs and
    the rig's record; only what an earlier HIL run wrote there is cleared. ``params_files``
    go last to every process (and to the offline chain): e.g. other timeouts; ``vehicle_files``
    are laid over the recorded car for the controllers, the driver and the offline chain.
    ``progress`` receives a line per stage and, while the drive plays, one per
    :data:`PROGRESS_INTERVAL_S`."""
    from baja_control.drivers.damper_frames import DamperDbc
    from baja_control.params.paths import resolve_config
    from baja_sim.bag.measured import load_measured
    from baja_sim.bag.replay import _param_files
    from baja_sim.bag.workdir import default_work_dir, prepare_work_dir
    from baja_sim.desk_graph.bringup import NODE_MODULES, activate_managed, process_files
    from baja_sim.hardware.hil_rig import cpu_seconds
    from baja_sim.process_group import ProcessGroup, ros_env

    bag = Path(bag).resolve()
    drive = load_measured(bag, namespace)  # a one-line error for a bag that cannot be played, before anything starts
    if stop_after_s is not None and not (0.0 < stop_after_s):
        raise DataError(f"--stop-after-s: value {stop_after_s!r} s; expected > 0")
    work = prepare_work_dir(
        work if work is not None else default_work_dir(bag, "hil"),
        WORK_ENTRIES,
        "hil",
        protected=[bag],
        force=force,
    )
    extra = tuple(Path(p).resolve() for p in params_files)
    for p in extra:
        if not p.is_file():
            raise DataError(missing_file("--params-file", p, "expected a ROS parameter file"))
    files = _param_files(bag, work, extra, tuple(Path(p).resolve() for p in vehicle_files))
    tag = uuid.uuid4().hex[:8]
    hil_params = work / "hil_params.yaml"
    hil_params.write_text(
        yaml.safe_dump(
            {
                "/**/daq_bridge": {
                    "ros__parameters": {"bus": {"interface": "virtual", "channel": f"hil-logger-{tag}"}}
                },
                "/**/damper_driver": {
                    "ros__parameters": {"bus": {"interface": "virtual", "channel": f"hil-board-{tag}"}}
                },
            },
            sort_keys=False,
        )
    )
    ns_args = ["-r", f"__ns:=/{namespace.strip('/')}"] if namespace.strip("/") else []
    stack_cmd = [python, "-m", NODE_MODULES["control_stack"], "--ros-args", *ns_args]
    for f in process_files(files, "control_stack"):
        stack_cmd += ["--params-file", str(f)]
    daq = f"/{namespace.strip('/')}/sensors/daq" if namespace.strip("/") else "/sensors/daq"
    # the car's input (sensors/daq) from the sensor estimator; reliable, so the comparison sees every sample
    stack_cmd += [
        "-p",
        "graph.sensor_input:=daq",
        "-p",
        "graph.estimator:=sensors",
        "-p",
        f"qos_overrides.{daq}.subscription.reliability:=reliable",
    ]
    record_path = work / "record.json"
    say = progress or (lambda text: None)
    group = ProcessGroup(work / "logs")
    t0 = time.monotonic()
    try:
        say(f"starting the control stack (work directory {work})")
        stack = group.start("control_stack", stack_cmd, env=ros_env())
        # the managed damper controller: configured and activated as on the car, before any frame
        activate_managed(("damper_controller",), python=python, namespace=namespace, timeout_s=startup_timeout_s)
        rig_cmd = [
            python,
            "-m",
            "baja_sim.hardware.hil_rig",
            "--bag",
            str(bag),
            "--out",
            str(record_path),
            "--namespace",
            namespace,
            "--tail-s",
            str(tail_s),
            "--start-timeout-s",
            str(startup_timeout_s),
            "--watch-pid",
            str(stack.pid),
        ]
        if stop_after_s is not None:
            rig_cmd += ["--stop-after-s", str(stop_after_s)]
        rig_cmd += [
            "--ros-args",
            *ns_args,
            "--params-file",
            str(resolve_config("can.yaml")),
            "--params-file",
            str(hil_params),
        ]
        for p in extra:
            rig_cmd += ["--params-file", str(p)]
        if vehicle_files:  # the driver's car as the controllers'
            rig_cmd += ["--params-file", str(work / "vehicle_link.yaml")]
        span = (
            float(drive.time_s[-1] - drive.time_s[0])
            if stop_after_s is None
            else min(stop_after_s, float(drive.time_s[-1] - drive.time_s[0]))
        )
        say(f"damper controller active; the rig plays {span:.1f} s of the drive as logger frames")
        rig = group.start("hil_rig", rig_cmd, env=ros_env())
        budget = startup_timeout_s + float(drive.time_s[-1] - drive.time_s[0]) + tail_s + 30.0
        t_play, t_said = time.monotonic(), time.monotonic()
        while rig.poll() is None and time.monotonic() - t0 < budget:
            if time.monotonic() - t_said >= PROGRESS_INTERVAL_S:
                t_said = time.monotonic()
                say(f"playing: {t_said - t_play:.0f} s elapsed of about {span + tail_s:.0f} s")
            if stack.poll() is not None:
                raise BajaError(
                    f"hil: control_stack exited early (code {stack.returncode}): "
                    f"{_last_line(group.log('control_stack'))}"
                )
            time.sleep(0.1)
        if rig.poll() is None:
            raise BajaError(f"hil: the rig did not finish within {budget:.0f} s: {_last_line(group.log('hil_rig'))}")
        stack_cpu = cpu_seconds(stack.pid)
    finally:
        group.close()
    if rig.returncode != 0 or not record_path.is_file():
        raise BajaError(
            f"hil: the rig failed (code {rig.returncode}): {_last_line(group.log('hil_rig'))} "
            f"(log: {work / 'logs' / 'hil_rig.log'})"
        )
    say("the rig finished; checking the board's currents against the offline chain")
    record = json.loads(record_path.read_text())
    if not record.get("ok"):
        raise BajaError(f"hil: {_last_line(group.log('hil_rig'))} (log: {work / 'logs' / 'hil_rig.log'})")
    result = evaluate(record, files, DamperDbc(resolve_config("can/damper_driver.dbc")))
    result.update(
        {
            "bag": str(bag),
            "work": str(work),
            "wall_s": time.monotonic() - t0,
            "control_stack_cpu_total_s": stack_cpu,
            "stop_after_s": stop_after_s,
            "parameter_files": [str(f) for f in process_files(files, "control_stack")],
        }
    )
    return result


def _last_line(log: str) -> str:
    """The last error-looking line of a log (else its last line): the one-line reason."""
    lines = [ln.strip() for ln in log.splitlines() if ln.strip()]
    errors = [ln for ln in lines if "error" in ln.lower()]
    return (errors or lines or ["(no output)"])[-1][:400]
