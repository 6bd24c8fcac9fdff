"""The HIL rehearsal's pure parts (no ROS): the simulated logger's values and playback into the
bridge's decoder over an in-process virtual bus, and the evaluation of a rig record."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from baja_control.drivers.damper_frames import DamperDbc
from baja_control.drivers.daq_decoder import DaqDecoder
from baja_control.drivers.daq_frames import DaqDbc
from baja_control.drivers.daq_params import DaqBridgeParams
from baja_control.params.paths import resolve_config
from baja_sim.hardware import hil
from baja_sim.hardware.daq_logger_sim import DEFAULT_START_TICKS, LoggerPlayer, logger_values

G = 9.80665


@pytest.fixture(scope="module")
def dbc() -> DaqDbc:
    return DaqDbc(resolve_config("can/daq_logger.dbc"))


@dataclass
class Drive:
    """What logger_values reads of a MeasuredDrive."""

    time_s: np.ndarray
    frames: dict[str, np.ndarray]
    extras: dict[str, np.ndarray] = field(default_factory=dict)


def drive(n: int = 5) -> Drive:
    t = 100.0 + 0.01 * np.arange(n)
    body = np.tile([0.0, 0.0, G], (n, 3, 1))
    body[2, 0, 2] = 450.0  # beyond the accelerometer's 300 m/s^2 full scale
    euler = np.zeros((n, 3))
    euler[:, 2] = 3.5  # an unwrapped yaw beyond pi
    frames = {
        "body_accel_mps2": body,
        "wheel_accel_mps2": np.full((n, 4), G),
        "damper_pot_m": np.linspace(0.0, 0.01, 4 * n).reshape(n, 4),
        "rack_pot_m": np.full(n, -0.002),
        "gyro_radps": np.zeros((n, 3)),
        "imu_euler_rad": euler,
        "imu_rate_radps": np.zeros((n, 3)),
        "imu_accel_mps2": np.tile([0.0, 0.0, G], (n, 1)),
    }
    return Drive(t, frames, {"cvt_secondary_speed": np.full(n, 120.0)})


def test_logger_values_saturate_wrap_and_mark_what_is_not_measured(dbc: DaqDbc) -> None:
    v = logger_values(drive(), dbc)
    assert v.saturated == 1 and v.fields["body_accel_mps2"][2, 2] == 300.0
    assert v.fields["imu_euler_rad"][0, 2] == pytest.approx(3.5 - 2 * math.pi)
    assert np.all(np.isnan(v.fields["vbox_speed_mps"])) and np.all(v.fields["cvt_secondary_speed_radps"] == 120.0)
    assert v.ticks.tolist() == [DEFAULT_START_TICKS + 10_000 * k for k in range(5)]  # the drive's 10 ms, in us


def test_the_player_sends_every_cycle_and_the_decoder_gets_the_values_back(dbc: DaqDbc) -> None:
    import uuid

    import can

    channel = f"test-{uuid.uuid4().hex}"
    tx = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    rx = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    try:
        values = logger_values(drive(8), dbc)
        player = LoggerPlayer(dbc, tx, values, stop_after_cycles=6).start()
        assert player.done.wait(5.0)
        dec = DaqDecoder(DaqBridgeParams(), dbc)
        samples = []
        while (msg := rx.recv(timeout=0.0)) is not None:
            s = dec.receive(msg.arbitration_id, msg.data, int(msg.timestamp * 1e9))
            if s is not None:
                samples.append(s)
        assert len(samples) == 6 == len(player.played.last_s)  # stopped after 6 of 8
        assert dec.counters.bad() == 0
        for k, s in enumerate(samples):
            assert s.logger_ticks == values.ticks[k]
            assert np.allclose(np.ravel(s.values["damper_pot_m"]), values.fields["damper_pot_m"][k], atol=0.5e-5)
        assert np.all(np.diff(player.played.first_s) >= 0.0)
        assert all(a <= b for a, b in zip(player.played.first_s, player.played.last_s))
        assert time.monotonic() >= player.played.last_s[-1]
    finally:
        tx.shutdown()
        rx.shutdown()


def _record(frames: list[list[Any]], stamps: list[int], last_s: list[float]) -> dict[str, Any]:
    return {
        "published": [{"stamp_ns": s, "ticks": 1000 + k, "values": {}} for k, s in enumerate(stamps)],
        "played": {"ticks": [1000 + k for k in range(len(last_s))], "last_s": last_s, "first_s": last_s},
        "frames": frames,
        "cycles_played": len(last_s),
        "period_s": 0.01,
        "samples_in_drive": len(last_s),
        "bridge": {},
        "driver": {},
        "board": {},
        "saturated_values": 0,
        "clock_offset_ns": 0,
        "cpu": {
            "start": {"rig_s": 1.0, "control_stack_s": 2.0, "wall_s": 0.0},
            "end": {"rig_s": 1.03, "control_stack_s": 2.01, "wall_s": 0.03},
        },
    }


def test_evaluate_aligns_frames_by_stamp_and_counts_failsafes_before_the_stop_only(monkeypatch) -> None:
    ddbc = DamperDbc(resolve_config("can/damper_driver.dbc"))
    stamps = [10_000_000_000, 10_010_000_000, 10_020_000_000]
    expected = {
        stamps[0]: np.array([0.1, 0.2, 0.3, 0.4]),
        stamps[1]: np.array([1.0, 0.0, 0.0, 2.0]),
        stamps[2]: np.array([0.5, 0.5, 0.5, 0.5]),
    }
    monkeypatch.setattr(hil, "offline_currents", lambda published, files: expected)

    def frame(
        t: float, stamp: int | None, state: int | None, current: list[float], counter: int, driver_state: int = 0
    ) -> list[Any]:
        return [t, stamp, state, driver_state, ddbc.encode_command(current, 1, counter).hex()]

    last_s = [1.000, 1.010, 1.020]
    frames = [
        frame(1.002, stamps[1], 0, [1.0, 0.0, 0.0, 2.0], 0),  # out of order: still stamp 1's answer
        frame(1.003, stamps[0], 0, [0.1, 0.2, 0.302, 0.4], 1),  # 2 mA off
        frame(1.004, None, None, [0.1, 0.2, 0.3, 0.4], 2),  # a heartbeat: no stamp, not compared
        frame(1.013, stamps[1], 0, [9.9e-3, 0.0, 0.0, 0.0], 3),  # a second frame for stamp 1: the first counts
        frame(1.015, 5, 1, [0.0] * 4, 4),  # the controller's fail-safe during the drive
        frame(1.016, stamps[2], 0, [0.5] * 4, 5, driver_state=5),  # the driver's own fail-safe
        frame(1.070, 6, 1, [0.0] * 4, 6),  # the watchdog after the stop: expected
    ]
    r = hil.evaluate(_record(frames, stamps, last_s), {}, ddbc)
    assert r["samples"] == 2 and r["samples_unanswered"] == 1
    assert r["max_current_diff_a"] == pytest.approx(0.002, abs=1e-9)
    assert r["failsafe_commands"] == 2 and r["failsafe_commands_by_source"] == {
        "damper_controller": 1,
        "damper_driver": 1,
    }
    assert r["failsafe_frames_after_stop"] == 1 and r["failsafe_after_stop_ms"] == pytest.approx(50.0)
    assert r["failsafe_after_last_stamp_ms"] == pytest.approx((1.070 - 10.02) * 1e3)
    # latencies: stamp 0 answered 3 ms after its last frame, stamp 1 -8 ms (answered before its own
    # last frame: impossible on a real bus; here it shows the pairing is by stamp, not by order)
    assert r["latency_p50_ms"] == pytest.approx(np.percentile([3.0, -8.0], 50))
    assert r["cpu_ms_per_period"]["rig"] == pytest.approx(10.0) and r["cpu_percent_of_a_core"][
        "control_stack"
    ] == pytest.approx(100.0 / 3)
    assert r["current_tolerance_a"] == pytest.approx(0.0005, abs=1e-8)
