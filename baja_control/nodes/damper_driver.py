"""damper_driver node: control/damper_current -> CAN command frames; board status -> damper/feedback.

A thin adapter over :class:`~baja_control.drivers.damper_can.DamperCanDriver` (frames of
``config/can/damper_driver.dbc``, the vehicle file's MR damper ratings): each
``DamperCurrentCommand`` is clamped and sent at once; a timer every ``graph.poll_period_s``
reads the bus, updates the driver state and sends the heartbeat when no command came for
``heartbeat_period_s``. The board's feedback is published on ``damper/feedback``
(``baja_msgs/DamperFeedback``) whenever new valid status frames arrived, and
at least at ``graph.status_rate_hz`` (a missing board still has a state to report), and
``/diagnostics`` at ``graph.status_rate_hz`` and at every state change: ERROR naming the
cause (board missing, bus-off, stale feedback, a fault bit, commands stopped) while the
driver commands the fail-safe current. The bus is ``bus.interface`` / ``bus.channel``
(``socketcan`` / ``can0`` on the car; ``virtual`` in tests, in-process: the simulated board,
``damper_driver_sim``, shares this process). A bus that cannot be opened (the SocketCAN
link not up yet at boot), and a bus lost to a bus-off, an interface that went down
(ENETDOWN) or a lost device (ENODEV/ENXIO), is (re)opened every ``graph.bus_retry_period_s``
(:class:`~baja_control.drivers.bus_link.BusLink`); meanwhile the state is BUS_OFF with the
reason, until frames flow again; each event is counted in the diagnostics. On SIGINT/SIGTERM
a last frame in mode SAFE puts the board at its own safe current at once.

A managed (lifecycle) node (:mod:`baja_control.nodes.managed`): unconfigured it has no bus
and sends nothing (the board times out to its own safe current); configure validates the
parameters, reads the DBC and opens the bus; inactive, every command is answered with the
configured fail-safe current (``fail_safe_current_a``, sent at once on deactivation);
active, the commands go to the board; cleanup and shutdown send a frame in mode SAFE and
release the bus.

The driver runs on the monotonic clock (CAN runs in real time, also under sim time): its
core's times and its poll (heartbeat, timeouts, reopen) and status timers are on the steady
clock, so a step of the ROS or system clock cannot stall them.
"""

from __future__ import annotations

import time
from functools import partial
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration

from baja_control.drivers.bus import open_bus
from baja_control.drivers.damper_can import DamperCanDriver, DriverState, coil_temperature_c, reception_stamp_ns
from baja_control.drivers.damper_frames import DamperDbc
from baja_control.drivers.params import DamperDriverNodeParams, DamperDriverParams
from baja_control.drivers.topics import DAMPER_FEEDBACK
from baja_control.errors import ModelInputError
from baja_control.graph.topics import DAMPER_CURRENT, DIAGNOSTICS
from baja_control.nodes.diagnostics import diagnostic_array
from baja_control.nodes.managed import ACTIVE, ManagedParamsNode
from baja_control.nodes.params_bridge import run_node
from baja_control.nodes.qos import overriding, qos_for, subscription_qos
from baja_control.params.paths import resolve_config
from baja_control.vehicle import load_vehicle_description
from baja_msgs.msg import DamperCurrentCommand, DamperFeedback


