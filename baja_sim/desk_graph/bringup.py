"""One-command bringup of the graph: every node a separate process, then the bag.

:func:`run_graph` writes the run's parameter overrides (from the command line)
and a derived vehicle file, starts recorder, damper controller, system
controller, sensor emulator and finally the simulator (each with
``--ros-args --params-file ...``); with ``hardware_sim`` also, after the controllers, the
car's damper driver with a simulated current-driver board in its process
(``damper_driver_sim``: ``config/can.yaml``'s parameters, a virtual CAN channel of its own
for the run), which turns ``control/damper_current`` into frames and publishes the board's
``damper/feedback`` (recorded; the simulator's plant still takes the commanded currents).
It configures and activates the managed (lifecycle) nodes with ``lifecycle_manager``
before the simulator starts (a node that fails to configure ends the run with its one-line
reason), waits for the simulator to finish its scenario, stops the others with SIGINT
(then SIGTERM, SIGKILL, each bounded), and checks that the bag is closed and readable.
The run's parameter files and node logs are copied into ``<bag>/run/`` so a bag documents
how it was made; with ``hardware_sim`` the run report has the board's figures
(:mod:`baja_sim.desk_graph.board_figures`).

Pure Python (subprocess); the nodes themselves are the ROS part. The ROS
environment (LOCALHOST discovery, domain, log dir) is inherited, with safe
defaults (see :func:`baja_sim.process_group.ros_env`).
"""

from __future__ import annotations

import shutil
import sys
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from baja_control.errors import BajaError, ConfigError, missing_file
from baja_control.names import PLANT_OF_DAMPER, SCENARIOS, Estimator
from baja_control.params import dump_params, load_params
from baja_control.params.paths import resolve_config
from baja_sim.process_group import ProcessGroup, ros_env

#: Process name -> module run with ``python -m`` (``ros2 run baja <name>`` on an install).
NODE_MODULES: dict[str, str] = {
    "recorder": "baja_control.nodes.recorder",
    "control_stack": "baja_control.nodes.control_stack",
    "damper_controller": "baja_control.nodes.damper_controller",
    "system_controller": "baja_control.nodes.system_controller",
    "sensor_emulator": "baja_sim.sim_nodes.sensor_emulator",
    "vehicle_simulator": "baja_sim.sim_nodes.vehicle_simulator",
    "damper_driver_sim": "baja_sim.sim_nodes.damper_driver_sim",
}
#: The module that drives managed nodes through their transitions (``lifecycle_manager``).
LIFECYCLE_MANAGER = "baja_control.nodes.lifecycle_manager"
#: The managed (lifecycle) nodes each process runs: configured and activated after start.
MANAGED_NODES = {
    "control_stack": ("damper_controller",),
    "damper_controller": ("damper_controller",),
    "damper_driver_sim": ("damper_driver",),
}
#: Start order (consumers first, the simulator, which paces everything, last), with the
#: controllers composed in one process (the default) or each in its own.
COMPOSED_ORDER = ("recorder", "control_stack", "sensor_emulator", "vehicle_simulator")
STANDALONE_ORDER = ("recorder", "damper_controller", "system_controller", "sensor_emulator", "vehicle_simulator")
START_ORDER = COMPOSED_ORDER
#: The process of the damper driver with the simulated board (``hardware_sim``), started
#: after the controllers, before the sensor emulator and the simulator.
HARDWARE_SIM_PROCESS = "damper_driver_sim"
#: The parameter sections (ROS node names) each process reads.
NODES_OF_PROCESS = {
    "control_stack": ("system_controller", "damper_controller"),
    HARDWARE_SIM_PROCESS: ("damper_driver",),
}
#: Lockstep: how far a stamp may run ahead of a controller's (sim) clock [s].
LOCKSTEP_FUTURE_TOLERANCE_S = 1.0


