"""Topic names of the baja graph (relative, so a namespace runs a second car).

QoS kinds (see :mod:`baja_control.nodes.qos` for the profiles):
- ``sensor``: sensor samples at 100 Hz. Publishers offer reliable, keep last 100 (so a
  reliable reader, e.g. the recorder, loses nothing); the controllers subscribe with
  sensor-data QoS (best effort, keep last 10: compatible with every standard driver, a
  late sample is never worth waiting for). Lockstep runs make the controllers' sensor
  subscriptions reliable through ``qos_overrides`` (no sample may be lost there).
- ``command``: force demands and current commands — publishers offer reliable, keep last
  100 (the recorder and a lockstep simulator see every one); the damper driver subscribes
  keep last 1 (only the newest command is worth sending, never a queue of old ones) and
  refuses a command published longer than its command timeout ago; a command carries the
  stamp of the sample that caused it, so a late one is recognised.
- ``state``: simulator ground truth (sim/state at 100 Hz, sim/truth_block with the
  1 kHz samples of each control period) and the damper driver's board feedback
  (damper/feedback) — reliable, keep last 100.
- ``status``: controller status and /diagnostics — reliable, keep last 100.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Topic:
    name: str
    msgtype: str  # ROS type name, e.g. "baja_msgs/msg/SuspensionSensors"
    qos: str  # one of: sensor, command, state, status, clock
    doc: str


SIM_STATE = Topic("sim/state", "baja_msgs/msg/VehicleState", "state", "simulator ground truth at the sensor rate")
TRUTH_BLOCK = Topic(
    "sim/truth_block", "baja_msgs/msg/TruthBlock", "state", "1 kHz truth of one control period, for the sensor emulator"
)
DAQ = Topic(
    "sensors/daq",
    "baja_msgs/msg/DaqSample",
    "sensor",
    "every logger channel of one 100 Hz sample in one message (seed Table 4-2)",
)
SUSPENSION = Topic("sensors/suspension", "baja_msgs/msg/SuspensionSensors", "sensor", "string pots: 4 dampers + rack")
ACCELEROMETERS = Topic("sensors/accelerometers", "baja_msgs/msg/Accelerometers", "sensor", "3 body XYZ + 4 wheel Z")
IMU = Topic("imu/data", "sensor_msgs/msg/Imu", "sensor", "IMU in imu_link (REP-145): angles, rates, accelerations")
GYRO = Topic(
    "gyro/data",
    "sensor_msgs/msg/Imu",
    "sensor",
    "roof gyroscope (Table 4-2) as Imu with only angular_velocity valid (covariance[0] = -1 elsewhere)",
)
EXTRA = Topic(
    "sensors/extra",
    "sensor_msgs/msg/JointState",
    "sensor",
    "logger channels without a sensor topic (VBox and CVT secondary speed): name[i] the channel, "
    "position[i] its SI value; published with the per-sensor topics",
)
FORCE_DEMAND = Topic("control/force_demand", "baja_msgs/msg/DamperForceDemand", "command", "system controller output")
DAMPER_CURRENT = Topic(
    "control/damper_current", "baja_msgs/msg/DamperCurrentCommand", "command", "damper controller output"
)
SYSTEM_STATUS = Topic("control/system_status", "baja_msgs/msg/ControllerStatus", "status", "system controller health")
DAMPER_STATUS = Topic("control/damper_status", "baja_msgs/msg/ControllerStatus", "status", "damper controller health")
DAMPER_FEEDBACK = Topic(
    "damper/feedback",
    "baja_msgs/msg/DamperFeedback",
    "state",
    "the current-driver board's feedback over CAN (damper_driver): measured currents, coils, faults, driver state",
)
DIAGNOSTICS = Topic(
    "/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "status", "ROS diagnostics (absolute by convention)"
)
CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", "clock", "sim time in lockstep mode")

ALL_TOPICS: tuple[Topic, ...] = (
    SIM_STATE,
    TRUTH_BLOCK,
    DAQ,
    SUSPENSION,
    ACCELEROMETERS,
    IMU,
    GYRO,
    FORCE_DEMAND,
    DAMPER_CURRENT,
    SYSTEM_STATUS,
    DAMPER_STATUS,
    DIAGNOSTICS,
    CLOCK,
    EXTRA,
    DAMPER_FEEDBACK,
)


def resolve(topic: Topic, namespace: str = "") -> str:
    """Fully qualified topic name under ``namespace`` (absolute names stay as they are)."""
    if topic.name.startswith("/"):
        return topic.name
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"{ns}/{topic.name}"
