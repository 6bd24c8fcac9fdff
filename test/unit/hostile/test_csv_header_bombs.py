"""CSV exports that cost the importer minutes or fail only later are refused at once with one line:
a header of 10^5 columns (a column bound, and header checks in one pass), a file with bare-CR line
ends (read as one line of tens of thousands of cells), and a file with fewer rows than the import
needs. The per-column cost of the header checks is measured in bench/bench_csv_header.py."""

from __future__ import annotations

import pytest

from baja_control.errors import DataError
from baja_sim.bag.channel_map import load_channel_map
from baja_sim.bag.importer import MAX_COLUMNS, MIN_ROWS, import_csv, read_csv

from ._bag_hostile import SEED_MAP, csv_text, sample_table

CMAP = load_channel_map(SEED_MAP)


def test_a_header_of_1e5_columns_is_refused_with_its_count(tmp_path):
    path = tmp_path / "wide.csv"
    n = 100_000
    path.write_text(",".join(f"c{k}" for k in range(n)) + "\n" + ",".join("0" for _ in range(n)) + "\n")
    with pytest.raises(DataError) as err:
        read_csv(path, CMAP)
    msg = str(err.value)
    assert "\n" not in msg and f"{n} columns" in msg and f"at most {MAX_COLUMNS}" in msg and "line 1" in msg


def test_the_column_bound_leaves_room_for_any_logger_export():
    header, _rows = sample_table()
    assert MAX_COLUMNS >= 50 * len(header)


def test_many_duplicated_names_give_a_short_line(tmp_path):
    """Below the bound, thousands of duplicated names are named briefly (the first few and the count)."""
    header, rows = sample_table()
    extra = [f"d{k // 2}" for k in range(MAX_COLUMNS - len(header))]  # every name twice
    path = tmp_path / "dups.csv"
    path.write_text(",".join(header + extra) + "\n" + ",".join(rows[0] + ["0"] * len(extra)) + "\n")
    with pytest.raises(DataError, match="duplicated column names") as err:
        read_csv(path, CMAP)
    msg = str(err.value)
    assert "\n" not in msg and f"({len(extra) // 2} in all)" in msg and len(msg) < 2000


@pytest.mark.parametrize("rows", [50, 600])
def test_bare_cr_line_ends_are_refused(tmp_path, rows):
    path = tmp_path / "mac.csv"
    path.write_text(csv_text(rows=rows).replace("\n", "\r"))
    with pytest.raises(DataError) as err:
        read_csv(path, CMAP)
    msg = str(err.value)
    assert "\n" not in msg and "line 1: a carriage return without a line feed" in msg and "LF or CRLF" in msg


def test_crlf_line_ends_are_still_read(tmp_path):
    path = tmp_path / "dos.csv"
    path.write_text(csv_text(rows=50).replace("\n", "\r\n"))
    assert len(read_csv(path, CMAP)) == 50


def test_a_cr_inside_a_later_line_names_that_line(tmp_path):
    text = csv_text(rows=20).splitlines()
    text[7] = text[7] + "\r" + text[8]  # line 8 holds two samples joined by a bare CR
    del text[8]
    path = tmp_path / "mixed.csv"
    path.write_text("\n".join(text) + "\n")
    with pytest.raises(DataError, match="line 8: a carriage return without a line feed"):
        read_csv(path, CMAP)


@pytest.mark.parametrize("rows", range(1, MIN_ROWS))
def test_too_few_rows_are_refused_at_import(tmp_path, rows):
    path = tmp_path / "short.csv"
    path.write_text(csv_text(rows=rows))
    with pytest.raises(DataError) as err:
        import_csv(path, SEED_MAP, tmp_path / "bag")
    msg = str(err.value)
    assert "\n" not in msg and f"{rows} sample rows; expected at least {MIN_ROWS}" in msg
    assert not (tmp_path / "bag").exists()


def test_the_minimum_rows_import_and_validate(tmp_path):
    """MIN_ROWS is what the validation replay needs: a bag of exactly that many rows replays."""
    from baja_sim.bag.validate import validate_drive

    path = tmp_path / "min.csv"
    path.write_text(csv_text(rows=MIN_ROWS))
    import_csv(path, SEED_MAP, tmp_path / "bag")
    result = validate_drive(tmp_path / "bag")
    assert result.time_s.size == MIN_ROWS and result.metrics
