"""The HIL rig process: the car's CAN nodes against a simulated logger and a simulated board.

python-can's ``virtual`` bus connects only the buses of one process (``damper_driver_sim``
hosts its board the same way), so one process holds both CAN sides:

- a simulated CAN logger (:class:`~baja_sim.hardware.daq_logger_sim.LoggerPlayer`, a
  thread) playing a recorded drive as ``config/can/daq_logger.dbc`` frames on the logger
  channel;
- the car's ``daq_bridge`` node on that channel, publishing ``sensors/daq``;
- the car's ``damper_driver`` node on the board channel, commanding
- the simulated current-driver board (:class:`~baja_sim.hardware.sim_board.SimBoard`, a
  thread, as in ``damper_driver_sim``).

The controllers (``control_stack``) run in their own process, as on the car, between
``sensors/daq`` and ``control/damper_current``. Both CAN nodes are the car's classes,
unchanged; the rig only taps the driver's bus (:class:`CommandTap`: each command frame put
on the bus, with the time and the stamp and fail-safe state of the command that caused it)
and takes the bridge's published samples. One clock (``time.monotonic`` of this process)
times the logger frames in and the command frames out.

When the playback has ended and ``--tail-s`` has passed (the damper controller's watchdog
meanwhile commands its fail-safe: the frames stopped), the rig writes its record (JSON,
atomically) and stops itself. :mod:`baja_sim.hardware.hil` starts it and reads the record::

    python -m baja_sim.hardware.hil_rig --bag BAG --out record.json [--stop-after-s S] \\
        --ros-args --params-file config/can.yaml --params-file hil_params.yaml
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
from pathlib import Path
from typing import Any

from rclpy.node import Node

from baja_control.atomic import write_text_atomic
from baja_control.errors import BajaError
from baja_control.nodes.damper_driver import DamperDriverNode
from baja_control.nodes.daq_bridge import DaqBridgeNode

#: Check period of the rig's own timer [s].
CHECK_PERIOD_S = 0.02


def cpu_seconds(pid: int) -> float | None:
    """User + system CPU time of process ``pid`` [s] (/proc/<pid>/stat), None if unreadable."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2 :].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


class CommandTap:
    """Wraps the damper driver's bus: notes every frame sent (time, the command's stamp and
    fail-safe state while a command is being handled, the driver's state, the bytes)."""

    def __init__(self, bus: Any, driver: Any) -> None:
        self.inner = bus
        self.driver = driver
        #: (stamp [ns], failsafe_state) of the command being handled; None: a heartbeat.
        self.tag: tuple[int, int] | None = None
        self.frames: list[tuple[float, int | None, int | None, int, str]] = []

    def send(self, msg: Any, timeout: float | None = None) -> None:
        self.inner.send(msg, timeout=timeout)
        stamp, state = self.tag if self.tag is not None else (None, None)
        self.frames.append((time.monotonic(), stamp, state, int(self.driver.state), bytes(msg.data).hex()))

    def recv(self, timeout: float | None = None) -> Any:
        return self.inner.recv(timeout=timeout)

    def shutdown(self) -> None:
        self.inner.shutdown()


class _HilDamperDriverNode(DamperDriverNode):
    """The car's damper driver on the in-process bus, its frames tapped."""

    bus_interface = "virtual"
    tap: CommandTap

    def _configure(self) -> None:
        super()._configure()
        if self.bus is None:  # the in-process bus always opens; anything else is a rig fault
            raise BajaError(f"hil: the damper driver's bus {self.bus_label} did not open")
        self.tap = CommandTap(self.bus, self.driver)
        self.bus = self.tap
        self.driver.set_bus(self.tap)

    def on_command(self, msg: Any) -> None:
        self.tap.tag = (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec, int(msg.failsafe_state))
        try:
            super().on_command(msg)
        finally:
            self.tap.tag = None


def start_damper_driver() -> _HilDamperDriverNode:
    """The car's damper_driver, brought up as on the car: configured (bus, DBC, core), then
    activated (commanding). BajaError if a transition fails (the node logged why)."""
    from rclpy.lifecycle import TransitionCallbackReturn

    node = _HilDamperDriverNode()
    for name, step in (("configure", node.trigger_configure), ("activate", node.trigger_activate)):
        if step() != TransitionCallbackReturn.SUCCESS:
            node.destroy_node()
            raise BajaError(f"hil: the damper driver failed to {name} (see its log line above)")
    return node


