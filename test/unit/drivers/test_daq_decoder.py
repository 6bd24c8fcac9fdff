"""The CAN logger's codec and the bridge's decoder core (no ROS): round trip against the DBC,
every bad-frame kind counted, the stamp mapping, range checks, a DBC that does not match."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from baja_control.drivers.checksum import frame_crc
from baja_control.drivers.daq_decoder import DaqDecoder, StampMapper
from baja_control.drivers.daq_frames import FIELD_SIGNALS, DaqDbc
from baja_control.drivers.daq_params import DaqBridgeParams
from baja_control.errors import FileFormatError, ModelInputError
from baja_control.params.paths import resolve_config

DBC_PATH = Path(resolve_config("can/daq_logger.dbc"))
G = 9.80665
PERIOD_NS = 10_000_000
T0_RX = 50_000_000_000  # receiver's time of the first frame [ns]
FRAME_GAP_NS = 130_000  # one 8-byte frame at 1 Mbit/s


@pytest.fixture(scope="module")
def dbc() -> DaqDbc:
    return DaqDbc(DBC_PATH)


def at_rest(**over: object) -> dict[str, object]:
    v: dict[str, object] = {
        "damper_pot_m": [0.0, 0.0, 0.0, 0.0],
        "rack_pot_m": 0.0,
        "body_accel_mps2": [0.0, 0.0, G] * 3,
        "wheel_accel_mps2": [G] * 4,
        "gyro_radps": [0.0] * 3,
        "imu_euler_rad": [0.0] * 3,
        "imu_rate_radps": [0.0] * 3,
        "imu_accel_mps2": [0.0, 0.0, G],
        "vbox_speed_mps": 4.2,
        "cvt_secondary_speed_radps": 115.0,
    }
    v.update(over)
    return v


def random_values(rng: np.random.Generator, dbc: DaqDbc) -> dict[str, list[float]]:
    return {f: [float(rng.uniform(s.minimum, s.maximum)) for s in specs] for f, specs in dbc.signals.items()}


def feed(dec: DaqDecoder, frames: list[tuple[int, bytes]], k: int, rx0: int = T0_RX) -> list:
    """Frames of cycle k received at rx0 + k periods, one frame time apart; the samples."""
    out = []
    for i, (fid, data) in enumerate(frames):
        s = dec.receive(fid, data, rx0 + k * PERIOD_NS + i * FRAME_GAP_NS)
        if s is not None:
            out.append(s)
    return out


def ticks(k: int, start_us: int = 7_000_000) -> int:
    return start_us + k * 10_000


def reseal(fid: int, data: bytes) -> bytes:
    b = bytearray(data)
    b[0] = frame_crc(b, fid)
    return bytes(b)


# --- round trip -------------------------------------------------------------------------


def test_a_cycle_round_trips_within_half_a_dbc_step(dbc: DaqDbc) -> None:
    rng = np.random.default_rng(3)
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    for k in range(20):
        values = random_values(rng, dbc)
        (sample,) = feed(dec, dbc.encode_cycle(values, ticks(k), k), k)
        for fld, specs in dbc.signals.items():
            got = np.ravel(sample.values[fld])
            for spec, want, x in zip(specs, values[fld], got):
                assert abs(x - want) <= 0.5 * spec.scale + 1e-12, (spec.name, want, x)
    assert dec.counters.samples == 20 and dec.counters.bad() == 0


def test_the_frames_follow_the_dbc_layout(dbc: DaqDbc) -> None:
    """Independent of the codec: the stroke FL raw value sits little-endian in bytes 2-3,
    the counter in bits 8-11, the CRC over bytes 1..7 + the id's low byte in byte 0."""
    frames = dict(dbc.encode_cycle(at_rest(damper_pot_m=[0.01234, 0.0, 0.0, -0.002]), 123, 9))
    data = frames[769]  # DaqStrokeA
    assert int.from_bytes(data[2:4], "little", signed=True) == 1234  # 0.01234 m / 1e-5 m
    assert data[1] & 0x0F == 9
    assert data[0] == frame_crc(data, 769)
    rr = frames[770]
    assert int.from_bytes(rr[2:4], "little", signed=True) == -200
    assert int.from_bytes(frames[768][2:6], "little") == 123  # the timestamp [us]


