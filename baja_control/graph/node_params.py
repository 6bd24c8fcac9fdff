"""Parameters of the car-side nodes, as pure Params classes (no rclpy).

Each node's class is the parameter class of the core it wraps, extended with
the groups the node itself needs (``graph.*`` links). The simulator's and the
sensor emulator's classes are desk side (:mod:`baja_sim.desk_graph.node_params`).
``baja config check`` validates parameter files with these classes without ROS.
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.control.params import SystemControllerParams
from baja_control.damper_controller import DamperControllerParams
from baja_control.graph.validation import SensorLimits
from baja_control.names import ESTIMATORS
from baja_control.params import Params, group, param


@dataclass(frozen=True)
class GraphLinks(Params):
    """What a node needs to know of the rest of the graph (``graph.*`` parameters)."""

    vehicle_file: str = param(
        "vehicle.yaml",
        unit="",
        source="config/vehicle.yaml: geometry, passive damper, ratios",
        description="vehicle parameter file (section /vehicle_simulator)",
    )
    estimator: str = param(
        "sensors", unit="", choices=ESTIMATORS, source="sensors: Table 4-2 channels; truth: simulator state (sim/state)"
    )
    sensor_input: str = param(
        "daq",
        unit="",
        choices=("daq", "per_sensor"),
        source="daq: one sensors/daq message per sample (as the eDAQ logs it); per_sensor: "
        "sensors/suspension + sensors/accelerometers + imu/data + gyro/data, grouped",
    )
    sync_tolerance_s: float = param(
        0.002,
        unit="s",
        lo=0.0,
        hi=0.005,
        source="assumption: separate drivers stamp one 100 Hz sample within 2 ms of "
        "each other; below half the 10 ms period so samples never merge",
    )
    sensor_clock_window_s: float = param(
        0.0,
        unit="s",
        lo=0.0,
        hi=1.0,
        source="assumption: 0 = the per-sensor drivers stamp on this computer's clock (judged by "
        "max_future_stamp_s); > 0 = a per-sensor driver may stamp from its own free-running clock, "
        "off this node's by at most this much: each topic's stamps are mapped onto this node's clock "
        "(the smallest delay seen, baja_control.graph.sensor_clock), a stamp further off is refused. "
        "At most 1 s: a driver clock further off is a fault, not a clock to follow",
    )
    max_future_stamp_s: float = param(
        0.05,
        unit="s",
        lo=0.001,
        hi=1.0,
        source="assumption: a sample stamped more than this ahead of the receiver's "
        "clock is rejected and counted (5 periods: sensor-host clock skew and "
        "the sim clock's delivery order in lockstep stay below it)",
    )
    status_rate_hz: float = param(10.0, unit="Hz", lo=0.1, hi=1000.0, source="assumption: status/diagnostics rate")
    limits: SensorLimits = group(SensorLimits)


@dataclass(frozen=True)
class SensorInputLinks(GraphLinks):
    """The system controller's ``graph.*``: the links, and when its sensor checks report ERROR."""

    error_after_rejections: int = param(
        10,
        unit="1",
        lo=1,
        hi=1_000_000,
        source="assumption: sensor samples rejected in a row (a future stamp, a stamp off its driver's clock, "
        "a non-finite or implausible value) after which control/system_status is ERROR; fewer are WARN. "
        "A lone rejected sample is a spike; 10 in a row (0.1 s at 100 Hz) is a sensor or its clock lost. "
        "The damper controller's demands escalate at the demands its watchdog lets go missing instead "
        "(watchdog.stale_timeout_s / period_s), since a rejected demand is a missed one",
    )


@dataclass(frozen=True)
class SystemControllerNodeParams(SystemControllerParams):
    graph: SensorInputLinks = group(SensorInputLinks)


@dataclass(frozen=True)
class DamperControllerNodeParams(DamperControllerParams):
    graph: GraphLinks = group(GraphLinks)


@dataclass(frozen=True)
class RecorderParams(Params):
    bag_path: str = param("bags/latest", unit="", source="user choice: output directory, must not exist")
    include_clock: bool = param(True, unit="", source="record /clock as well (sim time runs)")
    wake_interval_s: float = param(
        0.05,
        unit="s",
        lo=0.0,
        hi=0.5,
        source="assumption: the recorder takes what arrived at most this often (every topic's history holds "
        "100 messages, 1 s at 100 Hz); one wake-up per batch instead of one per message; 0 = per message",
    )