@dataclass(frozen=True)
class GraphRun:
    """What to run; None keeps the value of the configuration files."""

    bag: Path
    scenario: str = "ride"
    mode: str = "lockstep"
    duration_s: float | None = None
    speed_kmh: float | None = None
    road: str | None = None
    seed: int | None = None
    control: str | None = None
    gain_nspm: float | None = None
    bias: float | None = None
    damper: str = "ideal"
    estimator: str | None = None
    c_fac: float | None = None
    namespace: str = ""
    config_dir: Path | None = None
    extra_params: tuple[Path, ...] = ()
    #: vehicle files laid over the configuration's vehicle.yaml, in order (later wins)
    vehicle_files: tuple[Path, ...] = ()
    startup_timeout_s: float = 60.0
    composed: bool = True  # system + damper controller in one process (control_stack)
    sensor_input: str = "daq"  # sensors/daq, or the four per-sensor topics ("per_sensor")
    #: SCHED_FIFO priority of the controller process(es) (chrt -f), as on the car; 0 = normal
    rt_priority: int = 0
    #: SCHED_FIFO priority of the simulator and the sensor emulator, the stand-ins for the car's
    #: sensors (which do not pause when the computer is busy), as on a hardware-in-the-loop
    #: rig; below rt_priority, so the controllers still come first; 0 = normal
    source_rt_priority: int = 0
    #: the car's damper driver with a simulated board (damper_driver_sim) in the graph; it
    #: runs on the wall clock in either mode (in lockstep its feedback is stamped in wall
    #: time and its board lags 15 ms of wall time: the board's figures are a real-time run's)
    hardware_sim: bool = False
    #: the python-can virtual channel of the driver and its board; None: a unique one per
    #: run (the virtual bus is in-process anyway; a unique name keeps two runs' logs apart)
    can_channel: str | None = None
    python: str = field(default_factory=lambda: sys.executable)

    @property
    def processes(self) -> tuple[str, ...]:
        """The processes of this run, in start order."""
        order = COMPOSED_ORDER if self.composed else STANDALONE_ORDER
        if not self.hardware_sim:
            return order
        at = order.index("sensor_emulator")  # after the controllers: their commands are its input
        return (*order[:at], HARDWARE_SIM_PROCESS, *order[at:])

    def __post_init__(self) -> None:
        if self.scenario not in SCENARIOS:
            raise ConfigError(f"scenario: value {self.scenario!r}; expected one of {list(SCENARIOS)}")
        if self.mode not in ("lockstep", "realtime"):
            raise ConfigError(f"mode: value {self.mode!r}; expected 'lockstep' or 'realtime'")
        if self.damper not in PLANT_OF_DAMPER:
            raise ConfigError(f"damper: value {self.damper!r}; expected 'ideal' or 'model'")
        for name in ("rt_priority", "source_rt_priority"):
            value = getattr(self, name)
            if not (isinstance(value, int) and 0 <= value <= 98):
                raise ConfigError(f"{name}: value {value!r}; expected an integer 0 (normal) .. 98")
        if self.can_channel is not None and not (isinstance(self.can_channel, str) and self.can_channel.strip()):
            raise ConfigError(f"can_channel: value {self.can_channel!r}; expected a channel name or None (one per run)")
        if self.sensor_input not in ("daq", "per_sensor"):
            raise ConfigError(f"sensor_input: value {self.sensor_input!r}; expected 'daq' or 'per_sensor'")
        if Path(self.bag).exists():
            raise ConfigError(f"bag: '{self.bag}' already exists; expected a new directory (nothing is overwritten)")
        from baja_sim.bag.workdir import refuse_inside_bag

        refuse_inside_bag(Path(self.bag).parent, "--out")  # a bag is never written into another bag


@dataclass(frozen=True)
class GraphResult:
    bag: Path
    wall_s: float
    return_codes: dict[str, int | None]
    simulator_log: str
    files: dict[str, list[Path]]  # each node's parameter files (run files as copied into the bag)
    report: dict[str, Any] = field(default_factory=dict)  # run_report.yaml (baja_sim.desk_graph.run_check)


def _config(run: GraphRun, name: str) -> Path | None:
    if run.config_dir is not None:
        path = Path(run.config_dir) / name
        return path if path.exists() else None
    try:
        return resolve_config(name)
    except ConfigError:
        return None


