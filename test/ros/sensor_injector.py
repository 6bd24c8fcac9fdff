"""Child process: publish sensor samples (good, then bad, then good) at 100 Hz.

    python sensor_injector.py PLAN DEADLINE_S [daq|per_sensor]

PLAN is a comma list of "kind:count" with kind in good, nan, inf, range, future, ahead; e.g.
"good:200,nan:5,inf:5,range:5,good:200". Frames are those of a car at rest
(specific force +g), stamped with the wall clock ("future": one hour ahead; "ahead": 40 ms
ahead, a sensor host whose clock runs fast, within the controllers' tolerance). Published
on sensors/daq (default) or on the four per-sensor topics. Prints the number of bad
frames sent and their stamps at the end.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import rclpy
from sensor_msgs.msg import Imu

from baja_control.graph.topics import ACCELEROMETERS, DAQ, GYRO, IMU, SUSPENSION
from baja_control.nodes.convert import frame_to_daq, frame_to_msgs
from baja_control.nodes.qos import qos_for
from baja_control.sensing import SensorFrame
from baja_msgs.msg import Accelerometers, DaqSample, SuspensionSensors

G = 9.80665


def frame(t: float, kind: str) -> SensorFrame:
    body = np.tile([0.0, 0.0, G], (3, 1))
    wheel = np.full(4, G)
    if kind == "nan":
        body[1, 2] = np.nan
    elif kind == "inf":
        wheel[2] = np.inf
    elif kind == "range":
        body[0, 2] = 1.0e4
    return SensorFrame(
        time_s=t,
        body_accel_mps2=body,
        wheel_accel_mps2=wheel,
        damper_pot_m=np.zeros(4),
        rack_pot_m=0.0,
        gyro_radps=np.zeros(3),
        imu_euler_rad=np.zeros(3),
        imu_rate_radps=np.zeros(3),
        imu_accel_mps2=np.array([0.0, 0.0, G]),
    )


def main() -> int:
    plan = [(k, int(n)) for k, n in (item.split(":") for item in sys.argv[1].split(","))]
    deadline_s = float(sys.argv[2])
    per_sensor = len(sys.argv) > 3 and sys.argv[3] == "per_sensor"
    rclpy.init()
    node = rclpy.create_node("sensor_injector")
    kinds = (
        ((SuspensionSensors, SUSPENSION), (Accelerometers, ACCELEROMETERS), (Imu, IMU), (Imu, GYRO))
        if per_sensor
        else ((DaqSample, DAQ),)
    )
    pubs = [node.create_publisher(cls, t.name, qos_for(t)) for cls, t in kinds]
    end = time.monotonic() + deadline_s
    topics = [t for _, t in kinds]

    def controller_listens(topic: str) -> bool:  # the system controller, not only the monitor
        names = {i.node_name for i in node.get_subscriptions_info_by_topic(node.resolve_topic_name(topic))}
        return "system_controller" in names

    def monitor_hears_the_controller() -> bool:  # the monitor's log must not miss the first demands
        demand = node.resolve_topic_name("control/force_demand")
        subs = {i.node_name for i in node.get_subscriptions_info_by_topic(demand)}
        pubs = {i.node_name for i in node.get_publishers_info_by_topic(demand)}
        return "graph_monitor" in subs and "system_controller" in pubs

    while (
        not (all(controller_listens(t.name) for t in topics) and monitor_hears_the_controller())
        and time.monotonic() < end
    ):
        time.sleep(0.05)
    time.sleep(1.0)
    bad = 0
    bad_stamps: list[float] = []
    next_t = time.monotonic()
    for kind, count in plan:
        for _ in range(count):
            stamp = time.time() + {"future": 3600.0, "ahead": 0.040}.get(kind, 0.0)
            msgs = (
                frame_to_msgs(frame(stamp, kind), stamp) if per_sensor else (frame_to_daq(frame(stamp, kind), stamp),)
            )
            for pub, msg in zip(pubs, msgs):
                pub.publish(msg)
            if kind not in ("good", "ahead"):
                bad += 1
                bad_stamps.append(msgs[0].header.stamp.sec + msgs[0].header.stamp.nanosec * 1e-9)
            next_t += 0.01
            time.sleep(max(0.0, next_t - time.monotonic()))
    time.sleep(0.5)
    print(f"bad_frames={bad}", flush=True)
    print("bad_stamps=" + json.dumps(bad_stamps), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