class _HilBridgeNode(DaqBridgeNode):
    bus_interface = "virtual"


def start_daq_bridge(sink: Any) -> DaqBridgeNode:
    """The car's daq_bridge on the in-process bus, each published sample handed to ``sink``."""
    return _HilBridgeNode(sample_sink=sink)


class HilRigNode(Node):
    """Waits for the controllers, plays the drive, then writes the record and stops the process."""

    def __init__(self, args: argparse.Namespace, bridge: DaqBridgeNode, driver: _HilDamperDriverNode) -> None:
        super().__init__("hil_rig")
        import can

        from baja_control.graph.topics import DAMPER_CURRENT, DAQ
        from baja_sim.bag.measured import load_measured
        from baja_sim.hardware.daq_logger_sim import LoggerPlayer, logger_values
        from baja_sim.hardware.sim_board import start_in_process_board

        self.args = args
        self.bridge, self.driver = bridge, driver
        self.daq_topic, self.current_topic = DAQ.name, DAMPER_CURRENT.name
        drive = load_measured(args.bag, args.namespace)
        dbc = bridge.decoder.dbc
        self.values = logger_values(drive, dbc)
        period = dbc.period_s
        stop = None if args.stop_after_s is None else round(args.stop_after_s / period)
        self._logger_bus = can.Bus(interface="virtual", channel=bridge.params.bus.channel, receive_own_messages=False)
        self.player = LoggerPlayer(dbc, self._logger_bus, self.values, stop_after_cycles=stop)
        self._board_bus, self.board, self.board_thread = start_in_process_board(
            driver.driver.dbc, driver.driver.rating, driver.params.bus.channel, driver.params.command_timeout_s
        )
        self.published: list[dict[str, Any]] = []
        self.phase = "waiting"
        self._t_start = time.monotonic()
        self._t_ready: float | None = None
        self._cpu: dict[str, Any] = {}
        self.create_timer(CHECK_PERIOD_S, self._check)
        self.get_logger().info(
            f"rig: {len(self.values)} samples of {args.bag}; logger on virtual/"
            f"{bridge.params.bus.channel}, board on virtual/{driver.params.bus.channel}"
        )

    def on_sample(self, msg: Any, sample: Any) -> None:
        """The bridge published ``msg`` (from its reader thread)."""
        self.published.append(
            {
                "t": time.monotonic(),
                "ticks": int(sample.logger_ticks),
                "counter": int(sample.counter),
                "stamp_ns": int(sample.stamp_ns),
                "channel_status": int(msg.channel_status),
                "values": {k: (v.tolist() if hasattr(v, "tolist") else float(v)) for k, v in sample.values.items()},
            }
        )

    def _cpu_now(self) -> dict[str, float | None]:
        out: dict[str, float | None] = {"rig_s": cpu_seconds(os.getpid()), "wall_s": time.monotonic()}
        if self.args.watch_pid:
            out["control_stack_s"] = cpu_seconds(self.args.watch_pid)
        return out

    def _check(self) -> None:
        now = time.monotonic()
        if self.phase == "waiting":
            ready = self.bridge.subscriber_count() > 0 and self.driver.count_publishers(self.current_topic) > 0
            if ready and self._t_ready is None:
                self._t_ready = now
            if self._t_ready is not None and now - self._t_ready >= self.args.settle_s:
                self._cpu["start"] = self._cpu_now()
                self.player.start()
                self.phase = "playing"
                self.get_logger().info("rig: controllers matched, playing")
            elif now - self._t_start > self.args.start_timeout_s:
                self.get_logger().error(
                    f"rig: no controllers on {self.daq_topic} / {self.current_topic} within "
                    f"{self.args.start_timeout_s} s"
                )
                self.phase = "failed"
                self._finish()
        elif self.phase == "playing" and self.player.done.is_set():
            self._cpu["end"] = self._cpu_now()
            self._t_played = now
            self.phase = "tail"
        elif self.phase == "tail" and now - self._t_played >= self.args.tail_s:
            self._finish()

    def _finish(self) -> None:
        self.phase = "done" if self.phase != "failed" else "failed"
        self.write_record()
        os.kill(os.getpid(), signal.SIGINT)  # the clean stop run_nodes gives every node

    def _counts(self, timeout_s: float = 2.0) -> tuple[dict[str, int], dict[str, Any]]:
        """The board's and the driver's counters at one moment when the board has taken every
        frame the driver had sent, and the bridge has published a sample of every cycle played
        (or ``timeout_s`` [s] has passed: then the last counts seen, which tell what was lost).
        The board's thread and the bridge's reader take their frames from the bus on their own,
        so a frame in flight (a loaded machine may delay those threads) is in no count yet."""
        deadline = time.monotonic() + timeout_s
        while True:
            with self.board_thread.lock:
                board = dict(self.board.stats)
            driver = dict(vars(self.driver.driver.counters))  # read after the board's: never fewer sent
            taken = sum(n for key, n in board.items() if key != "sent")
            published = len(self.published) >= len(self.player.played.last_s)
            if (taken >= driver["frames_sent"] and published) or time.monotonic() > deadline:
                return board, driver
            time.sleep(0.002)

    def write_record(self) -> None:
        board, driver = self._counts()
        rec = {
            "bag": str(self.args.bag),
            "ok": self.phase == "done",
            "period_s": self.bridge.decoder.dbc.period_s,
            "samples_in_drive": len(self.values),
            "saturated_values": self.values.saturated,
            "cycles_played": len(self.player.played.last_s),
            "stop_after_s": self.args.stop_after_s,
            "played": {
                "ticks": self.values.ticks[: len(self.player.played.last_s)].tolist(),
                "first_s": self.player.played.first_s,
                "last_s": self.player.played.last_s,
                "errors": self.player.played.errors,
            },
            "published": self.published,
            "frames": self.driver.tap.frames,
            "bridge": dict(vars(self.bridge.decoder.counters)),
            "driver": driver,
            "driver_transitions": [
                (t.time_s, t.old.name, t.new.name, t.reason) for t in self.driver.driver.transitions
            ],
            "board": board,
            "board_error": repr(self.board_thread.error) if self.board_thread.error else None,
            "cpu": self._cpu,
            # the stamps are on the ROS clock (system time), the rig's times monotonic: their difference
            "clock_offset_ns": time.time_ns() - time.monotonic_ns(),
        }
        write_text_atomic(Path(self.args.out), json.dumps(rec))

    def close(self) -> None:
        self.player.close()
        time.sleep(0.02)  # the board takes the driver's last frames
        self.board_thread.close()
        self._board_bus.shutdown()
        self._logger_bus.shutdown()


