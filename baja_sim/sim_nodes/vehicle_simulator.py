"""vehicle_simulator node: the 12-DOF model (baja_sim.vehicle.simulate) on ROS topics.

The core's closed-loop hook is the adapter: at every sensor period the hook
publishes the true state on ``sim/state`` (and ``/clock`` in lockstep), then

- ``lockstep``: a command acts ``sim.command_latency_s`` after its sample (one
  control period, as offline), so the simulator waits for it (same header stamp)
  only when it is due, or until ``sim.lockstep_timeout_s`` passes (reported, the
  newest command kept). The chain computes the command of sample k while the core
  integrates the period after it: the two overlap, as on the car, and each run is
  still repeatable (the command applied at every step is fixed by the stamps);
- ``realtime``: sleeps until the wall clock reaches the sample time, so every
  latency of the graph is real, and uses the newest command received. Samples
  are stamped with the wall clock when they are published (as a sensor stamps
  its samples); if the core falls behind real time the overrun is counted and
  logged, and the controllers still judge freshness in real time.

The hook is called at every integration step (``sim.state_period_s``, 1 kHz).
At each control instant (``sim.control_period_s``, 100 Hz) the node publishes
``sim/truth_block`` — the 1 kHz samples since the previous instant, which the
sensor emulator low-passes at 1 kHz before sampling, exactly as the offline
loop — and ``sim/state`` (the full true state of the instant).

The command is the MR axial force of ``control/force_demand`` with the ``ideal``
plant (clipped to the vehicle's ``mr_damper.force_limits_n``), or the coil current of
``control/damper_current`` with ``bouc_wen``. In lockstep it acts
``sim.command_latency_s`` after its sample (one control period, as offline); in
real time it acts when it arrives. A non-finite command is never applied
(counted and reported; the previous command stays).

Parameters: the vehicle (``config/vehicle.yaml``) plus ``scenario.*`` and
``sim.*`` (``config/graph.yaml``).
"""

from __future__ import annotations

import sys
import threading
import time
from collections import deque
from typing import Any

import numpy as np
from rosgraph_msgs.msg import Clock

from baja_control.atomic import write_text_atomic
from baja_control.graph.topics import CLOCK, DAMPER_CURRENT, FORCE_DEMAND, SIM_STATE, TRUTH_BLOCK
from baja_control.names import Plant
from baja_control.nodes.convert import block_to_msg, state_to_msg, to_nanoseconds, to_time
from baja_control.nodes.params_bridge import ParamsNode, run_node
from baja_control.nodes.qos import qos_for
from baja_msgs.msg import DamperCurrentCommand, DamperForceDemand, TruthBlock, VehicleState
from baja_sim.desk_graph.node_params import VehicleSimulatorParams
from baja_sim.desk_graph.scenario import build_scenario
from baja_sim.vehicle_params import VehicleParams