def overrides(run: GraphRun, vehicle_file: Path) -> dict[str, dict[str, Any]]:
    """The ``ros__parameters`` each node gets from the command line (nested)."""
    sim: dict[str, Any] = {
        "scenario": {"maneuver": run.scenario},
        "sim": {"mode": run.mode, "plant": PLANT_OF_DAMPER[run.damper]},
    }
    for key, value in (
        ("duration_s", run.duration_s),
        ("speed_kmh", run.speed_kmh),
        ("road", run.road),
        ("seed", run.seed),
    ):
        if value is not None:
            sim["scenario"][key] = value
    links = {"vehicle_file": str(vehicle_file)}
    control: dict[str, Any] = {"graph": dict(links)}
    law = {k: v for k, v in (("law", run.control), ("gain_nspm", run.gain_nspm), ("bias", run.bias)) if v is not None}
    if law:
        control["law"] = law
    if run.estimator is not None:
        control["graph"]["estimator"] = run.estimator
        if run.estimator == Estimator.TRUTH:  # the system controller listens to sim/state, not the sensors
            sim["sim"]["required_subscribers"] = [
                "sim/truth_block:2",
                "sim/state:2",
                "sensors/daq:1",
                "control/force_demand:2",
                "control/damper_current:2",
            ]
    if run.mode == "lockstep":
        # Lockstep must not lose a sample: the controllers' sensor subscriptions (best effort
        # by default, as for real drivers) are made reliable through the standard overrides.
        prefix = f"/{run.namespace.strip('/')}" if run.namespace.strip("/") else ""
        reliable = {"reliability": "reliable", "depth": 100}
        # /clock reaches the controllers best effort and may lag the stamps of sim time at the
        # start: a future stamp is judged against a looser bound there.
        control["graph"]["max_future_stamp_s"] = LOCKSTEP_FUTURE_TOLERANCE_S
        control["qos_overrides"] = {
            f"{prefix}/{t}": {"subscription": dict(reliable)}
            for t in ("sensors/daq", "sensors/suspension", "sensors/accelerometers", "imu/data", "gyro/data")
        }
    control["graph"]["sensor_input"] = run.sensor_input
    if run.sensor_input == "per_sensor":
        sim["sim"]["required_subscribers"] = [
            "sim/truth_block:2",
            "sim/state:1",
            "sensors/suspension:2",
            "sensors/accelerometers:2",
            "imu/data:2",
            "gyro/data:2",
            "sensors/extra:1",
            "control/force_demand:2",
            "control/damper_current:2",
        ]
    return {
        "vehicle_simulator": sim,
        "sensor_emulator": {"graph": dict(links), "output": {"publish": run.sensor_input}},
        "system_controller": control,
        "damper_controller": {
            "graph": {
                **links,
                **({"max_future_stamp_s": LOCKSTEP_FUTURE_TOLERANCE_S} if run.mode == "lockstep" else {}),
            }
        },
        "recorder": {"bag_path": str(Path(run.bag).resolve())},
    }


def board_overrides(channel: str, vehicle_file: Path) -> dict[str, Any]:
    """The damper driver's ``ros__parameters`` in a ``hardware_sim`` run: the in-process
    virtual bus on ``channel`` (the simulated board's variant always opens a virtual bus;
    the interface is set so the run files say so) and the run's vehicle file (the coil's
    ratings the driver clamps to)."""
    return {"bus": {"interface": "virtual", "channel": channel}, "graph": {"vehicle_file": str(vehicle_file)}}


def with_driver_subscriber(required: list[str]) -> list[str]:
    """``required`` (the simulator's ``topic:count`` list) with one more subscriber of
    ``control/damper_current``: the damper driver, so the simulator starts only once the
    driver takes the commands. ``damper/feedback`` is not the simulator's topic (the driver
    publishes it, only the recorder takes it): it is not waited for."""
    out: list[str] = []
    seen = False
    for item in required:
        topic, _, count = item.rpartition(":")
        if topic == "control/damper_current":
            item, seen = f"{topic}:{int(count) + 1}", True
        out.append(item)
    return out if seen else [*out, "control/damper_current:1"]


def unique_channel() -> str:
    """A virtual CAN channel name of one run's driver and board."""
    return f"baja-board-{uuid.uuid4().hex[:12]}"


