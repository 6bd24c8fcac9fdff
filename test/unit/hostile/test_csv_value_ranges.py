"""CSV values the bag format cannot hold, and a time unit that disagrees with the declared rate."""

from __future__ import annotations

import pytest

from baja_control.errors import DataError
from baja_sim.bag.importer import import_csv

from ._bag_hostile import SEED_MAP, csv_text, write_seed_map


@pytest.mark.parametrize("t0", [2.0**31 - 0.5, 3.0e9, 1.0e12])
def test_times_beyond_the_int32_stamp_are_refused(tmp_path, t0):
    # builtin_interfaces/Time.sec is int32: 2^31 s and above wrap (sec = -1294967296 for 3e9 s)
    csv = tmp_path / "late.csv"
    csv.write_text(csv_text(rows=200, t0=t0))
    with pytest.raises(DataError) as err:
        import_csv(csv, SEED_MAP, tmp_path / "bag")
    msg = str(err.value)
    assert "\n" not in msg and "line " in msg and "'Time'" in msg and "2147483647" in msg
    assert not (tmp_path / "bag").exists()


def test_a_converted_value_that_overflows_is_refused(tmp_path):
    # 1e308 is a finite float64 in the file; times 9.80665 (unit g) it is inf: the cell is named
    def edit(k, cells):
        if k == 50:
            cells[6] = "1e308"  # ACC_FM_X [g]

    csv = tmp_path / "big.csv"
    csv.write_text(csv_text(rows=100, edit=edit))
    with pytest.raises(DataError, match=r"line 52.*ACC_FM_X") as err:
        import_csv(csv, SEED_MAP, tmp_path / "bag")
    assert "\n" not in str(err.value)


def test_ms_time_unit_on_data_in_seconds_is_refused(tmp_path):
    # a 100 Hz drive in seconds, read as ms, would be a 6 ms drive at 100 kHz
    csv = tmp_path / "drive.csv"
    csv.write_text(csv_text(rows=601))
    cmap = write_seed_map(tmp_path / "map.yaml", time_unit="ms")
    with pytest.raises(DataError) as err:
        import_csv(csv, cmap, tmp_path / "bag")
    msg = str(err.value)
    assert "100 Hz" in msg and "100000 Hz" in msg and "\n" not in msg
    assert not (tmp_path / "bag").exists()


def test_a_rate_within_tolerance_is_accepted(tmp_path):
    csv = tmp_path / "drive.csv"
    csv.write_text(csv_text(rows=300, dt=0.0102))  # 98 Hz logged, 100 Hz declared: 2 % off
    report = import_csv(csv, SEED_MAP, tmp_path / "bag")
    assert report["rows"] == 300