def parse(argv: list[str]) -> tuple[argparse.Namespace, list[str]]:
    """The rig's own options (before ``--ros-args``) and the ROS arguments."""
    split = argv.index("--ros-args") if "--ros-args" in argv else len(argv)
    p = argparse.ArgumentParser(prog="hil_rig", description=__doc__.splitlines()[0])
    p.add_argument("--bag", required=True)
    p.add_argument("--out", required=True, help="record file (JSON), written at the end")
    p.add_argument("--namespace", default="")
    p.add_argument("--stop-after-s", type=float, default=None, help="stop the logger frames after this much drive")
    p.add_argument("--tail-s", type=float, default=0.5, help="keep running this long after the last frame [s]")
    p.add_argument("--settle-s", type=float, default=0.5, help="wait this long after the controllers matched [s]")
    p.add_argument("--start-timeout-s", type=float, default=120.0)
    p.add_argument("--watch-pid", type=int, default=0, help="the control_stack process (its CPU time is noted)")
    return p.parse_args(argv[1:split]), [argv[0], *argv[split:]]


def main(argv: list[str] | None = None) -> int:
    from baja_control.nodes.params_bridge import run_nodes

    args, ros_args = parse(list(sys.argv if argv is None else argv))
    built: dict[str, Any] = {}

    def on_sample(msg: Any, sample: Any) -> None:
        rig = built.get("rig")
        if rig is not None:
            rig.on_sample(msg, sample)

    def make(name: str, factory: Any) -> Any:
        def build() -> Node:
            built[name] = factory()
            return built[name]

        return build

    # the bridge and the driver first (as on the car), then the rig, which needs both
    return run_nodes(
        [
            make("bridge", lambda: start_daq_bridge(on_sample)),
            make("driver", start_damper_driver),
            make("rig", lambda: HilRigNode(args, built["bridge"], built["driver"])),
        ],
        ros_args,
    )


if __name__ == "__main__":
    raise SystemExit(main())