def test_not_measured_speeds_are_sent_as_the_dbc_code_and_read_as_nan(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    frames = dbc.encode_cycle(at_rest(vbox_speed_mps=math.nan, cvt_secondary_speed_radps=math.nan), ticks(0), 0)
    assert int.from_bytes(dict(frames)[780][2:4], "little") == 0xFFFF
    (s,) = feed(dec, frames, 0)
    assert math.isnan(s.values["vbox_speed_mps"]) and math.isnan(s.values["cvt_secondary_speed_radps"])
    assert s.channel_status == 0 and dec.counters.bad() == 0


def test_encoding_refuses_nan_or_out_of_range_control_values(dbc: DaqDbc) -> None:
    with pytest.raises(ModelInputError, match="DBF_Accel_Z"):
        dbc.encode_cycle(at_rest(body_accel_mps2=[0.0, 0.0, 400.0] + [0.0, 0.0, G] * 2), 0, 0)
    with pytest.raises(ModelInputError, match="DSA_Stroke_FL"):
        dbc.encode_cycle(at_rest(damper_pot_m=[math.nan, 0.0, 0.0, 0.0]), 0, 0)


# --- bad frames, each kind counted -------------------------------------------------------


def test_bad_frames_are_counted_by_kind_and_the_good_cycle_still_comes_through(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    frames = dbc.encode_cycle(at_rest(), ticks(0), 0)
    rx = T0_RX
    fid, data = frames[3]
    assert dec.receive(fid, data[:7], rx) is None  # 7 bytes
    assert dec.receive(fid, data, rx, is_remote=True) is None
    assert dec.receive(0x123, data, rx) is None  # not a logger id
    assert dec.receive(fid, data, rx, is_extended=True) is None
    assert dec.receive(0x20000040, b"", rx, is_error=True) is None
    assert dec.receive(fid, bytes([data[0] ^ 0x55]) + data[1:], rx) is None
    c = dec.counters
    assert (c.malformed_frames, c.unknown_frames, c.error_frames, c.bad_checksum_frames) == (2, 2, 1, 1)
    assert len(feed(dec, frames, 0)) == 1
    assert [p.kind for p in dec.problems] == ["malformed", "malformed", "unknown", "unknown", "error_frame", "checksum"]
    assert all("\n" not in p.text for p in dec.problems)


def test_a_repeated_counter_is_dropped_and_counted(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    frames = dbc.encode_cycle(at_rest(), ticks(0), 5)
    assert len(feed(dec, frames, 0)) == 1
    assert feed(dec, frames, 1) == []  # the same 13 frames again: a frozen sender
    assert dec.counters.repeated_counter_frames == 13 and dec.counters.samples == 1


def test_a_cycle_missing_a_frame_is_incomplete_and_not_published(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    first = dbc.encode_cycle(at_rest(), ticks(0), 0)
    assert feed(dec, [f for f in first if f[0] != 775], 0) == []  # no DaqWheelAccelB
    out = feed(dec, dbc.encode_cycle(at_rest(), ticks(1), 1), 1)
    assert len(out) == 1 and out[0].counter == 1
    assert dec.counters.incomplete_cycles == 1
    text = next(p.text for p in dec.problems if p.kind == "incomplete")
    assert "DaqWheelAccelB" in text and "\n" not in text


def test_an_open_cycle_times_out_on_tick(dbc: DaqDbc) -> None:
    p = DaqBridgeParams()
    dec = DaqDecoder(p, dbc)
    frames = dbc.encode_cycle(at_rest(), ticks(0), 0)
    feed(dec, frames[:5], 0)
    deadline = dec.next_deadline_ns()
    assert deadline == T0_RX + int(p.cycle_timeout_s * 1e9)
    dec.tick(deadline - 1)
    assert dec.counters.incomplete_cycles == 0
    dec.tick(deadline + 1)
    assert dec.counters.incomplete_cycles == 1
    assert dec.receive(*frames[5], deadline + 2) is None  # the rest of the old cycle cannot complete it


def test_lost_cycles_and_a_wrong_timestamp_step_are_counted(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    feed(dec, dbc.encode_cycle(at_rest(), ticks(0), 0), 0)
    feed(dec, dbc.encode_cycle(at_rest(), ticks(3), 3), 3)  # cycles 1 and 2 never sent
    assert (dec.counters.lost_cycles, dec.counters.timing_errors) == (2, 0)
    feed(dec, dbc.encode_cycle(at_rest(), ticks(4) + 5_000, 4), 4)  # 15 ms after the last: +5 ms off
    assert dec.counters.timing_errors == 1 and dec.counters.lost_cycles == 2
    # 20 cycles lost: the counter wraps (4 -> 8 says 4), the timestamp says 20
    feed(dec, dbc.encode_cycle(at_rest(), ticks(25) + 5_000, 25 % 16), 25)
    assert dec.counters.lost_cycles == 2 + 20 and dec.counters.timing_errors == 1


def test_a_control_channel_out_of_range_is_not_published_a_speed_becomes_nan(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    frames = dbc.encode_cycle(at_rest(), ticks(0), 0)
    bad = [
        (f, reseal(f, d[:2] + (32767).to_bytes(2, "little", signed=True) + d[4:]) if f == 771 else d) for f, d in frames
    ]  # DBF_Accel_X raw 32767 = 327.67 m/s^2, beyond the DBC's 300
    assert feed(dec, bad, 0) == []
    assert dec.counters.out_of_range_samples == 1
    text = next(p.text for p in dec.problems if p.kind == "out_of_range")
    assert "DBF_Accel_X = 327.67 outside [-300, 300]" in text
    frames = dbc.encode_cycle(at_rest(), ticks(1), 1)
    fast = [(f, reseal(f, d[:2] + (65534).to_bytes(2, "little") + d[4:]) if f == 780 else d) for f, d in frames]
    (s,) = feed(dec, fast, 1)  # VBox 65.534 m/s is the DBC's maximum: still valid
    assert s.values["vbox_speed_mps"] == pytest.approx(65.534)
    frames = dbc.encode_cycle(at_rest(), ticks(2), 2)
    neg = [
        (f, reseal(f, d[:4] + (-32767).to_bytes(2, "little", signed=True) + d[6:]) if f == 780 else d)
        for f, d in frames
    ]  # CVT -655.34 is in range; below it only the NOT_MEASURED code
    (s,) = feed(dec, neg, 2)
    assert s.values["cvt_secondary_speed_radps"] == pytest.approx(-655.34)
    assert dec.counters.out_of_range_samples == 1


def test_channels_the_logger_flags_invalid(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    assert feed(dec, dbc.encode_cycle(at_rest(), ticks(0), 0, channel_status=32), 0) == []  # IMU invalid
    assert dec.counters.invalid_channel_samples == 1
    (s,) = feed(dec, dbc.encode_cycle(at_rest(), ticks(1), 1, channel_status=64), 1)  # VBox invalid
    assert math.isnan(s.values["vbox_speed_mps"]) and s.channel_status == 64
    assert s.values["cvt_secondary_speed_radps"] == pytest.approx(115.0)


def test_stale_is_reported_once_per_episode(dbc: DaqDbc) -> None:
    p = DaqBridgeParams()
    dec = DaqDecoder(p, dbc)
    (s,) = feed(dec, dbc.encode_cycle(at_rest(), ticks(0), 0), 0)
    dec.tick(s.last_rx_ns + int(p.stale_timeout_s * 1e9) - 1)
    assert not dec.stale
    for dt in (1, 2, 3):
        dec.tick(s.last_rx_ns + int(p.stale_timeout_s * 1e9) + dt)
    assert dec.stale and dec.counters.stale_events == 1
    feed(dec, dbc.encode_cycle(at_rest(), ticks(9), 9), 9)
    assert not dec.stale


# --- the stamp --------------------------------------------------------------------------


def test_the_stamp_is_logger_time_plus_the_smallest_delay(dbc: DaqDbc) -> None:
    """Deliveries delayed by 0.3..2 ms of jitter: stamps are the logger's times + the smallest
    delay seen so far (allowed to grow at the drift rate), never later than the reception."""
    rng = np.random.default_rng(1)
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    start_us = 7_000_000
    delays = rng.uniform(0.3e6, 2.0e6, 200).astype(int)
    stamps = []
    for k, delay in enumerate(delays):
        rx = T0_RX + k * PERIOD_NS + int(delay)
        for i, (fid, data) in enumerate(dbc.encode_cycle(at_rest(), ticks(k, start_us), k)):
            s = dec.receive(fid, data, rx + i * FRAME_GAP_NS)
        assert s is not None
        logger_ns = (start_us + k * 10_000) * 1000
        offset = T0_RX - start_us * 1000 + int(delays[: k + 1].min())  # no drift: the running minimum
        drift_allowance = int(1e-3 * k * PERIOD_NS)
        assert offset <= s.stamp_ns - logger_ns <= offset + drift_allowance  # may grow at the drift rate
        assert s.stamp_ns <= rx
        stamps.append(s.stamp_ns)
    assert dec.counters.timing_errors == 0 and dec.counters.clock_resets == 0


def test_the_mapper_follows_a_slow_logger_clock_and_resets_when_it_runs_backwards() -> None:
    m = StampMapper(max_clock_drift=1e-3, max_stamp_lag_s=0.05, resync_cycles=10)
    # logger clock 500 ppm slow: rx - t_logger grows 5 us per 10 ms cycle
    for k in range(1000):
        logger = k * PERIOD_NS
        rx = 1_000_000_000 + int(k * PERIOD_NS * 1.0005)
        stamp = m.map(logger, rx)
        assert rx - stamp <= 10_000 + 1  # follows within one cycle's drift, never in the future
        assert stamp <= rx
    assert m.resets == 0
    stamp = m.map(5 * PERIOD_NS, 20_000_000_000)  # the logger restarted (its time went back)
    assert m.resets == 1 and stamp == 20_000_000_000


def test_the_mapper_measures_again_after_a_persistent_lag_only() -> None:
    m = StampMapper(max_clock_drift=0.0, max_stamp_lag_s=0.05, resync_cycles=10)
    m.map(0, 1_000_000)
    assert m.map(PERIOD_NS, PERIOD_NS + 1_000_000 + 80_000_000) == PERIOD_NS + 1_000_000  # one late frame
    assert m.map(2 * PERIOD_NS, 2 * PERIOD_NS + 1_000_000) == 2 * PERIOD_NS + 1_000_000
    for k in range(3, 12):  # the receiver's clock stepped 1 s forward: 9 cycles late
        m.map(k * PERIOD_NS, k * PERIOD_NS + 1_001_000_000)
    assert m.resets == 0
    assert m.map(12 * PERIOD_NS, 12 * PERIOD_NS + 1_001_000_000) == 12 * PERIOD_NS + 1_001_000_000  # the 10th
    assert m.resets == 1


def test_the_32_bit_timestamp_is_unwrapped(dbc: DaqDbc) -> None:
    dec = DaqDecoder(DaqBridgeParams(), dbc)
    modulo = dbc.timestamp_modulo
    start = modulo - 20_000  # 20 ms before the wrap
    times = []
    for k in range(5):
        (s,) = feed(dec, dbc.encode_cycle(at_rest(), start + k * 10_000, k), k)
        times.append(s.logger_time_ns)
    assert np.all(np.diff(times) == PERIOD_NS)
    assert times[-1] == (start + 40_000) * 1000  # past the wrap, not back at 0
    assert dec.counters.clock_resets == 0 and dec.counters.timing_errors == 0


# --- a DBC that does not match -------------------------------------------------------------


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    text = DBC_PATH.read_text()
    assert old in text
    out = tmp_path / "logger.dbc"
    out.write_text(text.replace(old, new))
    return out


def test_a_dbc_without_a_message_names_the_file_and_the_message(tmp_path: Path) -> None:
    start = DBC_PATH.read_text().index("BO_ 777 DaqImuEuler")
    end = DBC_PATH.read_text().index("BO_ 778")
    block = DBC_PATH.read_text()[start:end]
    path = _edited(tmp_path, block, "")
    text = DBC_PATH.read_text().replace(block, "")
    path.write_text("\n".join(ln for ln in text.splitlines() if " 777 " not in ln) + "\n")
    with pytest.raises(FileFormatError) as exc:
        DaqDbc(path)
    msg = str(exc.value)
    assert str(path) in msg and "'DaqImuEuler' missing" in msg and "\n" not in msg


def test_a_dbc_without_a_signal_names_the_message_and_the_signal(tmp_path: Path) -> None:
    path = _edited(tmp_path, "DG_Rate_Yaw", "DG_Rate_Z")
    with pytest.raises(FileFormatError) as exc:
        DaqDbc(path)
    msg = str(exc.value)
    assert str(path) in msg and "'DaqGyro' lacks signals ['DG_Rate_Yaw']" in msg and "\n" not in msg


def test_a_dbc_with_the_counter_elsewhere_or_unreadable_is_refused(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="DSB_Counter' at bit 12"):
        DaqDbc(_edited(tmp_path, "DSB_Counter : 8|4", "DSB_Counter : 12|4"))
    bad = tmp_path / "garbage.dbc"
    bad.write_text("BO_ this is not a dbc\n")
    with pytest.raises(FileFormatError, match=re.escape("garbage.dbc: not a readable DBC file")):
        DaqDbc(bad)


def test_every_field_signal_is_in_the_dbc(dbc: DaqDbc) -> None:
    assert sum(len(v) for v in FIELD_SIGNALS.values()) == sum(len(v) for v in dbc.signals.values()) == 32
    assert dbc.period_s == pytest.approx(0.01) and len(dbc.message_names) == 13