class DamperDriverNode(ManagedParamsNode[DamperDriverNodeParams]):
    #: The python-can interface used whatever ``bus.interface`` says (the simulated board's
    #: variant needs the in-process ``virtual`` one); None: the parameter's.
    bus_interface: str | None = None
    #: The driver core, built at configure (kept after a cleanup, without its bus).
    driver: DamperCanDriver

    def __init__(self) -> None:
        super().__init__("damper_driver", DamperDriverNodeParams)
        self._entities: list[Any] = []
        #: The timers' clock: steady (a ROS or system clock step cannot stall them).
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)

    @property
    def bus(self) -> Any:
        """The driver's open bus (None: not configured, or not open)."""
        driver = getattr(self, "driver", None)
        return None if driver is None else driver.bus

    @bus.setter
    def bus(self, bus: Any) -> None:
        self.driver.set_bus(bus)

    # -- lifecycle ---------------------------------------------------------------------------
    def _configure(self) -> None:
        p = self.params
        vehicle = load_vehicle_description(p.graph.vehicle_file, self.get_namespace())
        dbc = DamperDbc(resolve_config(p.dbc_file, "dbc_file"))
        self.interface = self.bus_interface or p.bus.interface
        self.bus_label = f"{self.interface}/{p.bus.channel}"
        # a bus that cannot be opened (SocketCAN link not up yet) or was lost is (re)opened by
        # the core's tick every bus_retry_period_s: BUS_OFF meanwhile
        self.driver = DamperCanDriver(
            p.narrow(DamperDriverParams),
            vehicle.mr_damper,
            dbc,
            None,
            opener=partial(open_bus, p.bus, self.interface),
            retry_period_s=p.graph.bus_retry_period_s,
            log=self._log_bus,
        )
        self._rating = vehicle.mr_damper
        self.driver.link.service(self._now())
        self._feedback_pub = self.create_publisher(DamperFeedback, DAMPER_FEEDBACK.name, qos_for(DAMPER_FEEDBACK))
        self._diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS.name, qos_for(DIAGNOSTICS))
        sub = self.create_subscription(
            DamperCurrentCommand,
            DAMPER_CURRENT.name,
            self._on_command_message,  # type: ignore[arg-type]  # rclpy also calls (message, info) callbacks
            subscription_qos(DAMPER_CURRENT),  # keep last 1: after a stall only the newest
            qos_overriding_options=overriding(),
        )
        self._state = self.driver.state
        self._feedback = DamperFeedback()
        poll = self.create_timer(p.graph.poll_period_s, self._poll, clock=self._steady)
        self._fed = False
        status = self.create_timer(1.0 / p.graph.status_rate_hz, self._on_status_timer, clock=self._steady)
        self._entities = [self._feedback_pub, self._diag_pub, sub, poll, status]
        self._warm_up()

    def _deactivate(self, reason: str) -> None:
        """The board to the configured fail-safe current at once (inactive: every command is
        answered with it, so the board and the diagnostics see a driver in control)."""
        now = self._now()
        self.driver.request(self.driver.fail_safe_a, now)
        self.get_logger().info(f"{reason}: fail-safe {self.params.fail_safe_current_a} A sent")
        self._after(now)

    def _cleanup(self) -> None:
        if self.bus is not None:
            try:
                self.driver.close(self._now())  # mode SAFE: the board's own safe current at once
            except Exception as exc:
                self.get_logger().error(f"could not send the safe frame: {exc}")
        self._destroy_entities(self._entities)
        self._entities = []
        if self.bus is not None:
            self.driver.link.close()
            self.driver.set_bus(None, "released (unconfigured)")

    def _warm_up(self) -> None:
        """First-use costs (type support, serialisers, the first log record) paid at start-up."""
        from rclpy.serialization import serialize_message

        serialize_message(self._feedback_message())
        serialize_message(self._diagnostics_message())
        self.get_logger().info(
            f"ready: {self.bus_label}, DBC {self.driver.dbc.path}, "
            f"coil limit {self.driver.max_current_a} A, fail-safe {self.params.fail_safe_current_a} A"
        )

    def _log_bus(self, level: str, text: str) -> None:
        """The bus link's events (a fault, a reopen, frames again), one line each."""
        # one call site per severity (rclpy refuses two severities from one line)
        if level == "info":
            self.get_logger().info(f"{self.bus_label}: {text}")
        else:
            self.get_logger().warning(f"{self.bus_label}: {text}")

    @staticmethod
    def _now() -> float:
        return time.monotonic()

    def _on_command_message(self, msg: DamperCurrentCommand, info: dict[str, Any]) -> None:
        """A command from the topic: refused when it waited longer than ``command_timeout_s``
        since its publication (the middleware's source time, on this computer's system clock:
        the damper controller runs on the same computer; judged so also beside a sim-time
        run, whose header stamps are on another clock), else :meth:`on_command`."""
        sent_ns = int(info.get("source_timestamp") or 0)
        if sent_ns > 0:
            age_s = (time.time_ns() - sent_ns) * 1e-9
            if self.driver.refuse_if_stale(age_s):
                self.get_logger().warning(
                    f"refused a command published {age_s * 1e3:.0f} ms ago (command_timeout_s "
                    f"{self.params.command_timeout_s * 1e3:.0f} ms; {self.driver.counters.stale_commands} so far)",
                    throttle_duration_sec=1.0,
                )
                self._after(self._now())
                return
        self.on_command(msg)

    def on_command(self, msg: DamperCurrentCommand) -> None:
        now = self._now()
        try:
            # inactive: the configured fail-safe instead of the command
            self.driver.request(msg.current_a if self.lifecycle_state == ACTIVE else self.driver.fail_safe_a, now)
        except ModelInputError as exc:
            self.get_logger().error(f"refused: {exc}", throttle_duration_sec=1.0)
        self._after(now)

    def _poll(self) -> None:
        now = self._now()
        taken = self.driver.tick(now)
        if taken:
            self._publish_feedback(now)
        self._after(now)

    def _publish_feedback(self, now: float) -> None:
        self._feedback_pub.publish(self._feedback_message(now))
        self._fed = True

    def _after(self, now: float) -> None:
        if self.driver.state != self._state:
            old, self._state = self._state, self.driver.state
            text = f"{old.name} -> {self._state.name}" + (f": {self.driver.reason}" if self.driver.reason else "")
            if self._state == DriverState.OK:
                self.get_logger().info(text)
            else:
                self.get_logger().warning(text)
            self._publish_feedback(now)
            self._publish_diagnostics()

    def _on_status_timer(self) -> None:
        """/diagnostics; and the feedback too if no status frame made one since the last tick
        (a missing board still has a state to report). The state is brought to this instant
        first: after a stall of this process the timer can run before the poll, and must not
        report the state from before the stall."""
        now = self._now()
        self.driver.update(now)
        self._after(now)
        if not self._fed:
            self._publish_feedback(now)
        self._fed = False
        self._publish_diagnostics()

    def close(self) -> None:
        """On the way out: the board to its own safe current now, then release the bus."""
        if not self.configured:
            return
        try:
            self.driver.close(self._now())
        except Exception as exc:
            print(f"damper_driver: could not send the safe frame on exit: {exc}", flush=True)
        if self.context.ok():
            try:
                self._publish_diagnostics()
                self._diag_pub.wait_for_all_acked(Duration(seconds=0.2))
            except Exception:
                pass
        if self.bus is not None:
            self.driver.link.close()

    # -- messages ------------------------------------------------------------------------
    def _feedback_message(self, now: float | None = None) -> DamperFeedback:
        d = self.driver
        msg = self._feedback
        clock_ns = self.get_clock().now().nanoseconds
        if now is not None and d.status_time_s > -1e300:
            clock_ns -= int((now - d.status_time_s) * 1e9)  # when the frame was taken, on this node's clock
            clock_ns = reception_stamp_ns(clock_ns, d.status_bus_time_s, self.params.board_timeout_s)
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(max(clock_ns, 0), 1_000_000_000)
        cur, coil = d.current_status, d.coil_status
        if cur is not None:
            msg.measured_current_a = np.asarray(cur.current_a, dtype=float)
            msg.undervoltage = cur.undervoltage
            msg.command_timeout = cur.command_timeout
            msg.command_checksum_error = cur.command_checksum_error
            msg.command_counter_error = cur.command_counter_error
            msg.board_output_mode = cur.output_mode
        if coil is not None:
            r = np.asarray(coil.resistance_ohm, dtype=float)
            valid = np.asarray(coil.resistance_valid, dtype=bool)
            msg.coil_resistance_ohm = r
            msg.resistance_valid = valid.tolist()
            msg.coil_temperature_c = np.where(valid, coil_temperature_c(r, self._rating), 0.0)
            msg.supply_voltage_v = coil.supply_voltage_v
            msg.open_coil = list(coil.open_coil)
            msg.short_circuit = list(coil.short_circuit)
            msg.over_temperature = list(coil.over_temperature)
        msg.commanded_current_a = d.commanded_a
        msg.state = int(d.state)
        msg.reason = d.reason
        c = d.counters
        msg.bad_checksum_frames = c.bad_checksum_frames
        msg.repeated_counter_frames = c.repeated_counter_frames
        msg.lost_frames = c.lost_frames
        msg.malformed_frames = c.malformed_frames
        msg.unknown_frames = c.unknown_frames
        msg.frames_sent = c.frames_sent
        msg.send_errors = c.send_errors
        msg.failsafe_entries = c.failsafe_entries
        return msg

    def _publish_diagnostics(self) -> None:
        self._diag_pub.publish(self._diagnostics_message())

    def _diagnostics_message(self) -> DiagnosticArray:
        d = self.driver
        if d.state == DriverState.OK:
            level, message = DiagnosticStatus.OK, "OK: commanding the board"
        elif d.state == DriverState.COMMAND_STALE and not d.has_commanded:
            level, message = DiagnosticStatus.WARN, d.reason  # nothing commanded, nothing lost
        else:
            level = DiagnosticStatus.ERROR
            message = f"{d.state.name}: {d.reason}; fail-safe {self.params.fail_safe_current_a} A commanded"
        values: dict[str, Any] = {"state": d.state.name, "commanded_current_a": np.round(d.commanded_a, 4).tolist()}
        if d.current_status is not None:
            values["measured_current_a"] = list(d.current_status.current_a)
        if d.coil_status is not None:
            values["coil_resistance_ohm"] = list(d.coil_status.resistance_ohm)
            values["supply_voltage_v"] = d.coil_status.supply_voltage_v
        values.update(vars(d.counters))
        b = d.link.counters
        values.update(
            {
                "bus_error": d.link.error,
                "bus_off_events": b.bus_off_events,
                "bus_down_events": b.bus_down_events,
                "device_lost_events": b.device_lost_events,
                "reopen_attempts": b.reopen_attempts,
                "reopens": b.reopens,
            }
        )
        return diagnostic_array(
            self.get_clock().now().to_msg(),
            f"{self.get_name()}: CAN board",
            f"damper driver board on {self.bus_label}",
            level,
            message,
            values,
        )


def main(args: list[str] | None = None) -> int:
    return run_node(DamperDriverNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
