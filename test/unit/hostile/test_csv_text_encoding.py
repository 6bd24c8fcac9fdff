"""CSV text: a UTF-8 BOM is accepted, other encodings are a one-line error, numbers are strict ASCII."""

from __future__ import annotations

import pytest

from baja_control.errors import DataError
from baja_sim.bag.channel_map import load_channel_map
from baja_sim.bag.importer import read_csv
from baja_sim.cli.main import main

from ._bag_hostile import SEED_MAP, csv_text


def test_a_utf8_bom_is_accepted(tmp_path):
    plain = tmp_path / "plain.csv"
    plain.write_text(csv_text(rows=120))
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    cmap = load_channel_map(SEED_MAP)
    a, b = read_csv(plain, cmap), read_csv(bom, cmap)
    assert (a.time_s == b.time_s).all() and all((a.channels[k] == b.channels[k]).all() for k in a.channels)


def test_latin1_text_is_a_one_line_error(tmp_path, capsys):
    text = csv_text(rows=50).replace("Time", "Zeit_\u00e9", 1).encode("latin-1")
    path = tmp_path / "latin1.csv"
    path.write_bytes(text)
    assert main(["bag", "import", str(path), "--channels", str(SEED_MAP), "--out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "UTF-8" in err and "line 1" in err


@pytest.mark.parametrize("cell", ["1_0", "\u0661\u0660", "\uff11", "0x10", "1e", "--1", "1.2.3", "\u00b9"])
def test_lenient_float_spellings_are_refused(tmp_path, cell):
    def edit(k, cells):
        if k == 7:
            cells[2] = cell  # MRD_FR

    path = tmp_path / "odd.csv"
    path.write_text(csv_text(rows=40, edit=edit), encoding="utf-8")
    with pytest.raises(DataError) as err:
        read_csv(path, load_channel_map(SEED_MAP))
    msg = str(err.value)
    assert "line 9" in msg and "'MRD_FR'" in msg and "\n" not in msg


@pytest.mark.parametrize("cell, value", [("+1.5e-3", 1.5e-3), (" 2 ", 2.0), (".5", 0.5), ("3.", 3.0), ("-0", 0.0)])
def test_plain_ascii_numbers_still_parse(tmp_path, cell, value):
    def edit(k, cells):
        if k == 3:
            cells[1] = cell  # MRD_FL [mm] -> m

    path = tmp_path / "ok.csv"
    path.write_text(csv_text(rows=40, edit=edit))
    table = read_csv(path, load_channel_map(SEED_MAP))
    assert table.channels["damper_stroke_fl"][3] == pytest.approx(value * 1e-3)
