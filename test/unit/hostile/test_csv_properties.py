"""Property: any CSV text gives a table or one of the project's errors, never another exception."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baja_control.errors import BajaError
from baja_sim.bag.channel_map import load_channel_map
from baja_sim.bag.importer import read_csv

from ._bag_hostile import SEED_MAP, csv_text

CMAP = load_channel_map(SEED_MAP)
BASE = csv_text(rows=30).encode()
SETTINGS = settings(max_examples=60, deadline=5000, suppress_health_check=[HealthCheck.too_slow])


def _read(data: bytes):
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "x.csv"
        path.write_bytes(data)
        try:
            return read_csv(path, CMAP)
        except BajaError as exc:
            assert "\n" not in str(exc), str(exc)[:400]
            return exc


@SETTINGS
@given(st.binary(max_size=2000))
def test_random_bytes(data):
    _read(data)


@SETTINGS
@given(
    st.lists(st.tuples(st.integers(0, len(BASE) - 1), st.binary(min_size=0, max_size=8)), max_size=6),
    st.integers(0, len(BASE)),
)
def test_edits_and_truncations_of_a_valid_file(edits, cut):
    data = bytearray(BASE[:cut] if cut > len(BASE) // 3 else BASE)
    for pos, new in edits:
        pos = min(pos, len(data))
        data[pos : pos + len(new)] = new
    _read(bytes(data))


@SETTINGS
@given(
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12), st.integers(0, 29), st.integers(0, 33)
)
def test_any_cell_text(cell, row, col):
    def edit(k, cells):
        if k == row:
            cells[col] = cell.replace(",", "").replace("\n", "").replace("\r", "").replace('"', "")

    _read(csv_text(rows=30, edit=edit).encode())