def write_run_files(run: GraphRun, run_dir: Path) -> dict[str, list[Path]]:
    """Write the derived vehicle file and the overrides; return each node's params files."""
    from baja_sim.vehicle_params import VehicleParams

    run_dir.mkdir(parents=True, exist_ok=True)
    base_vehicle = _config(run, "vehicle.yaml")
    if base_vehicle is None:
        raise ConfigError(missing_file("config", "vehicle.yaml", "expected it in the configuration directory"))
    if run.vehicle_files:
        from baja_control.params.loader import load_params_files

        vehicle = load_params_files([base_vehicle, *run.vehicle_files], VehicleParams, "vehicle_simulator")
    else:
        vehicle = load_params(base_vehicle, VehicleParams, "vehicle_simulator")
    if run.c_fac is not None:
        vehicle = vehicle.replace(passive_damper=vehicle.passive_damper.replace(c_fac=run.c_fac))
    # Simulator and controllers read one vehicle file, so the controller's passive model
    # (eq. 59) always has the plant's c_fac.
    vehicle_file = run_dir / "vehicle.yaml"
    vehicle_file.write_text(dump_params(vehicle, "vehicle_simulator"))
    # (the simulator's report path is added to its overrides below)
    prefix = f"/{run.namespace.strip('/')}" if run.namespace.strip("/") else ""
    over_file = run_dir / "overrides.yaml"
    links_vehicle = vehicle_file
    body = overrides(run, vehicle_file)
    body["vehicle_simulator"]["sim"]["report_file"] = str((run_dir / SIM_REPORT).resolve())
    _write_overrides(over_file, body, prefix)
    common = [p for p in (_config(run, "control.yaml"), _config(run, "sensors.yaml"), _config(run, "graph.yaml")) if p]
    # Copies, so the bag's run/ folder documents every parameter the run used.
    extra = [_copy(Path(f), run_dir, i) for i, f in enumerate([*common, *run.extra_params])]
    can: Path | None = None
    if run.hardware_sim:
        can_file = _config(run, "can.yaml")
        if can_file is None:
            raise ConfigError(
                missing_file("config", "can.yaml", "expected it in the configuration directory (--hardware-sim)")
            )
        can = _copy(can_file, run_dir, len(extra))
    if prefix:  # rcl matches '/node' sections only outside a namespace: re-key copies
        extra = [_namespaced_copy(f, prefix, run_dir) for f in extra]
        vehicle_file = _namespaced_copy(vehicle_file, prefix, run_dir)
        can = _namespaced_copy(can, prefix, run_dir) if can is not None else None
    files = {node: [*extra, over_file] for node in NODE_MODULES if node not in NODES_OF_PROCESS}
    files["vehicle_simulator"] = [vehicle_file, *files["vehicle_simulator"]]
    if can is not None:
        # the shipped driver section, then the user's files, then the run's channel
        n_common = len(common)
        files["damper_driver"] = [*extra[:n_common], can, *extra[n_common:], over_file]
        body["damper_driver"] = board_overrides(run.can_channel or unique_channel(), Path(links_vehicle))
        sim = body["vehicle_simulator"]["sim"]
        sim["required_subscribers"] = with_driver_subscriber(
            sim.get("required_subscribers") or required_subscribers(files["vehicle_simulator"], True, run.namespace)
        )
        _write_overrides(over_file, body, prefix)
    write_param_files(run_dir, files, run.namespace)
    return files


def _write_overrides(path: Path, body: dict[str, dict[str, Any]], prefix: str) -> None:
    path.write_text(
        yaml.safe_dump(
            {f"{prefix}/{node}": {"ros__parameters": section} for node, section in body.items()}, sort_keys=False
        )
    )


#: Each node's parameter files, in the order it reads them (names in the run folder), and
#: the namespace: what a replay of the bag needs to rebuild the run (baja_sim.desk_graph.recorded).
PARAM_FILES = "param_files.yaml"


def write_param_files(run_dir: Path, files: dict[str, list[Path]], namespace: str) -> Path:
    """Write ``run_dir/PARAM_FILES`` (every file must be inside ``run_dir``)."""
    from baja_control.atomic import write_text_atomic

    outside = sorted({str(f) for fs in files.values() for f in fs if Path(f).parent != run_dir})
    if outside:
        raise ConfigError(f"run files {outside} are outside the run folder {run_dir}; expected copies inside it")
    body = {
        "namespace": namespace.strip("/"),
        "nodes": {node: [Path(f).name for f in fs] for node, fs in files.items()},
    }
    # the run folder is the bringup's own (made afresh for each run), as are the files beside it
    return write_text_atomic(run_dir / PARAM_FILES, yaml.safe_dump(body, sort_keys=False), force=True)


