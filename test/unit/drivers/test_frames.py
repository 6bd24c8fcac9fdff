"""The board's frames against the DBC: round trips, checksum, counter, refusals, a DBC that
does not match. cantools decodes independently of the project's codec where it can, and
crccheck's CRC-8/SAE-J1850 checks the project's CRC."""

from __future__ import annotations

import math
import re

import cantools
import numpy as np
import pytest
from crccheck.crc import Crc8SaeJ1850

from baja_control.drivers.checksum import COUNTER_MODULO, counter_step, crc8_j1850, frame_crc, next_counter
from baja_control.drivers.damper_frames import CORNERS, MODE_CURRENT, MODE_SAFE, DamperDbc
from baja_control.errors import CanFrameError, ConfigError, FileFormatError, ModelInputError
from baja_control.params.paths import resolve_config

DBC_PATH = resolve_config("can/damper_driver.dbc")


def test_crc_is_crc8_sae_j1850_over_bytes_1_to_7_and_the_id_low_byte():
    assert crc8_j1850(b"123456789") == 0x4B  # the catalogued check value
    rng = np.random.default_rng(1)
    for _ in range(200):
        data = bytes(rng.integers(0, 256, 8, dtype=np.uint8))
        frame_id = int(rng.integers(0, 0x800))
        assert frame_crc(data, frame_id) == Crc8SaeJ1850.calc(data[1:] + bytes([frame_id & 0xFF]))


def test_counter_wraps_at_16_and_steps_count_lost_frames():
    c, seen = 15, []
    for _ in range(33):
        c = next_counter(c)
        seen.append(c)
    assert seen[:17] == list(range(16)) + [0]
    assert counter_step(14, 15) == 1 and counter_step(15, 0) == 1
    assert counter_step(7, 7) == 0
    assert counter_step(15, 2) == 3  # two frames lost across the wrap
    assert COUNTER_MODULO == 16


def test_the_status_period_is_the_dbcs_cycle_time(dbc: DamperDbc):
    assert dbc.status_period_s == pytest.approx(0.010)


def test_command_round_trip_against_cantools_and_the_checksum_byte(dbc: DamperDbc):
    raw_db = cantools.database.load_file(str(DBC_PATH))
    msg = raw_db.get_message_by_name("DamperCommand")
    rng = np.random.default_rng(2)
    for k in range(100):
        currents = rng.uniform(0.0, 2.0, 4)
        currents[k % 4] = [0.0, 2.0, 1.0, 0.0005][k % 4]  # the ends of the range as well
        data = dbc.encode_command(currents, MODE_CURRENT, k % 16)
        decoded = msg.decode(data, decode_choices=False)
        got = np.array([decoded[f"DC_Current_{c}"] for c in CORNERS])
        assert np.all(np.abs(got - currents) <= 0.0005 + 1e-12)  # 1 mA resolution, rounded
        assert decoded["DC_Counter"] == k % 16 and decoded["DC_Mode"] == MODE_CURRENT
        assert data[0] == Crc8SaeJ1850.calc(data[1:] + bytes([dbc.command_id & 0xFF]))
        back = dbc.decode_command(data)
        assert back.counter == k % 16 and back.mode == MODE_CURRENT
        assert np.allclose(back.current_a, got)


def test_status_round_trips(dbc: DamperDbc):
    data = dbc.encode_current_status(
        9, MODE_SAFE, [0.1234, 2.0, 0.0, 1.9996], undervoltage=True, command_timeout=True, command_counter_error=True
    )
    s = dbc.decode_current_status(data)
    assert s.counter == 9 and s.output_mode == MODE_SAFE
    assert (s.undervoltage, s.command_timeout, s.command_checksum_error, s.command_counter_error) == (
        True,
        True,
        False,
        True,
    )
    assert np.allclose(s.current_a, [0.123, 2.0, 0.0, 2.0], atol=1e-9)
    data = dbc.encode_coil_status(
        3,
        11.87,
        [5.0, 6.02, math.inf, 0.0],
        open_coil=[False, False, True, False],
        short_circuit=[False, False, False, True],
        over_temperature=[False, True, False, False],
    )
    c = dbc.decode_coil_status(data)
    assert c.counter == 3 and c.supply_voltage_v == pytest.approx(11.9, abs=1e-9)
    assert c.resistance_valid == (True, True, False, True)  # an open coil: not measurable
    assert np.allclose(c.resistance_ohm, [5.0, 6.0, 0.0, 0.0], atol=1e-9)
    assert c.open_coil == (False, False, True, False) and c.short_circuit == (False, False, False, True)
    assert c.over_temperature == (False, True, False, False)
    raw = cantools.database.load_file(str(DBC_PATH)).get_message_by_name("DamperStatusCoil").decode(data)
    assert raw["DS2_Resistance_RL"] == pytest.approx(12.75) and raw["DS2_OpenCoil_RL"] == 1


