"""sensor_emulator node: sim/truth_block -> the car's Table 4-2 channels at 100 Hz.

Wraps :class:`baja_sim.sensors.SensorModel` (noise, bias, quantisation, the 20 Hz
low-pass, latency: all from parameters). Each ``sim/truth_block`` (the 1 kHz true samples
of one control period) is filtered as one block (vectorised, the same numbers as sample by
sample, as the offline loop does); the frame sampled at the control instant is published
with the block's stamp: on ``sensors/daq`` (every channel in one DaqSample, as the eDAQ
logs it; ``output.publish: daq``, the default), and/or on the four per-sensor topics
``sensors/suspension``, ``sensors/accelerometers``, ``imu/data`` (REP-145, imu_link) and
``gyro/data``, with the speed channels (VBox, CVT secondary) on ``sensors/extra``
(sensor_msgs/JointState, as in an imported bag) (``per_sensor`` / ``both``). On the car
this node is not started: the drivers publish the same topics.
"""

from __future__ import annotations

from sensor_msgs.msg import Imu, JointState

from baja_control.graph.topics import ACCELEROMETERS, DAQ, EXTRA, GYRO, IMU, SUSPENSION, TRUTH_BLOCK
from baja_control.nodes.convert import frame_to_daq, frame_to_extra, frame_to_msgs, msg_to_block_arrays
from baja_control.nodes.params_bridge import ParamsNode, run_node
from baja_control.nodes.qos import qos_for
from baja_msgs.msg import Accelerometers, DaqSample, SuspensionSensors, TruthBlock
from baja_sim.desk_graph.node_params import SensorEmulatorParams
from baja_sim.sensors import SensorParams
from baja_sim.sensors.plant import sensor_model_for


class SensorEmulator(ParamsNode[SensorEmulatorParams]):
    def __init__(self) -> None:
        super().__init__("sensor_emulator", SensorEmulatorParams)
        sensors = self.params.narrow(SensorParams)
        self.model = sensor_model_for(self.params.graph, sensors, self.get_namespace())
        p = self.model.params
        self._cov = {
            "angle": p.imu_angle.noise_std**2,
            "rate": p.imu_rate.noise_std**2,
            "accel": p.imu_accel.noise_std**2,
            "gyro": p.gyro.noise_std**2,
        }
        publish = self.params.output.publish
        self._daq = self.create_publisher(DaqSample, DAQ.name, qos_for(DAQ)) if publish in ("daq", "both") else None
        self._pubs = (
            (
                self.create_publisher(SuspensionSensors, SUSPENSION.name, qos_for(SUSPENSION)),
                self.create_publisher(Accelerometers, ACCELEROMETERS.name, qos_for(ACCELEROMETERS)),
                self.create_publisher(Imu, IMU.name, qos_for(IMU)),
                self.create_publisher(Imu, GYRO.name, qos_for(GYRO)),
                self.create_publisher(JointState, EXTRA.name, qos_for(EXTRA)),
            )
            if publish in ("per_sensor", "both")
            else ()
        )
        self.create_subscription(TruthBlock, TRUTH_BLOCK.name, self._on_block, qos_for(TRUTH_BLOCK))
        self.frames = 0

    def _on_block(self, msg: TruthBlock) -> None:
        frames = self.model.step_block(msg_to_block_arrays(msg))
        if not frames or not self.model.last_input_was_sampled:
            self.get_logger().warning("truth block did not end on a sampling instant", throttle_duration_sec=5.0)
            return
        frame = frames[-1]
        if self._daq is not None:
            self._daq.publish(frame_to_daq(frame, msg.header.stamp))
        if self._pubs:
            outs = (*frame_to_msgs(frame, msg.header.stamp, self._cov), frame_to_extra(frame, msg.header.stamp))
            for pub, out in zip(self._pubs, outs):
                pub.publish(out)
        self.frames += 1


def main(args: list[str] | None = None) -> int:
    return run_node(SensorEmulator, args)


if __name__ == "__main__":
    raise SystemExit(main())
