"""Parameters of the desk-side nodes (vehicle simulator, sensor emulator), as pure Params.

The simulator's class is the vehicle's parameters extended with ``scenario.*`` and
``sim.*``; the emulator's is the sensor model's with the ``graph.*`` links.
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.errors import ConfigError
from baja_control.graph.node_params import GraphLinks
from baja_control.names import PLANTS, SCENARIOS
from baja_control.params import Params, group, param
from baja_sim.sensors import SensorParams
from baja_sim.vehicle_params import VehicleParams


@dataclass(frozen=True)
class ScenarioParams(Params):
    """Which run the simulator performs (the CLI's `baja ride` / `baja handling` inputs)."""

    maneuver: str = param("ride", unit="", choices=SCENARIOS, source="seed Ch. 4.4, 5.2.2, 5.3.2")
    road: str = param(
        "belgian_block",
        unit="",
        source="seed Ch. 5.2.2: Belgian paving; or iso8608:A..H, bump, flat; options as "
        "baja_sim.road.spec (e.g. belgian_block:mirror,rigid_disc)",
    )
    speed_kmh: float = param(25.0, unit="km/h", lo=0.5, hi=100.0, source="seed Ch. 5.2.2: 23-26 km/h")
    duration_s: float = param(
        0.0, unit="s", lo=0.0, hi=3600.0, source="user choice; 0 = the manoeuvre's own length (ride and bump: 15 s)"
    )
    seed: int = param(0, unit="1", lo=0, hi=2**31 - 1, source="random road seed")


@dataclass(frozen=True)
class SimRunParams(Params):
    """How the simulator runs on the graph."""

    mode: str = param(
        "lockstep",
        unit="",
        choices=("lockstep", "realtime"),
        source="lockstep: repeatable, faster than real time; realtime: paced to the wall clock",
    )
    plant: str = param(
        "ideal", unit="", choices=PLANTS, source="seed Ch. 5.2.3: ideal forces, or the damper model in the loop"
    )
    state_period_s: float = param(
        0.001,
        unit="s",
        lo=1.0e-4,
        hi=1.0,
        source="sim/state period: every integration step, so the sensor emulator "
        "filters at 1 kHz before sampling at 100 Hz, as offline",
    )
    control_period_s: float = param(
        0.01, unit="s", lo=1.0e-4, hi=1.0, source="seed Ch. 4.4.1: 100 Hz sensors and control"
    )
    command_latency_s: float = param(
        0.01,
        unit="s",
        lo=0.0,
        hi=1.0,
        source="lockstep: a command acts one control period after its sample, "
        "as offline; realtime: commands act on arrival (real latency)",
    )
    lockstep_timeout_s: float = param(
        2.0,
        unit="s",
        lo=0.1,
        hi=60.0,
        source="assumption: longer than any healthy graph cycle; a cycle crosses "
        "three processes, so below 0.1 s a scheduling pause on a loaded "
        "machine already times out and a stale command is applied",
    )
    required_subscribers: tuple[str, ...] = param(
        ("sim/truth_block:2", "sim/state:1", "sensors/daq:2", "control/force_demand:2", "control/damper_current:2"),
        unit="",
        source="before starting, wait until each 'topic:count' has that many subscribers, so the "
        "recorder and every consumer see the first sample (default: the full simulated graph)",
    )
    startup_timeout_s: float = param(
        30.0,
        unit="s",
        lo=1.0,
        hi=600.0,
        source="assumption: DDS discovery time; below 1 s discovery of five "
        "processes cannot finish and the run starts without its consumers",
    )
    wait_for_chain: bool = param(
        True,
        unit="",
        source="lockstep: wait until force_demand and damper_current "
        "have a publisher and a subscriber each before starting",
    )

    def required(self) -> list[tuple[str, int]]:
        """``required_subscribers`` parsed into (topic, count) pairs."""
        out = []
        for item in self.required_subscribers:
            topic, _, count = item.rpartition(":")
            out.append((topic, int(count)))
        return out

    exit_when_done: bool = param(True, unit="", source="stop the node when the scenario ends")
    plant_command_timeout_s: float = param(
        0.1,
        unit="s",
        lo=0.01,
        hi=10.0,
        source="assumption: like the car's current-driver board, the simulated plant falls back to its "
        "safe command (0 A / no MR force) when no command arrives for this long (real time)",
    )
    report_file: str = param(
        "",
        unit="",
        source="where to write the run's counters (samples, lockstep timeouts, "
        "overruns, plant timeouts) as YAML at the end; '' = none",
    )

    def validate(self) -> None:
        for item in self.required_subscribers:
            topic, sep, count = item.rpartition(":")
            if not (sep and topic and count.isdigit()):
                raise ConfigError(
                    f"key 'required_subscribers': value {item!r}; expected 'topic:count', e.g. 'sim/state:1'"
                )
        ratio = self.control_period_s / self.state_period_s
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ConfigError(
                f"key 'control_period_s': value {self.control_period_s!r} is not a whole multiple of "
                f"state_period_s = {self.state_period_s!r}; expected control_period_s = n * state_period_s [s]"
            )


@dataclass(frozen=True)
class VehicleSimulatorParams(VehicleParams):
    scenario: ScenarioParams = group(ScenarioParams)
    sim: SimRunParams = group(SimRunParams)


@dataclass(frozen=True)
class EmulatorOutputParams(Params):
    """What the sensor emulator publishes."""

    publish: str = param(
        "daq",
        unit="",
        choices=("daq", "per_sensor", "both"),
        source="daq: sensors/daq (one message per sample, as the eDAQ logs it); per_sensor: "
        "sensors/suspension, sensors/accelerometers, imu/data, gyro/data (as separate "
        "drivers would); both",
    )


@dataclass(frozen=True)
class SensorEmulatorParams(SensorParams):
    graph: GraphLinks = group(GraphLinks)
    output: EmulatorOutputParams = group(EmulatorOutputParams)