#: The simulator's counters of a run (written by the simulator, copied into the bag's run/).
SIM_REPORT = "simulator_report.yaml"
#: What the bringup found about the run (losses, timeouts, counts), in the bag's run/.
RUN_REPORT = "run_report.yaml"


def _copy(path: Path, run_dir: Path, index: int) -> Path:
    out = run_dir / f"{index:02d}-{path.name}"
    shutil.copyfile(path, out)
    return out


def _namespaced_copy(path: Path, prefix: str, run_dir: Path) -> Path:
    """A copy of parameter file ``path`` whose ``/<node>`` sections read ``<prefix>/<node>``."""
    from baja_control.params.loader import read_yaml

    document = read_yaml(path) or {}
    if not isinstance(document, dict):
        raise ConfigError(f"{path}: top level is {type(document).__name__}; expected a mapping of '/<node_name>: ...'")
    renamed = {
        (
            f"{prefix}{k}"
            if isinstance(k, str) and k.startswith("/") and not k.startswith("/**") and k.count("/") == 1
            else k
        ): v
        for k, v in document.items()
    }
    out = run_dir / f"ns-{Path(path).name}"
    out.write_text(yaml.safe_dump(renamed, sort_keys=False))
    return out


#: Processes that run the control path (real-time priority when asked).
CONTROL_PROCESSES = ("control_stack", "system_controller", "damper_controller", HARDWARE_SIM_PROCESS)
SOURCE_PROCESSES = ("vehicle_simulator", "sensor_emulator")


def node_command(run: GraphRun, node: str, files: list[Path]) -> list[str]:
    priority = (
        run.rt_priority if node in CONTROL_PROCESSES else run.source_rt_priority if node in SOURCE_PROCESSES else 0
    )
    prefix = ["chrt", "-f", str(priority)] if priority else []
    cmd = [*prefix, run.python, "-m", NODE_MODULES[node], "--ros-args"]
    if run.namespace.strip("/"):
        cmd += ["-r", f"__ns:=/{run.namespace.strip('/')}"]
    for f in files:
        cmd += ["--params-file", str(f)]
    # the damper driver and its board run on the wall clock in every mode (CAN runs in real
    # time; on sim time the driver's poll and heartbeat timers would stand still before the
    # first sample and after the last, and the board would time out)
    if run.mode == "lockstep" and node not in ("vehicle_simulator", HARDWARE_SIM_PROCESS):
        cmd += ["-p", "use_sim_time:=true"]
    return cmd


def manager_reason(stdout: str, stderr: str) -> str:
    """The one-line reason of a failed ``lifecycle_manager``: its ``error:`` line, else the last
    line it or the middleware printed (a Fast DDS error goes to stdout, coloured)."""
    import re

    def plain(text: str) -> list[str]:
        return [ln.strip() for ln in re.sub(r"\x1b\[[0-9;]*m", "", text).splitlines() if ln.strip()]

    err, out = plain(stderr), plain(stdout)
    errors = [ln for ln in err if ln.startswith("error:")]
    lines = errors or err or out
    return lines[-1].removeprefix("error: ")[:300] if lines else ""


def activate_managed(
    managed: tuple[str, ...], python: str = sys.executable, namespace: str = "", timeout_s: float = 60.0
) -> None:
    """Configure, then activate the managed (lifecycle) nodes ``managed`` with
    ``lifecycle_manager``; BajaError with the manager's one-line reason if one fails (e.g.
    the parameter that failed validation)."""
    import subprocess

    cmd = [
        python,
        "-m",
        LIFECYCLE_MANAGER,
        *managed,
        "--timeout",
        f"{timeout_s:g}",
        "--ros-args",
        "--log-level",
        "warn",
    ]
    if namespace.strip("/"):
        cmd += ["-r", f"__ns:=/{namespace.strip('/')}"]
    try:
        done = subprocess.run(
            cmd, env=ros_env(), capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=2.0 * timeout_s + 30.0
        )
    except subprocess.TimeoutExpired as exc:
        raise BajaError(
            f"graph: the lifecycle transitions of {list(managed)} did not finish within {exc.timeout:.0f} s"
        ) from None
    if done.returncode != 0:
        reason = manager_reason(done.stdout, done.stderr) or f"lifecycle_manager exit code {done.returncode}"
        raise BajaError(f"graph: {reason}")


