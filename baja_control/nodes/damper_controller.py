"""damper_controller node: force demand -> safe coil currents, watchdog, diagnostics.

A thin adapter over :class:`DamperController` (inverse of the Table 3-14 polynomial, clamp
to [0, I_max], I^2t budget, coil limits, watchdog), built from the vehicle file's MR damper
ratings. Each demand on ``control/force_demand`` (or handed over in-process by the composed
control stack) is stepped at once (lowest latency) and the current published on
``control/damper_current`` with the demand's stamp.

The safety policy is :mod:`baja_control.graph.freshness` (pure; this node only adapts the
messages): a demand stamped more than ``graph.max_future_stamp_s`` ahead of this node's clock
is rejected and counted (diagnostics WARN, then ERROR once as many in a row were rejected as
the watchdog lets go missing, :func:`missed_demands_tolerated`); in real time a demand counts
as sampled at ``min(stamp, receive time)``, so a sensor host whose clock runs ahead cannot
delay the fail-safe (on sim time the stamp alone: it is the simulator's clock). One deadline timer, re-armed by every
accepted demand, fires when the newest demand becomes ``watchdog.stale_timeout_s`` old (35
ms in ``config/control.yaml``) — the age test the core applies: it is then stepped with the
last, now stale, demand, which yields the configured fail-safe current; the event is logged,
counted and published on ``/diagnostics``. While stale the same timer fires at the control
period and keeps publishing the fail-safe current; a fresh demand returns the controller to
nominal. While demands arrive on time the timer never fires, so the nominal path costs no
timer wake-up. In real time the deadline timer runs on the steady clock and a demand's age
grows on it from its age at arrival (this node's clock minus the sample time), so a step of
the system clock can neither stall the watchdog nor hold it off; on sim time both are on
the simulator's clock. Before the first demand nothing is published (nothing is lost yet; the driver
holds its power-on safe current). On SIGINT/SIGTERM the fail-safe current is published
(state FAILSAFE_SHUTDOWN) before the node exits. A current outside [0, I_max] or a NaN can
never be published.

A managed (lifecycle) node (:mod:`baja_control.nodes.managed`): it starts *unconfigured*
and publishes nothing. configure validates the parameters (a bad one: the transition
fails, one log line naming it), loads the vehicle file and builds the inverse and the
publishers; *inactive*, every demand is answered with the configured fail-safe current
(``watchdog.fail_safe_mode``: 0 A soft or the handling current; state FAILSAFE_SHUTDOWN),
as on deactivation and on the error transition, so the driver is never left on the last
nominal current; *active*, demands are stepped as above; cleanup and shutdown command the
fail-safe (if configured) and release the publishers, timers and the core. The command
publisher is a plain one, not a lifecycle publisher: an inactive node must still be able to
command the fail-safe.

The measured coils: the newest ``damper/feedback`` (DamperFeedback of the damper driver) is
taken at most every ``FEEDBACK_TAKE_PERIOD_S`` from a subscription outside the executor's
wait set (no wake-up of its own); while it is fresh (:func:`feedback_fresh`: younger than
``watchdog.feedback_max_age_s`` on this node's clock, and not stamped more than
``graph.max_future_stamp_s`` ahead of it: a driver on another clock, such as the wall clock
beside a lockstep run, never counts as fresh), the core limits each coil with a valid measured resistance R
to the measured supply voltage (the rated one when the board reports none) over R as well
as to the model's V / R(T) and I^2t limits (one limit, in the core's kernel; the I^2t state
advances on the limited current); without fresh feedback the model's limits alone.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy

from baja_control.damper_controller import DamperControllerParams, DamperDemand
from baja_control.damper_controller.controller import DamperCommand, DamperController
from baja_control.graph import freshness
from baja_control.graph.chain import build_chain
from baja_control.graph.freshness import CommandState, Level
from baja_control.graph.node_params import DamperControllerNodeParams
from baja_control.graph.topics import DAMPER_CURRENT, DAMPER_FEEDBACK, DAMPER_STATUS, DIAGNOSTICS, FORCE_DEMAND
from baja_control.nodes.convert import command_to_msg, to_nanoseconds, to_seconds
from baja_control.nodes.diagnostics import diagnostic_array
from baja_control.nodes.managed import ACTIVE, INACTIVE, ManagedParamsNode
from baja_control.nodes.params_bridge import run_node
from baja_control.nodes.qos import overriding, qos_for
from baja_control.vehicle import load_vehicle_description
from baja_msgs.msg import ControllerStatus, DamperCurrentCommand, DamperFeedback, DamperForceDemand

NOMINAL = CommandState.NOMINAL
STALE = CommandState.FAILSAFE_STALE
INVALID = CommandState.FAILSAFE_INVALID
SHUTDOWN = CommandState.FAILSAFE_SHUTDOWN
STATE_NAMES = {
    NOMINAL: "nominal",
    STALE: "fail-safe: stale demand",
    INVALID: "fail-safe: invalid demand",
    SHUTDOWN: "fail-safe: controller stopping",
}
#: How long the exit waits for the fail-safe command to be acknowledged [s].
EXIT_ACK_TIMEOUT_S = 0.5
#: How often the newest damper/feedback is taken [s] (the coils' resistance changes over
#: seconds: 30 s thermal constant; a quarter of watchdog.feedback_max_age_s).
FEEDBACK_TAKE_PERIOD_S = 0.05


class DamperControllerNode(ManagedParamsNode[DamperControllerNodeParams]):
    #: The core, built at configure (kept after a cleanup until the next configure replaces it).
    core: DamperController

    def __init__(self, subscribe_demand: bool = True) -> None:
        super().__init__("damper_controller", DamperControllerNodeParams)
        self._subscribe_demand = subscribe_demand
        self._pub: Any = None
        self.state: CommandState = STALE  # nothing received yet: fail-safe until the first demand
        self.failsafe_entries = 0
        self.future_stamps = 0
        self._future_in_a_row = 0
        self.last_event = "unconfigured"
        self._entities: list[Any] = []
        # The measured coils (damper/feedback): taken at most every FEEDBACK_TAKE_PERIOD_S
        # from a subscription outside the executor's wait set (no wake-up of its own).
        self._feedback_sub: Any = None
        self._next_feedback_take = 0.0
        self._coil_resistance_ohm = np.full(4, np.nan)
        self._coil_stamp_s = -np.inf
        self._coil_supply_v = 0.0

    # -- lifecycle ---------------------------------------------------------------------------
    def _configure(self) -> None:
        damper = self.params.narrow(DamperControllerParams)
        vehicle = load_vehicle_description(self.params.graph.vehicle_file, self.get_namespace())
        chain = build_chain(vehicle, damper=damper)
        warm = chain.warm_up()  # no compilation in the first control cycle
        self.core = chain.damper
        p = self.core.params
        self.max_current_a = self.core.rating.max_current_a
        self._timeout_s = p.watchdog.stale_timeout_s
        self._future_s = self.params.graph.max_future_stamp_s
        self._future_ns = freshness.seconds_to_ns(self._future_s)
        self._feedback_max_age_s = p.watchdog.feedback_max_age_s
        self._error_after = freshness.missed_demands_tolerated(self._timeout_s, p.period_s)
        self._sim_time = bool(self.get_parameter("use_sim_time").value)
        # A plain publisher, not a lifecycle one: the inactive node must still command the
        # fail-safe (a lifecycle publisher would drop it).
        self._pub = self.create_publisher(
            DamperCurrentCommand, DAMPER_CURRENT.name, qos_for(DAMPER_CURRENT), qos_overriding_options=overriding()
        )
        self._status_pub = self.create_publisher(ControllerStatus, DAMPER_STATUS.name, qos_for(DAMPER_STATUS))
        self._diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS.name, qos_for(DIAGNOSTICS))
        self._entities = [self._pub, self._status_pub, self._diag_pub]
        if self._subscribe_demand:
            self._entities.append(
                self.create_subscription(
                    DamperForceDemand,
                    FORCE_DEMAND.name,
                    self.on_demand,
                    qos_for(FORCE_DEMAND),
                    qos_overriding_options=overriding(),
                )
            )
        self._feedback_sub = self.create_subscription(
            DamperFeedback,
            DAMPER_FEEDBACK.name,
            _ignore,
            QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT),
        )
        self._feedback_sub.polled = True  # the lean executor leaves it out of its wait set
        self._entities.append(self._feedback_sub)
        self._last: DamperDemand | None = None
        self.state = STALE
        self.last_event = "inactive: fail-safe until activated"
        # Fires when the newest demand turns stale (re-armed in on_demand), then at the control
        # period while stale (the fail-safe current held). Idle until the first demand.
        self._hold_ns = int(p.period_s * 1e9)
        # real time: the steady clock (a system clock step cannot stall the watchdog); sim time:
        # the simulator's clock, which the stamps are on
        clock = None if self._sim_time else Clock(clock_type=ClockType.STEADY_TIME)
        self._arrival_steady_s = 0.0  # when the newest demand arrived [s, steady clock]
        self._age_at_arrival_s = 0.0  # its age then [s]: this node's clock minus its sample time
        self._deadline = self.create_timer(self._timeout_s, self._watch, clock=clock)
        self._deadline.cancel()  # the first demand's reset() starts it
        self._status_timer = self.create_timer(
            1.0 / self.params.graph.status_rate_hz, self._publish_status, clock=clock
        )
        self._entities += [self._deadline, self._status_timer]
        self._warm_up_messages(warm.damper_command)

    def _activate(self) -> None:
        self._last = None  # the watchdog is armed by the first demand after activation
        self.last_event = "active: waiting for the first demand"
        self._publish_diagnostics()

    def _deactivate(self, reason: str) -> None:
        self._deadline.cancel()  # inactive: each demand is answered with the fail-safe, no timer
        self._last = None
        self.command_failsafe(f"damper controller {reason}")

    def _cleanup(self) -> None:
        if self._pub is not None and self.context.ok():
            # the last (fail-safe) command must reach every subscriber before its writer goes
            self._pub.wait_for_all_acked(Duration(seconds=EXIT_ACK_TIMEOUT_S))
        self._destroy_entities(self._entities)
        self._entities = []
        self._pub = None
        self._feedback_sub = None

    def _warm_up_messages(self, cmd: DamperCommand) -> None:
        """First-use costs (type support, serialisers, the diagnostics' formatting) paid now,
        not in the first control cycle: one command (from the chain's warm-up, the core is not
        stepped again) and one diagnostics message built and serialised, nothing published."""
        from rclpy.serialization import serialize_message

        serialize_message(command_to_msg(cmd, 0.0, self.max_current_a, NOMINAL))
        serialize_message(self._diagnostics_message())
        serialize_message(ControllerStatus())
        # the first log record (its /rosout publisher) costs tens of ms: pay it at start-up
        self.get_logger().info(
            f"ready: coil limit {self.max_current_a} A, watchdog {self._timeout_s} s, "
            f"fail-safe {self.core.params.watchdog.fail_safe_mode}"
        )

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def on_demand(self, msg: DamperForceDemand) -> None:
        """One demand (from the topic, or handed over in-process): step at once (active), the
        fail-safe (inactive), nothing (unconfigured: the driver holds its power-on safe current)."""
        if self.lifecycle_state != ACTIVE:
            if self.lifecycle_state == INACTIVE:
                self._step_failsafe(msg.header.stamp)
            return
        stamp_ns = to_nanoseconds(msg.header.stamp)
        now_ns = self.get_clock().now().nanoseconds
        if freshness.rejects_stamp(stamp_ns, now_ns, self._future_ns):
            self.future_stamps += 1
            self._future_in_a_row += 1
            self.last_event = (
                f"rejected a demand stamped {freshness.stamp_ahead_ns(stamp_ns, now_ns) * 1e-9:.3f} s ahead of this "
                f"node's clock ({self.future_stamps} so far)"
            )
            self.get_logger().warning(self.last_event, throttle_duration_sec=1.0)
            self._publish_diagnostics()
            return
        self._future_in_a_row = 0
        sampled, now = freshness.sampled_time(to_seconds(msg.header.stamp), now_ns * 1e-9, self._sim_time)
        demand = DamperDemand(
            time_s=now,
            stamp_s=sampled,
            force_n=np.array(msg.mr_axial_force_n, dtype=float),
            velocity_mps=np.array(msg.damper_velocity_mps, dtype=float),
            selector=np.array(msg.damper_accel_mps2, dtype=float),
        )
        self._last = demand
        self._arrival_steady_s = time.monotonic()
        self._age_at_arrival_s = now - sampled
        self._arm_deadline(sampled, now)
        self._step(demand, msg.header.stamp)

    def _arm_deadline(self, sampled_s: float, now_s: float) -> None:
        """Let the deadline timer fire when a demand sampled at ``sampled_s`` turns stale."""
        remaining = freshness.deadline_in_s(sampled_s, now_s, self._timeout_s)
        self._deadline.timer_period_ns = int(remaining * 1e9)  # rcl: the period first, then
        self._deadline.reset()  # the reset sets the next call to now + period

    def _watch(self) -> None:
        """The deadline timer: the newest demand turned stale (or is still stale)."""
        if self._last is None:
            # Nothing was ever commanded, so nothing is lost: the topic stays silent and the
            # driver (or the simulated plant) holds its own power-on safe current. The
            # watchdog is armed by the first demand.
            return
        stamp_now = self._now_s()
        if self._sim_time:
            now = stamp_now
        else:  # the demand's age grown on the steady clock since it arrived
            age = freshness.grown_age_s(self._age_at_arrival_s, self._arrival_steady_s, time.monotonic())
            now = self._last.stamp_s + age
        if not freshness.is_stale(now - self._last.stamp_s, self._timeout_s):
            self._arm_deadline(self._last.stamp_s, now)  # not stale yet (a timer may fire on the dot)
            return
        if self._deadline.timer_period_ns != self._hold_ns:  # while stale, fire at the control period
            self._deadline.timer_period_ns = self._hold_ns
            self._deadline.reset()
        d = self._last
        self._step(DamperDemand(now, d.stamp_s, d.force_n, d.velocity_mps, d.selector), stamp_now)

    def _step(self, demand: DamperDemand, stamp: Any, forced_state: CommandState | None = None) -> None:
        if demand.time_s >= self._next_feedback_take:
            self._take_feedback(demand.time_s)
        if freshness.feedback_fresh(demand.time_s - self._coil_stamp_s, self._feedback_max_age_s, self._future_s):
            cmd = self.core.step(demand, self._coil_resistance_ohm, self._coil_supply_v)
        else:
            cmd = self.core.step(demand)
        if forced_state is not None:
            state = forced_state
        else:
            state = freshness.command_state(demand.time_s - demand.stamp_s, self._timeout_s, cmd.fail_safe)
        # The command first: logging (a /rosout publish) and diagnostics can wait, the current cannot.
        self._pub.publish(command_to_msg(cmd, stamp, self.max_current_a, state))
        if forced_state is None:  # a forced fail-safe is no watchdog finding
            for event in cmd.events:
                self.get_logger().warning(f"watchdog: {event}")
        if state != self.state:
            if state != NOMINAL:
                self.failsafe_entries += 1
            self.last_event = f"{STATE_NAMES[self.state]} -> {STATE_NAMES[state]} at {demand.time_s:.3f} s"
            if state != NOMINAL:
                self.get_logger().warning(self.last_event)
            else:
                self.get_logger().info(self.last_event)
            self.state = state
            self._publish_diagnostics()

    def _step_failsafe(self, stamp: Any) -> None:  # a Time message or seconds
        """The fail-safe current (a demand that cannot be fresh), state SHUTDOWN."""
        now = self._now_s()
        zeros = np.zeros(4)
        self._step(DamperDemand(now, -1.0e9, zeros, zeros, zeros), stamp, forced_state=SHUTDOWN)

    def command_failsafe(self, reason: str) -> None:
        """Publish the fail-safe current now, state SHUTDOWN."""
        now = self._now_s()
        self._step_failsafe(now)
        self.last_event = f"{reason}: fail-safe current commanded at {now:.3f} s"
        self._publish_diagnostics()

    def _take_feedback(self, now_s: float) -> None:
        """The newest damper/feedback, if one arrived: the coils' measured resistance."""
        self._next_feedback_take = now_s + FEEDBACK_TAKE_PERIOD_S
        got = self._feedback_sub.handle.take_message(DamperFeedback, False)
        if got is None:
            return
        msg = got[0]
        valid = np.asarray(msg.resistance_valid, dtype=bool)
        self._coil_resistance_ohm = np.where(valid, np.asarray(msg.coil_resistance_ohm, dtype=float), np.nan)
        self._coil_supply_v = float(msg.supply_voltage_v) if msg.supply_voltage_v > 0.0 else 0.0
        self._coil_stamp_s = to_seconds(msg.header.stamp) if bool(valid.any()) else -np.inf

    def close(self) -> None:
        """On the way out (SIGINT/SIGTERM, shutdown): the driver must not hold the last current."""
        if self._pub is not None and self.context.ok():
            try:
                self.command_failsafe("damper controller stopping")
                # A reliable sample not yet acknowledged is discarded with its writer: wait
                # (bounded) until every subscriber (the driver, the recorder) has it.
                if not self._pub.wait_for_all_acked(Duration(seconds=EXIT_ACK_TIMEOUT_S)):
                    print(
                        "damper_controller: the fail-safe command was not acknowledged by every "
                        f"subscriber within {EXIT_ACK_TIMEOUT_S} s",
                        flush=True,
                    )
            except Exception as exc:
                print(f"damper_controller: could not publish the fail-safe on exit: {exc}", flush=True)

    def _publish_status(self) -> None:
        c = self.core
        msg = ControllerStatus()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.node_name = self.get_name()
        msg.level = ControllerStatus.LEVEL_OK if self.state == NOMINAL else ControllerStatus.LEVEL_ERROR
        if msg.level == ControllerStatus.LEVEL_OK and self.future_stamps:
            msg.level = ControllerStatus.LEVEL_WARN
        msg.cycles = int(c.steps)
        counters = c.watchdog.counters
        msg.rejected_samples = int(
            counters.periods.get("non_finite", 0) + counters.periods.get("out_of_range", 0) + self.future_stamps
        )
        msg.stale_events = int(counters.periods.get("stale", 0))
        msg.failsafe_entries = self.failsafe_entries
        msg.message = self.last_event
        self._status_pub.publish(msg)
        self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        self._diag_pub.publish(self._diagnostics_message())

    def _diagnostics_message(self) -> DiagnosticArray:
        c = self.core
        if self.state != NOMINAL:
            level = DiagnosticStatus.ERROR
        else:
            checks = freshness.rejection_level(self.future_stamps, self._future_in_a_row, self._error_after)
            level = _DIAGNOSTIC_LEVELS[checks]
        message = STATE_NAMES[self.state] + (
            f"; {self.future_stamps} future-stamped demands rejected" if self.future_stamps else ""
        )
        counters = c.watchdog.counters
        values = {
            "failsafe_entries": self.failsafe_entries,
            "watchdog_events": counters.events,
            "stale_periods": counters.periods.get("stale", 0),
            "non_finite_periods": counters.periods.get("non_finite", 0),
            "out_of_range_periods": counters.periods.get("out_of_range", 0),
            "future_stamped_demands": self.future_stamps,
            "mean_current_a": np.round(c.mean_current_a, 4).tolist(),
            "coil_temperature_c": np.round(c.budget.temperature_c, 2).tolist(),
            "last_event": self.last_event,
        }
        return diagnostic_array(
            self.get_clock().now().to_msg(), f"{self.get_name()}: dampers", "LORD RD-8041-1 x4", level, message, values
        )


_DIAGNOSTIC_LEVELS = {
    Level.OK: DiagnosticStatus.OK,
    Level.WARN: DiagnosticStatus.WARN,
    Level.ERROR: DiagnosticStatus.ERROR,
}


def _ignore(msg: DamperFeedback) -> None:
    return None


def main(args: list[str] | None = None) -> int:
    return run_node(DamperControllerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
