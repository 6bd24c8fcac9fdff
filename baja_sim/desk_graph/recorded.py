"""How a ``baja graph run`` bag was made, read back from its ``run/`` folder.

The bringup (baja_sim.desk_graph.bringup) copies every parameter file of the run into
``<bag>/run/`` and lists, in ``run/param_files.yaml``, which files each node read and in
which order, with the run's namespace. From them a replay rebuilds what the nodes used:
the simulator's scenario (manoeuvre, road spec and seed, hence the very road profile),
its vehicle, and the sensor emulation's parameters (rate, low-pass, the CVT reduction
ratio). Pure (no ROS); nothing in the bag is written.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, FileFormatError
from baja_control.names import Road, Scenario

RUN_DIR = "run"


@dataclass(frozen=True)
class RecordedRun:
    """The parameters of a recorded graph run (``simulator``: VehicleSimulatorParams,
    ``sensors``: SensorEmulatorParams)."""

    run_dir: Path
    namespace: str
    simulator: Any
    sensors: Any

    def vehicle(self):
        """The simulated car (VehicleParams) as the simulator read it."""
        from baja_sim.vehicle_params import VehicleParams

        return self.simulator.narrow(VehicleParams)

    def sensor_params(self):
        """The sensor emulation's SensorParams (the emulator samples at the control period)."""
        from baja_sim.sensors import SensorParams

        return self.sensors.narrow(SensorParams).replace(sample_rate_hz=1.0 / self.simulator.sim.control_period_s)

    def road(self):
        """The road profile the simulator drove on (None: flat), rebuilt as the simulator did."""
        from baja_sim.desk_graph.scenario import build_scenario

        return build_scenario(self.simulator.scenario, output_rate_hz=1000.0).road

    def info(self) -> dict[str, Any]:
        """The same keys as an imported bag's ``import/info.yaml`` where they apply."""
        s = self.simulator.scenario
        if s.maneuver == Scenario.RIDE:
            road = s.road
        else:  # plain strings: the info is written to YAML
            road = Road.BUMP.value if s.maneuver == Scenario.BUMP else Road.FLAT.value
        return {
            "source": "baja graph run",
            "run_dir": str(self.run_dir),
            "maneuver": s.maneuver,
            "road": road,
            "road_seed": s.seed,
            "speed_kmh": s.speed_kmh,
            "cvt_reduction_ratio": float(self.sensors.cvt_speed.reduction_ratio),
            "namespace": self.namespace,
        }


def recorded_run(bag: str | Path) -> RecordedRun | None:
    """The run of a ``baja graph run`` bag, or None for a bag without ``run/param_files.yaml``."""
    from baja_control.params.loader import load_params_files
    from baja_control.safe_yaml import load_file
    from baja_sim.desk_graph.bringup import PARAM_FILES
    from baja_sim.desk_graph.node_params import SensorEmulatorParams, VehicleSimulatorParams

    run_dir = Path(bag) / RUN_DIR
    manifest = run_dir / PARAM_FILES
    if not manifest.is_file():
        return None
    doc = load_file(manifest, what="run record", error=FileFormatError)
    nodes = doc.get("nodes") if isinstance(doc, dict) else None
    if not isinstance(nodes, dict):
        raise FileFormatError(f"{manifest}: expected a mapping with 'nodes' (node -> parameter file names)")
    namespace = str(doc.get("namespace") or "")

    def files(node: str) -> list[Path]:
        names = nodes.get(node)
        if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
            raise FileFormatError(f"{manifest}: nodes.{node}: value {names!r}; expected a list of file names")
        paths = [run_dir / n for n in names]
        bad = [n for n, p in zip(names, paths) if Path(n).name != n or not p.is_file()]
        if bad:
            raise FileFormatError(f"{manifest}: nodes.{node}: files {bad} are not in {run_dir}")
        return paths

    try:
        sim = load_params_files(files("vehicle_simulator"), VehicleSimulatorParams, "vehicle_simulator", namespace)
        sensors = load_params_files(files("sensor_emulator"), SensorEmulatorParams, "sensor_emulator", namespace)
    except ConfigError as exc:
        raise FileFormatError(f"{run_dir}: the run's parameter files do not load: {exc}") from None
    return RecordedRun(run_dir, namespace, sim, sensors)