def process_files(files: dict[str, list[Path]], process: str) -> list[Path]:
    """The parameter files of ``process`` (a composed process reads those of its nodes)."""
    if process in files:
        return files[process]
    out: list[Path] = []
    for node in NODES_OF_PROCESS.get(process, ()):
        out += [f for f in files[node] if f not in out]
    return out


class GraphProcesses:
    """The graph's node processes for one run (context manager; stops all on exit).

    ``start()`` launches the nodes in START_ORDER; ``restart(node)`` starts one again
    (e.g. after a fault test killed it); ``stop_all()`` stops every node but the
    simulator in reverse order, the recorder last, and returns the exit codes.
    """

    def __init__(self, run: GraphRun, run_dir: Path) -> None:
        self.run = replace(run, bag=Path(run.bag).resolve())
        self.run_dir = run_dir
        self.files = write_run_files(self.run, run_dir)
        self.group = ProcessGroup(run_dir / "logs")
        self.procs: dict[str, Any] = {}

    def start_node(self, node: str, log_name: str | None = None, activate: bool = True):  # -> subprocess.Popen
        """Start one process; its managed nodes are configured and activated unless not ``activate``."""
        proc = self.group.start(
            log_name or node, node_command(self.run, node, process_files(self.files, node)), env=ros_env()
        )
        self.procs[node] = proc
        if activate and node in MANAGED_NODES:
            self.activate(MANAGED_NODES[node])
        return proc

    def activate(self, managed: tuple[str, ...], progress: Callable[[str], None] = lambda s: None) -> None:
        """Configure, then activate the managed nodes (see :func:`activate_managed`)."""
        activate_managed(managed, self.run.python, self.run.namespace, self.run.startup_timeout_s)
        progress(f"configured and activated {', '.join(managed)}")

    def start(self, nodes: tuple[str, ...] | None = None, progress: Callable[[str], None] = lambda s: None) -> None:
        """Start ``nodes`` (default: the run's processes) in order; the managed nodes among them
        are configured and activated before the simulator starts (or after the last node)."""
        managed: list[str] = []
        for node in self.run.processes if nodes is None else nodes:
            if node == "vehicle_simulator" and managed:
                self.activate(tuple(managed), progress)
                managed = []
            proc = self.start_node(node, activate=False)
            managed += [m for m in MANAGED_NODES.get(node, ()) if m not in managed]
            progress(f"started {node} (pid {proc.pid})")
        if managed:
            self.activate(tuple(managed), progress)

    def log(self, node: str) -> str:
        return self.group.log(node)

    def stop_all(self) -> dict[str, int | None]:
        codes = {}
        # the driver after the controllers (it passes their last fail-safe command on), the
        # recorder last (it records everyone's last messages)
        for node in reversed(STANDALONE_ORDER[:1] + (HARDWARE_SIM_PROCESS, "control_stack") + STANDALONE_ORDER[1:]):
            if node in self.procs:
                codes[node] = self.group.stop(self.procs[node])
        return codes

    def close(self) -> None:
        self.group.close()

    def __enter__(self) -> GraphProcesses:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_graph(run: GraphRun, progress: Callable[[str], None] = lambda s: None) -> GraphResult:
    """Run the graph once (see the module docstring); raise BajaError on any failure."""
    bag = Path(run.bag).resolve()
    run_dir = bag.parent / f".{bag.name}.run"
    if run_dir.exists():
        shutil.rmtree(run_dir)
    t0 = time.monotonic()
    graph = GraphProcesses(run, run_dir)
    duration = _scenario_duration(graph.files["vehicle_simulator"], run.namespace)
    # Counted from the simulator's start: the bring-up before it has its own bound (each
    # lifecycle activation within startup_timeout_s), which on a loaded machine can use most
    # of it. Then the simulator's start-up and its wait for its subscribers, the scenario
    # (slack 3x in real time, 10x in lockstep) and 30 s to write its report and exit.
    budget = run.startup_timeout_s + (3.0 if run.mode == "realtime" else 10.0) * duration + 30.0
    try:
        graph.start(progress=progress)
        t_sim = time.monotonic()
        sim = graph.procs["vehicle_simulator"]
        while sim.poll() is None and time.monotonic() - t_sim < budget:
            for node, proc in graph.procs.items():
                if node != "vehicle_simulator" and proc.poll() is not None:
                    raise BajaError(
                        f"graph: node {node} exited early with code {proc.returncode}:\n{graph.log(node)[-3000:]}"
                    )
            time.sleep(0.1)
        if sim.poll() is None:
            raise BajaError(
                f"graph: the scenario did not finish within {budget:.0f} s:\n{graph.log('vehicle_simulator')[-3000:]}"
            )
        progress("scenario finished; stopping the nodes")
        codes = graph.stop_all()
        sim_log = graph.log("vehicle_simulator")
        if codes["vehicle_simulator"] != 0 or "simulation failed" in sim_log:
            raise BajaError(f"graph: vehicle_simulator failed (code {codes['vehicle_simulator']}):\n{sim_log[-3000:]}")
        if codes["recorder"] is None:
            raise BajaError("graph: the recorder did not stop; the bag may be incomplete")
    finally:
        graph.close()
        if bag.exists():
            shutil.copytree(run_dir, bag / "run", dirs_exist_ok=True)
        shutil.rmtree(run_dir, ignore_errors=True)
    if not (bag / "metadata.yaml").exists():
        raise BajaError(f"graph: {bag} has no metadata.yaml; the recorder did not close the bag")
    from baja_sim.desk_graph.run_check import check_run, write_report

    report = check_run(bag, bag / "run", run.mode, run.namespace)
    if run.hardware_sim:
        from baja_sim.desk_graph.board_figures import board_figures

        report["board"] = board_figures(bag, run.namespace)
        if not report["board"]["feedback_messages"]:
            report["problems"].append("--hardware-sim: the bag has no damper/feedback within the scenario")
    write_report(bag / "run" / RUN_REPORT, report)
    if report["problems"]:
        raise BajaError(
            f"graph: the run is not what it claims ({bag / 'run' / RUN_REPORT}): " + "; ".join(report["problems"])
        )
    kept = {
        node: [bag / "run" / f.name if f.parent == run_dir else f for f in files] for node, files in graph.files.items()
    }
    return GraphResult(
        bag=bag, wall_s=time.monotonic() - t0, return_codes=codes, simulator_log=sim_log, files=kept, report=report
    )


