"""daq_bridge node: CAN logger frames -> sensors/daq (DaqSample), or the per-sensor topics.

A thin adapter over :class:`~baja_control.drivers.daq_decoder.DaqDecoder` (frames of
``config/can/daq_logger.dbc``): one reader thread blocks on the CAN bus and hands every
frame to the core with its reception time on this node's clock (:func:`reception_ns`); each sample the core
completes (the 13 frames of one logger cycle, checked) is published at once from that
thread, stamped with the logger's sample time mapped onto this node's clock (the offset
rule in :mod:`baja_control.drivers.daq_decoder`). ``graph.output``: ``daq`` — one
``sensors/daq`` message per sample (the controllers' default input); ``per_sensor`` —
``sensors/suspension``, ``sensors/accelerometers``, ``imu/data``, ``gyro/data`` and
``sensors/extra`` (the speeds), one stamp.

Every bad frame or cycle is counted by kind; each kind logs one line (the first at once, then
at most one a second with the number since). ``/diagnostics`` at ``graph.status_rate_hz``: OK
while samples arrive and nothing went wrong in the last period, WARN with what went wrong (or
before the first sample), ERROR while stale (no complete sample for ``stale_timeout_s``: the
damper controller's watchdog is then commanding its fail-safe); a step of the system clock is
WARN for one period. A bus that cannot be opened, and a bus lost to a bus-off, an interface
that went down (ENETDOWN) or a lost device (ENODEV/ENXIO), is (re)opened every
``graph.bus_retry_period_s`` (:class:`~baja_control.drivers.bus_link.BusLink`: ERROR naming
the fault meanwhile, cleared by the first frame received after it; each event counted). The
stale watchdog, the reopen and the status timer run on the steady clock (a step of the ROS or
system clock cannot stall them); the stamps are on the node's clock, measured on the steady
clock and put on the node's clock as it is when published
(:class:`~baja_control.drivers.daq_reader.DaqReader`): a step of the system clock moves them
with it at once; each step is logged and counted (``clock_steps``, ``last_clock_step_s`` in
``/diagnostics``).

Publishers offer reliable QoS (the recorder keeps everything); the controllers subscribe
best effort.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from functools import partial
from typing import Any

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import Imu, JointState

from baja_control.drivers.bus import open_bus
from baja_control.drivers.bus_link import BusLink
from baja_control.drivers.daq_decoder import DaqDecoder, DaqSampleData
from baja_control.drivers.daq_frames import DaqDbc
from baja_control.drivers.daq_params import DaqBridgeNodeParams, DaqBridgeParams
from baja_control.drivers.daq_reader import DaqReader
from baja_control.graph.topics import ACCELEROMETERS, DAQ, DIAGNOSTICS, EXTRA, GYRO, IMU, SUSPENSION
from baja_control.nodes.convert import frame_to_daq, frame_to_extra, frame_to_msgs
from baja_control.nodes.diagnostics import diagnostic_array
from baja_control.nodes.params_bridge import ParamsNode, run_node
from baja_control.nodes.qos import qos_for
from baja_control.params.paths import resolve_config
from baja_control.sensing import SensorFrame
from baja_msgs.msg import Accelerometers, DaqSample, SuspensionSensors

#: Least time between two log lines of one problem kind [s].
LOG_INTERVAL_S = 1.0


def sample_frame(sample: DaqSampleData) -> SensorFrame:
    """The decoded sample as the controllers' SensorFrame (time = the stamp [s])."""
    v = sample.values
    return SensorFrame(
        time_s=sample.stamp_ns * 1e-9,
        body_accel_mps2=v["body_accel_mps2"],
        wheel_accel_mps2=v["wheel_accel_mps2"],
        damper_pot_m=v["damper_pot_m"],
        rack_pot_m=float(v["rack_pot_m"]),
        gyro_radps=v["gyro_radps"],
        imu_euler_rad=v["imu_euler_rad"],
        imu_rate_radps=v["imu_rate_radps"],
        imu_accel_mps2=v["imu_accel_mps2"],
        vbox_speed_mps=float(v["vbox_speed_mps"]),
        cvt_secondary_speed_radps=float(v["cvt_secondary_speed_radps"]),
    )


