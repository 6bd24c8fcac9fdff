"""system_controller node: sensor samples -> estimator -> control law -> MR force demand.

A thin adapter over the control chain (:func:`baja_control.graph.chain.build_chain`): the
:class:`StateEstimator` (or :class:`TruthEstimator` on ``sim/state`` with
``graph.estimator: truth``) and the :class:`SystemController`.

Input (``graph.sensor_input``): ``daq`` — one ``sensors/daq`` message per sample, every
channel (one callback per sample); or ``per_sensor`` — the four topics
``sensors/suspension``, ``sensors/accelerometers``, ``imu/data``, ``gyro/data``, grouped
into one sample by stamp within ``graph.sync_tolerance_s`` (drops counted); with
``graph.sensor_clock_window_s`` > 0 each of these topics may be stamped from its driver's own
free-running clock, off this node's by at most the window: its stamps are mapped onto this
node's clock first (:mod:`baja_control.graph.sensor_clock`), a stamp beyond the window is
rejected and counted. Sensor subscriptions use sensor-data QoS (best effort), overridable by
``qos_overrides``.

Each sample is checked before it reaches the estimator: a stamp more than
``graph.max_future_stamp_s`` ahead of this node's clock (the stamp gate of
:mod:`baja_control.graph.freshness`), a non-finite or an implausible value rejects it whole
(counted, logged, status WARN, then ERROR from ``graph.error_after_rejections`` in a row).
Then the cores step once and ``control/force_demand`` is published with the sample's stamp;
in the composed control stack the demand is also handed to the damper controller in the
same process. Status on ``control/system_status`` at ``graph.status_rate_hz``.

Tuning on the car: the law, MR-share and decision parameters (``law.*``, ``share.*``,
``decision.*``: the gains and thresholds) are taken at run time while the command path is
not commanding: in the control stack, while its damper controller is inactive (deactivate,
set, activate; the dampers meanwhile at the fail-safe). Each accepted set is checked as the
file is, logged, and published at once on ``control/system_status`` (recorded in the bag),
and the next sample is controlled with it. Every other parameter is read-only (the
estimator, the period and the inputs are built at start-up).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial
from typing import Any

from sensor_msgs.msg import Imu

from baja_control.control.params import SystemControllerParams
from baja_control.estimation.estimator import TruthEstimator
from baja_control.graph.chain import build_chain
from baja_control.graph.freshness import rejection_level, rejects_stamp, seconds_to_ns, stamp_ahead_ns
from baja_control.graph.node_params import SystemControllerNodeParams
from baja_control.graph.sensor_clock import SensorClocks
from baja_control.graph.sync import StampSynchronizer
from baja_control.graph.topics import ACCELEROMETERS, DAQ, FORCE_DEMAND, GYRO, IMU, SIM_STATE, SUSPENSION, SYSTEM_STATUS
from baja_control.graph.validation import frame_problem
from baja_control.names import MODE_CODES, Estimator, Law
from baja_control.nodes.convert import daq_to_frame, demand_to_msg, msg_to_state, msgs_to_frame, to_nanoseconds
from baja_control.nodes.params_bridge import ParamsNode, run_node
from baja_control.nodes.qos import overriding, qos_for, subscription_qos
from baja_control.vehicle import load_vehicle_description
from baja_msgs.msg import (
    Accelerometers,
    ControllerStatus,
    DamperForceDemand,
    DaqSample,
    SuspensionSensors,
    VehicleState,
)

#: DamperForceDemand.STRATEGY_* per decision mode.
STRATEGY_CODES = {"ride": 1, "handling": 2}


class SystemControllerNode(ParamsNode[SystemControllerNodeParams]):
    #: The gains and thresholds a team tunes on the car (see the module doc).
    TUNABLE = ("law", "share", "decision")

    def __init__(self, demand_sink: Callable[[DamperForceDemand], None] | None = None) -> None:
        #: The lifecycle state of the damper controller this node feeds (the control stack
        #: wires it); None: not known (a stand-alone node), no tuning.
        self.command_path_state: Callable[[], str] | None = None
        super().__init__("system_controller", SystemControllerNodeParams)
        control = self.params.narrow(SystemControllerParams)
        links = self.params.graph
        vehicle = load_vehicle_description(links.vehicle_file, self.get_namespace())
        chain = build_chain(vehicle, control=control, estimator=links.estimator)
        warm = chain.warm_up()  # no compilation in the first control cycle
        self.estimator, self.system = chain.estimator, chain.system
        self._chain = chain
        #: Called with every published demand (the composed stack's in-process hand-over).
        self.demand_sink = demand_sink
        self.truth = links.estimator == Estimator.TRUTH
        self._future_ns = seconds_to_ns(links.max_future_stamp_s)
        self._pub = self.create_publisher(
            DamperForceDemand, FORCE_DEMAND.name, qos_for(FORCE_DEMAND), qos_overriding_options=overriding()
        )
        self._status_pub = self.create_publisher(ControllerStatus, SYSTEM_STATUS.name, qos_for(SYSTEM_STATUS))
        self.sync: StampSynchronizer | None = None
        self.clocks: SensorClocks | None = None  # per-sensor stamps on the drivers' own clocks
        if self.truth:
            self.create_subscription(VehicleState, SIM_STATE.name, self._on_state, qos_for(SIM_STATE))
        elif links.sensor_input == "daq":
            self.create_subscription(
                DaqSample, DAQ.name, self._on_daq, subscription_qos(DAQ), qos_overriding_options=overriding()
            )
        else:
            slots = ("suspension", "accelerometers", "imu", "gyro")
            self.sync = StampSynchronizer(slots, tolerance_ns=int(links.sync_tolerance_s * 1e9))
            if links.sensor_clock_window_s > 0.0:
                self.clocks = SensorClocks(slots, int(links.sensor_clock_window_s * 1e9))
            for slot, topic, cls in (
                ("suspension", SUSPENSION, SuspensionSensors),
                ("accelerometers", ACCELEROMETERS, Accelerometers),
                ("imu", IMU, Imu),
                ("gyro", GYRO, Imu),
            ):
                self.create_subscription(
                    cls,
                    topic.name,
                    partial(self._on_sensor, slot),
                    subscription_qos(topic),
                    qos_overriding_options=overriding(),
                )
        self.cycles = 0
        self.rejected = 0
        self.future_stamps = 0
        self._rejected_in_a_row = 0
        self.last_cycle_s = 0.0
        self.max_cycle_s = 0.0
        self.last_problem = ""
        self.create_timer(1.0 / links.status_rate_hz, self._publish_status)
        self._warm_up_messages(warm)

    def _warm_up_messages(self, warm: Any) -> None:
        """The first cycle must not pay for first-use costs (message type support, serialisers,
        numpy paths of the checks): build, check and serialise one of each message here, from
        the chain's warm-up on a car at rest (the cores are not stepped again), publishing nothing."""
        from rclpy.serialization import serialize_message

        sample = DaqSample()
        sample.body_accel_mps2[2::3] = 9.80665
        sample.wheel_accel_mps2[:] = 9.80665
        sample.imu_accel_mps2[2] = 9.80665
        frame_problem(daq_to_frame(sample), self.params.graph.limits)
        if warm.command is not None:
            cmd, est = warm.command, warm.estimate
            serialize_message(demand_to_msg(cmd, est, sample.header.stamp, 0, 0, cmd.mr_force_axial_n))
        serialize_message(ControllerStatus())
        # the first log record (its /rosout publisher) costs tens of ms: pay it at start-up
        self.get_logger().info(
            f"ready: law {self.params.law.law}, input {self.params.graph.sensor_input}, "
            f"estimator {self.params.graph.estimator}"
        )

    # --- tuning -----------------------------------------------------------------------------
    def _tuning_refusal(self) -> str | None:
        state = None if self.command_path_state is None else self.command_path_state()
        if state is None:
            return (
                "valid, but this system_controller runs without its damper controller in the process, so "
                "it cannot tell whether the dampers are commanded: tune in the control stack "
                "(deactivate damper_controller, set, activate), or restart this node with the new value"
            )
        if state == "active":
            return "valid, but the damper controller is active: deactivate damper_controller (fail-safe), set, activate"
        return None

    def _tuned(self, old: Any, new: Any, changes: str) -> None:
        from baja_control.control.system import SystemController

        chain = self._chain
        self.system = SystemController(new.narrow(SystemControllerParams), chain.geometry.damper_ratio, chain.passive)
        self.last_problem = f"tuned: {changes}"
        self._publish_status()  # recorded: the bag shows when the gains changed

    # --- inputs -----------------------------------------------------------------------------
    def _on_daq(self, msg: DaqSample) -> None:
        if self._stamp_in_future(msg.header.stamp):
            return
        self._sample(daq_to_frame(msg), msg.header.stamp)

    def _on_sensor(self, slot: str, msg: Any) -> None:
        if self.clocks is not None:
            if not self._map_stamp(slot, msg):
                return
        elif self._stamp_in_future(msg.header.stamp):
            return
        if self.sync is None:  # per-sensor topics are subscribed only with a synchroniser
            return
        group = self.sync.add(slot, to_nanoseconds(msg.header.stamp), msg)
        if group is not None:
            self._sample(msgs_to_frame(*group), group[0].header.stamp)

    def _on_state(self, msg: VehicleState) -> None:
        if self._stamp_in_future(msg.header.stamp):
            return
        # SIM_STATE is subscribed only with graph.estimator: truth, which builds the truth estimator
        assert isinstance(self.estimator, TruthEstimator)
        self._cycle(self.estimator.step(msg_to_state(msg)), msg.header.stamp)

    def _map_stamp(self, slot: str, msg: Any) -> bool:
        """A driver's own clock: its stamp mapped onto this node's clock (in the message); False
        (rejected, counted) when it is further off than the window."""
        assert self.clocks is not None  # only called with a window
        now_ns = self.get_clock().now().nanoseconds
        stamp_ns = to_nanoseconds(msg.header.stamp)
        mapped = self.clocks.map(slot, stamp_ns, now_ns)
        if mapped is None:
            self._reject(
                f"rejected {slot} sample stamped {(stamp_ns - now_ns) * 1e-9:+.3f} s from this node's clock "
                f"(graph.sensor_clock_window_s {self.clocks.window_ns * 1e-9:g} s)"
            )
            return False
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(max(mapped, 0), 1_000_000_000)
        return True

    def _stamp_in_future(self, stamp: Any) -> bool:
        """Reject a sample stamped beyond the tolerance ahead of this node's clock: it would
        look fresh to every watchdog downstream and make every later sample look late."""
        now_ns = self.get_clock().now().nanoseconds
        stamp_ns = to_nanoseconds(stamp)
        if not rejects_stamp(stamp_ns, now_ns, self._future_ns):
            return False
        self.future_stamps += 1
        self._reject(
            f"rejected sensor sample stamped {stamp_ahead_ns(stamp_ns, now_ns) * 1e-9:.3f} s ahead of this "
            f"node's clock (tolerance {self._future_ns * 1e-9:g} s)"
        )
        return True

    def _reject(self, problem: str) -> None:
        self.rejected += 1
        self._rejected_in_a_row += 1
        self.last_problem = problem
        self.get_logger().warning(problem, throttle_duration_sec=1.0)

    def _sample(self, frame: Any, stamp: Any) -> None:
        problem = frame_problem(frame, self.params.graph.limits)
        if problem is not None:
            self._reject(f"rejected sensor sample at {frame.time_s:.3f} s: {problem}")
            return
        self._cycle(self.estimator.step(frame), stamp)

    # --- one control period -------------------------------------------------------------------
    def _cycle(self, est: Any, stamp: Any) -> None:
        t0 = time.perf_counter()
        self._rejected_in_a_row = 0
        cmd = self.system.step(est)
        law = self.params.law.law
        strategy = STRATEGY_CODES.get(cmd.mode, 0) if law == Law.DECISION else 0
        msg = demand_to_msg(cmd, est, stamp, MODE_CODES.get(law, 0), strategy, cmd.mr_force_axial_n)
        if self.demand_sink is not None:
            self.demand_sink(msg)  # the damper controller first: the current is what is urgent
        self._pub.publish(msg)
        self.cycles += 1
        self.last_cycle_s = time.perf_counter() - t0
        self.max_cycle_s = max(self.max_cycle_s, self.last_cycle_s)

    def _publish_status(self) -> None:
        msg = ControllerStatus()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.node_name = self.get_name()
        # freshness.Level has the numbers of ControllerStatus.LEVEL_*
        msg.level = int(
            rejection_level(self.rejected, self._rejected_in_a_row, self.params.graph.error_after_rejections)
        )
        msg.control_mode = MODE_CODES.get(self.params.law.law, 0)
        msg.mode_switches = int(self.system.mode_switches)
        msg.cycles = self.cycles
        msg.rejected_samples = self.rejected
        if self.sync is not None:
            msg.stale_events = self.sync.dropped + self.sync.late
        msg.last_cycle_time_s = self.last_cycle_s
        msg.max_cycle_time_s = self.max_cycle_s
        msg.message = self.last_problem
        self._status_pub.publish(msg)


def main(args: list[str] | None = None) -> int:
    return run_node(SystemControllerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