#: The recorder subscribes once to each of these topics (its ``required_subscribers`` count).
RECORDED_SIM_TOPICS = (
    "sim/truth_block",
    "sim/state",
    "sensors/daq",
    "sensors/suspension",
    "sensors/accelerometers",
    "imu/data",
    "gyro/data",
    "sensors/extra",
    "control/force_demand",
    "control/damper_current",
)


def required_subscribers(sim_files: list[Path], record: bool, namespace: str = "") -> list[str]:
    """The simulator's ``required_subscribers`` of a run with or without the recorder.

    The parameter files' list counts the recorder among the subscribers of every recorded
    topic; without a recorder the simulator would wait its whole ``startup_timeout_s`` for a
    subscriber that never comes (and then start anyway). Without it each count is one less,
    and a topic only the recorder takes is not waited for."""
    from baja_control.params.loader import load_params_files
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams

    files: list[str | Path] = list(sim_files)
    params = load_params_files(files, VehicleSimulatorParams, "vehicle_simulator", namespace.strip("/"))
    out = []
    for topic, count in params.sim.required():
        count -= 0 if record or topic not in RECORDED_SIM_TOPICS else 1
        if count > 0:
            out.append(f"{topic}:{count}")
    return out


def _scenario_duration(sim_files: list[Path], namespace: str = "") -> float:
    from baja_control.params.loader import load_params_files
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams

    params = load_params_files(sim_files, VehicleSimulatorParams, "vehicle_simulator", namespace.strip("/"))
    from baja_sim.desk_graph.scenario import build_scenario

    return build_scenario(params.scenario, output_rate_hz=100.0).duration_s