def stamp_of(ns: int) -> Time:
    """Nanoseconds -> builtin_interfaces/Time, exact."""
    sec, nanosec = divmod(max(int(ns), 0), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def reception_ns(msg: Any, now_ns: int) -> int:
    """When ``msg`` was received [ns]: the interface's own timestamp (SocketCAN: the kernel's
    reception time; python-can's virtual bus: the sending time), both on the system clock, when
    it is plausible (within the last second); else ``now_ns``, the time it was read. So a pause of
    this thread between the frames of one cycle neither splits the cycle nor delays its stamp."""
    ts = getattr(msg, "timestamp", None)
    if isinstance(ts, float) and ts > 0.0:
        rx = int(ts * 1e9)
        if 0 <= now_ns - rx < 1_000_000_000:
            return rx
    return now_ns


class DaqBridgeNode(ParamsNode[DaqBridgeNodeParams]):
    #: The python-can interface used whatever ``bus.interface`` says (the HIL rig needs the
    #: in-process ``virtual`` one); None: the parameter's.
    bus_interface: str | None = None

    def __init__(self, sample_sink: Callable[[DaqSample, DaqSampleData], None] | None = None) -> None:
        super().__init__("daq_bridge", DaqBridgeNodeParams)
        p = self.params
        dbc = DaqDbc(resolve_config(p.dbc_file, "dbc_file"))
        self.decoder = DaqDecoder(p.narrow(DaqBridgeParams), dbc)
        #: Called with every published sample (the HIL rig records them); None: nothing.
        self.sample_sink = sample_sink
        self.interface = self.bus_interface or p.bus.interface
        self.bus_label = f"{self.interface}/{p.bus.channel}"
        self.per_sensor = p.graph.output == "per_sensor"
        self._lock = threading.Lock()  # the core: the reader thread and the status timer
        if self.per_sensor:
            self._pubs: dict[str, Any] = {
                t.name: self.create_publisher(cls, t.name, qos_for(t))
                for t, cls in (
                    (SUSPENSION, SuspensionSensors),
                    (ACCELEROMETERS, Accelerometers),
                    (IMU, Imu),
                    (GYRO, Imu),
                    (EXTRA, JointState),
                )
            }
        else:
            self._daq_pub = self.create_publisher(DaqSample, DAQ.name, qos_for(DAQ))
        self._diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS.name, qos_for(DIAGNOSTICS))
        self._logged: dict[str, tuple[float, int]] = {}  # kind -> (last log time, lines held back since)
        self._reported_bad = 0
        self._reported_steps = 0  # system clock steps shown as WARN (one status period each)
        #: The bus and its recovery; used by the reader thread only (and by close() after it).
        self.link = BusLink(self._opener(), p.graph.bus_retry_period_s, self._log_bus)
        self.reader = DaqReader(
            self.decoder, self.link, self._now_ns, time.monotonic_ns, reception_ns=reception_ns, lock=self._lock
        )
        self._stop = threading.Event()
        self.link.service(time.monotonic())  # the first open now: its failure is logged at start
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / p.graph.status_rate_hz, self._publish_diagnostics, clock=steady)
        self._warm_up()
        self._thread = threading.Thread(target=self._read, name="daq_bridge_reader", daemon=True)
        self._thread.start()

    def _opener(self) -> Callable[[], Any]:
        """What opens the bus (``bus.interface`` / ``bus.channel``; a test rig may wrap it)."""
        return partial(open_bus, self.params.bus, self.interface)

    @property
    def bus(self) -> Any:
        """The open bus (None: not open)."""
        return self.link.bus

    def _warm_up(self) -> None:
        """First-use costs (message type support, serialisers, the first log record) paid now."""
        from rclpy.serialization import serialize_message

        serialize_message(DaqSample())
        serialize_message(self._diagnostics_message())
        self.get_logger().info(
            f"ready: {self.bus_label}, DBC {self.decoder.dbc.path}, output {self.params.graph.output}, "
            f"logger period {self.decoder.dbc.period_s * 1e3:g} ms"
        )

    def _log_bus(self, level: str, text: str) -> None:
        """The bus link's events (a fault, a reopen, frames again), one line each."""
        # one call site per severity (rclpy refuses two severities from one line)
        if level == "info":
            self.get_logger().info(f"{self.bus_label}: {text}")
        else:
            self.get_logger().warning(f"{self.bus_label}: {text}")

    def subscriber_count(self) -> int:
        """Subscriptions matched to the sample topic (``sensors/daq``, or the fewest of the
        per-sensor topics): whether the controllers listen yet."""
        if self.per_sensor:
            return min(int(pub.get_subscription_count()) for pub in self._pubs.values())
        return int(self._daq_pub.get_subscription_count())

    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    # -- the reader thread -------------------------------------------------------------
    def _read(self) -> None:
        reader = self.reader
        while not self._stop.is_set():
            sample, pause = reader.step()
            while reader.clock_steps:
                step = reader.clock_steps.popleft()
                self.get_logger().warning(
                    f"system clock stepped {step.step_ns * 1e-9:+.6f} s; the stamps follow it at once "
                    f"({reader.clock.steps} step(s) so far)"
                )
            if sample is not None:
                self._publish(sample)
            if self.decoder.problems:
                self._log_problems()
            if pause > 0.0:
                self._stop.wait(pause)

    def _publish(self, sample: DaqSampleData) -> None:
        frame = sample_frame(sample)
        stamp = stamp_of(sample.stamp_ns)
        msg = frame_to_daq(frame, stamp)
        msg.channel_status = int(sample.channel_status)
        if self.per_sensor:
            susp, acc, imu, gyro = frame_to_msgs(frame, stamp)
            for name, m in (
                (SUSPENSION.name, susp),
                (ACCELEROMETERS.name, acc),
                (IMU.name, imu),
                (GYRO.name, gyro),
                (EXTRA.name, frame_to_extra(frame, stamp)),
            ):
                self._pubs[name].publish(m)
        else:
            self._daq_pub.publish(msg)
        if self.sample_sink is not None:
            self.sample_sink(msg, sample)

    def _log_problems(self) -> None:
        """One line per problem kind: the first at once, then at most one per LOG_INTERVAL_S."""
        now = time.monotonic()
        while True:
            with self._lock:
                if not self.decoder.problems:
                    return
                problem = self.decoder.problems.popleft()
            last, held = self._logged.get(problem.kind, (-1e9, 0))
            if now - last < LOG_INTERVAL_S:
                self._logged[problem.kind] = (last, held + 1)
                continue
            more = f" (+{held} more since)" if held else ""
            self._logged[problem.kind] = (now, 0)
            self.get_logger().warning(f"{problem.text}{more}")

    # -- status -----------------------------------------------------------------------
    def _publish_diagnostics(self) -> None:
        self._diag_pub.publish(self._diagnostics_message())

    def _diagnostics_message(self) -> DiagnosticArray:
        with self._lock:
            c = self.decoder.counters
            values: dict[str, Any] = dict(vars(c))
            stale, started = self.decoder.stale, self.decoder.has_samples
            offset = self.decoder.mapper.offset_ns
        bad = c.bad()
        bus_error = self.reader.error
        clock = self.reader.clock
        steps, last_step = clock.steps, clock.last_step
        if bus_error:
            level, message = DiagnosticStatus.ERROR, f"CAN bus: {bus_error}"
        elif stale:
            level, message = (
                DiagnosticStatus.ERROR,
                (f"stale: no complete logger sample for more than {self.params.stale_timeout_s * 1e3:.0f} ms"),
            )
        elif not started:
            level, message = DiagnosticStatus.WARN, "waiting for the first complete logger sample"
        elif bad > self._reported_bad:
            new = {k: v for k, v in values.items() if k not in ("frames", "samples") and v}
            level, message = DiagnosticStatus.WARN, f"bad frames or cycles since start: {new}"
        elif steps > self._reported_steps and last_step is not None:
            level = DiagnosticStatus.WARN
            message = f"system clock stepped {last_step.step_ns * 1e-9:+.6f} s (the stamps follow it; {steps} so far)"
            self._reported_steps = steps
        else:
            level, message = DiagnosticStatus.OK, "OK: logger samples arriving"
        self._reported_bad = bad
        system_off = clock.offset_ns or 0
        values["offset_s"] = None if offset is None else (offset + system_off) * 1e-9  # logger -> this node's clock
        values["clock_steps"] = steps
        values["last_clock_step_s"] = None if last_step is None else last_step.step_ns * 1e-9
        b = self.link.counters
        values.update(
            {
                "bus_error": bus_error,
                "bus_off_events": b.bus_off_events,
                "bus_down_events": b.bus_down_events,
                "device_lost_events": b.device_lost_events,
                "reopen_attempts": b.reopen_attempts,
                "reopens": b.reopens,
            }
        )
        return diagnostic_array(
            self.get_clock().now().to_msg(),
            f"{self.get_name()}: CAN logger",
            f"data logger on {self.bus_label}",
            level,
            message,
            values,
        )

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        self.link.close()


def main(args: list[str] | None = None) -> int:
    return run_node(DaqBridgeNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