class _RosHook:
    """The core's controller hook, bridged to topics (runs in the simulation thread):
    called at every state sample. The node applies the command latency; in lockstep the
    hook declares one step of it to the core (each call returns the next step's command),
    so every published sample is under the command that acts from it, as the offline
    loop's (baja_sim.closed_loop). In real time the newest command acts at once."""

    def __init__(self, node: VehicleSimulator) -> None:
        self.node = node
        self.period_s = node.params.sim.state_period_s
        self.latency_s = self.period_s * node.ahead_steps

    def reset(self) -> None:
        pass

    def step(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        return self.node.exchange(sample)


class VehicleSimulator(ParamsNode[VehicleSimulatorParams]):
    def __init__(self) -> None:
        super().__init__("vehicle_simulator", VehicleSimulatorParams)
        p = self.params
        self.lockstep = p.sim.mode == "lockstep"
        self._state_pub = self.create_publisher(VehicleState, SIM_STATE.name, qos_for(SIM_STATE))
        self._block_pub = self.create_publisher(TruthBlock, TRUTH_BLOCK.name, qos_for(TRUTH_BLOCK))
        self._block: list[dict[str, np.ndarray]] = []
        self._clock_pub = self.create_publisher(Clock, CLOCK.name, qos_for(CLOCK)) if self.lockstep else None
        # Both commands are watched: the plant's own is applied; in lockstep the simulator
        # waits for both, so the whole chain (damper controller included) is in step.
        self.create_subscription(DamperForceDemand, FORCE_DEMAND.name, self._on_force, qos_for(FORCE_DEMAND))
        self.create_subscription(DamperCurrentCommand, DAMPER_CURRENT.name, self._on_current, qos_for(DAMPER_CURRENT))
        self._stamps_ns = {"force": -1, "current": -1}
        self._cond = threading.Condition()
        self._command = np.zeros(4)
        sim = p.sim
        self._substeps = int(round(sim.control_period_s / sim.state_period_s))
        self._latency_steps = int(round(sim.command_latency_s / sim.state_period_s))
        #: steps between an exchange and the command it returns acting (see _RosHook)
        self.ahead_steps = 1 if self.lockstep and self._latency_steps >= 1 else 0
        self._calls = 0
        self._awaiting: deque[tuple[int, int]] = deque()  # (step it acts at, sample stamp ns)
        self._by_stamp: dict[int, np.ndarray] = {}  # lockstep: applied command per sample stamp
        self._output = np.zeros(4)
        self.timeouts = 0
        self.plant_timeouts = 0
        self._command_wall = 0.0  # wall time of the last command (real time: the plant's own timeout)
        self._plant_safe = False
        self.overruns = 0
        self.rejected_commands = 0
        self.samples = 0
        self._wall0 = 0.0
        self._stop = threading.Event()
        self.done = threading.Event()
        self.scenario = build_scenario(p.scenario, output_rate_hz=1.0 / p.sim.state_period_s)
        self._thread = threading.Thread(target=self._run, name="simulation", daemon=True)
        self._thread.start()

    # --- command input (executor thread) ---------------------------------------------
    def _accept(self, kind: str, values: Any, stamp) -> None:
        applies = (kind == "force") == (self.params.sim.plant == Plant.IDEAL)
        if not applies:
            with self._cond:
                self._stamps_ns[kind] = to_nanoseconds(stamp)
                self._cond.notify_all()
            return
        cmd = np.asarray(values, dtype=float)
        if cmd.shape != (4,) or not np.all(np.isfinite(cmd)):
            self.rejected_commands += 1
            self.get_logger().warning(f"rejected non-finite command {cmd.tolist()!r}; keeping the previous one")
            return
        if self.params.sim.plant == Plant.IDEAL:
            lo, hi = self.params.mr_damper.force_limits_n
            cmd = np.clip(cmd, lo, hi)
        with self._cond:
            self._command = cmd
            self._command_wall = time.monotonic()
            stamp_ns = to_nanoseconds(stamp)
            self._stamps_ns[kind] = stamp_ns
            if self.lockstep:
                self._by_stamp[stamp_ns] = cmd
            self._cond.notify_all()

    def _on_force(self, msg: DamperForceDemand) -> None:
        self._accept("force", msg.mr_axial_force_n, msg.header.stamp)

    def _on_current(self, msg: DamperCurrentCommand) -> None:
        self._accept("current", msg.current_a, msg.header.stamp)

    # --- simulation thread -----------------------------------------------------------------
    def exchange(self, sample: dict[str, np.ndarray]) -> np.ndarray:
        """Publish one sample, return the command to apply (see the module docstring)."""
        if self._stop.is_set():
            raise _Stopped()
        k = self._calls
        self._calls += 1
        if k == 0 and not self.lockstep:  # align sim time 0 with now: the core's set-up is not a lag
            self._wall0 = time.monotonic()
            self._command_wall = self._wall0  # the plant's command timeout counts from the start
        self._block.append(sample)
        if k % self._substeps:  # between control instants: integrate on, publish nothing
            return self._apply(k + self.ahead_steps)
        t = float(sample["time_s"])
        if self.lockstep:
            stamp = to_time(t)
        else:
            delay = self._wall0 + t - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            elif delay < -self.params.sim.control_period_s:
                self.overruns += 1  # the core cannot keep real time here: report, do not pretend
                self.get_logger().warning(
                    f"real time: {-delay * 1e3:.1f} ms behind the wall clock at t = {t:.2f} s "
                    f"({self.overruns} overruns)",
                    throttle_duration_sec=2.0,
                )
            # A sample is stamped when it is taken, as a sensor would: the graph's latency and
            # its watchdogs see real time even if the simulator itself falls behind.
            stamp = self.get_clock().now().to_msg()
        if self._clock_pub is not None:
            self._clock_pub.publish(Clock(clock=stamp))
        self._block_pub.publish(block_to_msg(self._block, stamp))
        self._block = []
        self._state_pub.publish(state_to_msg(sample, stamp))
        self.samples += 1
        if self.lockstep:
            self._awaiting.append((k + self._latency_steps, to_nanoseconds(stamp)))
        return self._apply(k + self.ahead_steps)

    def _apply(self, k: int) -> np.ndarray:
        """The command in force at step k: lockstep applies each one its latency after its
        sample (as offline), waiting for it only then; real time applies the newest on arrival."""
        if not self.lockstep:
            with self._cond:
                if time.monotonic() - self._command_wall > self.params.sim.plant_command_timeout_s:
                    # No command for too long: the plant, like the driver board, goes safe on its own.
                    if not self._plant_safe:
                        self._plant_safe = True
                        self.plant_timeouts += 1
                        self.get_logger().error(
                            f"no command for {self.params.sim.plant_command_timeout_s} s: the plant falls back "
                            f"to its safe command ({self.plant_timeouts} plant timeouts)"
                        )
                    return np.zeros(4)
                self._plant_safe = False
                return self._command.copy()
        while self._awaiting and self._awaiting[0][0] <= k:
            _, want = self._awaiting.popleft()
            self._output = self._await_command(want)
        return self._output

    def _await_command(self, want: int) -> np.ndarray:
        """Block until both commands of the sample stamped ``want`` (ns) are in (or the timeout)."""
        with self._cond:
            ok = self._cond.wait_for(
                lambda: all(v >= want for v in self._stamps_ns.values()) or self._stop.is_set(),
                timeout=self.params.sim.lockstep_timeout_s,
            )
            if self._stop.is_set():
                raise _Stopped()
            cmd = self._by_stamp.pop(want, None)
            for old in [s for s in self._by_stamp if s < want]:
                del self._by_stamp[old]
            if not ok or cmd is None:
                self.timeouts += 1
                self.get_logger().warning(
                    f"lockstep: no command for t = {want * 1e-9:.3f} s within {self.params.sim.lockstep_timeout_s} s "
                    f"({self.timeouts} timeouts); applying the newest command received"
                )
                cmd = self._command
            return cmd.copy()

    def _graph_ready(self) -> bool:
        """sim/state has its subscribers and, in lockstep, every link of the control chain
        (sensors -> system controller -> damper controller -> here) is discovered."""
        p = self.params.sim
        name = self.resolve_topic_name
        if any(self.count_subscribers(name(topic)) < count for topic, count in p.required()):
            return False
        if not self.lockstep:
            return True
        command = FORCE_DEMAND if p.plant == Plant.IDEAL else DAMPER_CURRENT
        if self.count_publishers(name(command.name)) < 1:
            return False
        links = (FORCE_DEMAND, DAMPER_CURRENT) if p.wait_for_chain else ()
        return all(
            self.count_publishers(name(t.name)) >= 1 and self.count_subscribers(name(t.name)) >= 1 for t in links
        )

    def _wait_for_graph(self) -> None:
        deadline = time.monotonic() + self.params.sim.startup_timeout_s
        while time.monotonic() < deadline and not self._stop.is_set():
            if self._graph_ready():
                time.sleep(1.5)  # let the other nodes' endpoints finish matching each other
                return
            time.sleep(0.05)
        self.get_logger().warning("starting before the whole graph was discovered")

    def _run(self) -> None:
        from baja_sim.vehicle import simulate

        t_start = time.monotonic()
        try:
            self._wait_for_graph()
            if self._stop.is_set():
                return
            t0 = time.monotonic()
            self.get_logger().info(
                f"running {self.scenario.name} for {self.scenario.duration_s} s, {self.params.sim.mode}, "
                f"plant {self.params.sim.plant}"
            )
            vehicle = self.params.narrow(VehicleParams)
            simulate(self.scenario, vehicle, controller=_RosHook(self), plant=self.params.sim.plant)
            while self._awaiting:  # the last samples' commands act after the end: still wait for them,
                self._await_command(self._awaiting.popleft()[1])  # so every sample has its command in the bag
            wall = time.monotonic() - t0
            self.get_logger().info(
                f"scenario done: {self.samples} samples, {wall:.2f} s wall "
                f"({self.scenario.duration_s / max(wall, 1e-9):.1f}x real time), {self.timeouts} lockstep timeouts, "
                f"{self.overruns} real-time overruns, "
                f"{self.rejected_commands} rejected commands"
            )
        except _Stopped:
            pass
        except Exception as exc:  # report, never die silently
            self.get_logger().error(f"simulation failed: {type(exc).__name__}: {exc}")
        finally:
            try:
                self._write_report(time.monotonic() - t_start)
            except OSError as exc:
                self.get_logger().error(f"cannot write the run report: {exc}")
            self.done.set()
            if self.params.sim.exit_when_done and not self._stop.is_set():
                self.context.try_shutdown()

    def _write_report(self, wall_s: float) -> None:
        """The run's counters as YAML (``sim.report_file``), written atomically."""
        path = self.params.sim.report_file
        if not path:
            return
        import yaml

        report = {
            "samples": self.samples,
            "mode": self.params.sim.mode,
            "wall_s": round(wall_s, 3),
            "duration_s": self.scenario.duration_s,
            "lockstep_timeouts": self.timeouts,
            "realtime_overruns": self.overruns,
            "plant_timeouts": self.plant_timeouts,
            "rejected_commands": self.rejected_commands,
        }
        write_text_atomic(path, yaml.safe_dump(report, sort_keys=False), force=True, option="sim.report_file")

    def close(self) -> None:
        self._stop.set()
        with self._cond:
            self._cond.notify_all()
        self._thread.join(timeout=5.0)


class _Stopped(Exception):
    """Raised inside the hook to unwind the core when the node shuts down."""


def main(args: list[str] | None = None) -> int:
    # Two threads hand work to each other every control period (simulation -> executor ->
    # simulation); CPython's default 5 ms GIL switch interval would add up to 5 ms to each
    # hand-over, so it is shortened here.
    sys.setswitchinterval(2.0e-4)
    return run_node(VehicleSimulator, args)


if __name__ == "__main__":
    raise SystemExit(main())
