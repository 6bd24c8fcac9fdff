"""A bench CSV's '# key: value' metadata line given twice (two masses for one tilt test) is refused with
both line numbers, instead of the last one being used silently."""

from __future__ import annotations

import pytest

from baja_control.errors import FileFormatError
from baja_sim.identify.io import read_bench_csv

TEXT = (
    "# baja bench data: tilt test\n# mass_kg: 251.71\n# lift_arm_m: 1.60\n{extra}"
    "angle_deg,force_n\n0.0,943.2\n5.0,912.8\n"
)


def test_a_repeated_key_is_refused_with_both_lines(tmp_path):
    path = tmp_path / "tilt.csv"
    path.write_text(TEXT.format(extra="# mass_kg: 180.0\n"))
    with pytest.raises(FileFormatError) as err:
        read_bench_csv(path)
    msg = str(err.value)
    assert "\n" not in msg and f"{path}:4" in msg and "'mass_kg' given again (first on line 2)" in msg


def test_distinct_keys_are_read(tmp_path):
    path = tmp_path / "tilt.csv"
    path.write_text(TEXT.format(extra=""))
    table = read_bench_csv(path)
    assert table.meta["mass_kg"] == 251.71 and table.meta["lift_arm_m"] == 1.60