@pytest.mark.parametrize("byte", range(1, 8))
def test_every_single_bit_error_is_a_checksum_error(dbc: DamperDbc, byte: int):
    good = dbc.encode_current_status(1, MODE_CURRENT, [0.5, 0.5, 0.5, 0.5])
    for bit in range(8):
        bad = bytearray(good)
        bad[byte] ^= 1 << bit
        with pytest.raises(CanFrameError) as err:
            dbc.decode_current_status(bytes(bad))
        assert err.value.kind == "checksum"


def test_a_valid_frame_under_another_id_fails_the_check(dbc: DamperDbc):
    coil = dbc.encode_coil_status(1, 12.0, [5.0] * 4)
    with pytest.raises(CanFrameError, match="checksum") as err:
        dbc.decode_current_status(coil)  # the same bytes as if they had come with the current frame's id
    assert err.value.kind == "checksum"


def test_wrong_length_and_reserved_mode_and_out_of_range_current_are_refused(dbc: DamperDbc):
    with pytest.raises(CanFrameError) as err:
        dbc.decode_command(b"\x00\x01\x02")
    assert err.value.kind == "length"
    # a frame with a valid checksum but mode 7
    raw_db = cantools.database.load_file(str(DBC_PATH))
    payload = bytearray(
        raw_db.get_message_by_name("DamperCommand").encode(
            {"DC_Checksum": 0, "DC_Counter": 1, "DC_Mode": 7, **{f"DC_Current_{c}": 0.0 for c in CORNERS}}
        )
    )
    payload[0] = frame_crc(payload, dbc.command_id)
    with pytest.raises(CanFrameError, match="reserved mode 7") as err:
        dbc.decode_command(bytes(payload))
    assert err.value.kind == "range"
    # raw 4000 (4.0 A) fits the 12 bits but exceeds the DBC's 2 A range
    payload = bytearray(
        raw_db.get_message_by_name("DamperCommand").encode(
            {
                "DC_Checksum": 0,
                "DC_Counter": 1,
                "DC_Mode": 1,
                "DC_Current_FL": 4.0,
                "DC_Current_FR": 0.0,
                "DC_Current_RL": 0.0,
                "DC_Current_RR": 0.0,
            },
            strict=False,
        )
    )
    payload[0] = frame_crc(payload, dbc.command_id)
    with pytest.raises(CanFrameError, match="above 2") as err:
        dbc.decode_command(bytes(payload))
    assert err.value.kind == "range"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, -0.001, 2.001])
def test_encoding_refuses_a_non_finite_or_out_of_range_current(dbc: DamperDbc, bad: float):
    with pytest.raises(ModelInputError, match="DC_Current_RL"):
        dbc.encode_command([0.5, 0.5, bad, 0.5], MODE_CURRENT, 0)


def test_encoding_refuses_a_wrong_count_or_mode(dbc: DamperDbc):
    with pytest.raises(ModelInputError, match="3 values"):
        dbc.encode_command([0.5, 0.5, 0.5], MODE_CURRENT, 0)
    with pytest.raises(ModelInputError, match="mode"):
        dbc.encode_command([0.5] * 4, 5, 0)


def _edit(tmp_path, old: str, new: str):
    text = DBC_PATH.read_text()
    assert old in text
    path = tmp_path / "board.dbc"
    path.write_text(text.replace(old, new))
    return path


def test_a_dbc_that_does_not_match_is_refused_naming_file_and_what(tmp_path):
    with pytest.raises(FileFormatError, match=r"board.dbc: message 'DamperStatusCoil' missing"):
        DamperDbc(_edit(tmp_path, "BO_ 529 DamperStatusCoil", "BO_ 529 SomethingElse"))
    with pytest.raises(FileFormatError, match=r"lacks signals \['DS1_CmdTimeout'\]"):
        DamperDbc(_edit(tmp_path, "DS1_CmdTimeout", "DS1_Whatever"))
    with pytest.raises(FileFormatError, match="DC_Checksum' at bit 56"):
        DamperDbc(_moved_checksum(tmp_path))
    with pytest.raises(FileFormatError, match="GenMsgCycleTime"):
        DamperDbc(_edit(tmp_path, 'BA_ "GenMsgCycleTime" BO_ 529 10;', 'BA_ "GenMsgCycleTime" BO_ 529 20;'))
    garbage = tmp_path / "garbage.dbc"
    garbage.write_text("BO_ this is not a DBC\n SG_ \x00\n")
    with pytest.raises(FileFormatError, match=re.escape("garbage.dbc: not a readable DBC file")):
        DamperDbc(garbage)
    with pytest.raises(ConfigError, match=re.escape("absent.dbc': no such file")):
        DamperDbc(tmp_path / "absent.dbc")


def _moved_checksum(tmp_path):
    """The command's checksum moved to byte 7 and the current RR to the start (same bits used)."""
    text = DBC_PATH.read_text()
    text = text.replace("SG_ DC_Checksum : 0|8@1+", "SG_ DC_Checksum : 56|8@1+")
    text = text.replace("SG_ DC_Current_RR : 52|12@1+", "SG_ DC_Current_RR : 0|4@1+")
    path = tmp_path / "moved.dbc"
    path.write_text(text)
    return path
