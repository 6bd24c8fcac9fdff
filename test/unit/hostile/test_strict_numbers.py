"""Numbers typed or read as text follow one strict ASCII grammar: Python's float() would
take ``1_0`` as 10 and Arabic-Indic or full-width digits as numbers."""

from __future__ import annotations

from pathlib import Path

import pytest

from baja_control.errors import BajaError, ConfigError

LENIENT = ["1_0", "\u0661\u0660", "\uff11\uff10", " 10", "10\n", "infinity", "nan", "0x10", "1e", ""]


@pytest.mark.parametrize("text", LENIENT)
def test_strict_parser_refuses_what_float_accepts(text: str) -> None:
    from baja_control.numbers import parse_float

    with pytest.raises(ConfigError):
        parse_float(text, "x")


@pytest.mark.parametrize(
    ("text", "value"), [("10", 10.0), ("-0.5", -0.5), ("1e-3", 1e-3), (".5", 0.5), ("+2.", 2.0), ("1E3", 1000.0)]
)
def test_strict_parser_reads_plain_numbers(text: str, value: float) -> None:
    from baja_control.numbers import parse_float

    assert parse_float(text, "x") == value


@pytest.mark.parametrize("text", ["0:2_000:400", "\u0660:\u0662\u0660\u0660\u0660:\u0664\u0660\u0660", "1_200"])
def test_sweep_axes_refuse_lenient_numbers(text: str) -> None:
    from baja_sim.studies.grid import parse_range

    with pytest.raises(ConfigError, match="--gains"):
        parse_range(text, "--gains")


@pytest.mark.parametrize("cell", ["1_0", "\u0661\u0660"])
def test_bench_csv_refuses_lenient_numbers(tmp_path: Path, cell: str) -> None:
    from baja_sim.identify.io import read_bench_csv

    path = tmp_path / "bench.csv"
    path.write_text(f"# mass_kg: 250.0\ntime_s,force_n\n0.0,1.0\n0.1,{cell}\n", encoding="utf-8")
    with pytest.raises(BajaError, match="force_n"):
        read_bench_csv(path)


def test_bench_csv_metadata_refuses_lenient_numbers(tmp_path: Path) -> None:
    from baja_sim.identify.io import read_bench_csv

    path = tmp_path / "bench.csv"
    path.write_text("# mass_kg: 2_50.0\ntime_s,force_n\n0.0,1.0\n", encoding="utf-8")
    with pytest.raises(BajaError, match="mass_kg"):
        read_bench_csv(path).number("mass_kg")


def test_bench_csv_not_utf8_gives_a_message(tmp_path: Path) -> None:
    from baja_sim.identify.io import read_bench_csv

    path = tmp_path / "bench.csv"
    path.write_bytes(b"# operator: Jos\xe9\ntime_s,force_n\n0.0,1.0\n")
    with pytest.raises(BajaError, match=r"bench\.csv.*UTF-8"):
        read_bench_csv(path)
