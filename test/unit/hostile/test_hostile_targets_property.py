"""Properties on the parts of the input formats a hostile file aims at: the MCAP summary section,
lz4/zstd chunks, and the CSV header. Each gives a result or one line of the project's errors (never
another exception), and the checks that must hold do hold: any change to the summary section is
refused, a chunk whose data decompresses to another size than its header states is refused, a
header is refused or read without a quadratic pass over its names."""

from __future__ import annotations

import shutil
import tempfile
import tracemalloc
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baja_control.errors import BajaError
from baja_sim.bag.channel_map import load_channel_map
from baja_sim.bag.importer import MAX_COLUMNS, read_csv
from baja_sim.bag.integrity import check_bag
from baja_sim.bag.measured import load_measured
from baja_sim.bag.reader import read_messages
from baja_sim.bag.recover import recover

from ._bag_hostile import SAMPLE_BAG, SEED_MAP, sample_table
from ._mcap_build import chunk, compress, inner_records, mcap_file, summary_span, write_bag

SETTINGS = settings(max_examples=25, deadline=30000, suppress_health_check=[HealthCheck.too_slow])
MCAP = next(SAMPLE_BAG.glob("*.mcap"))
DATA = MCAP.read_bytes()
SUMMARY_START, FOOTER = summary_span(DATA)
SUMMARY_END = FOOTER + 9 + 20  # the footer's fields included; the closing magic is not summary


def _one_line(exc: BajaError) -> None:
    assert "\n" not in str(exc), str(exc)[:400]


def _every_reader(bag: Path, scratch: Path) -> None:
    for read in (load_measured, lambda b: sum(1 for _ in read_messages(b)), lambda b: recover(b, scratch / "rec")):
        try:
            read(bag)
        except BajaError as exc:
            _one_line(exc)
        shutil.rmtree(scratch / "rec", ignore_errors=True)


@SETTINGS
@given(
    st.lists(
        st.tuples(st.integers(SUMMARY_START, SUMMARY_END - 1), st.binary(min_size=1, max_size=6)),
        min_size=1,
        max_size=5,
    )
)
def test_any_change_to_the_summary_section_is_refused(edits):
    data = bytearray(DATA)
    for pos, new in edits:
        new = new[: SUMMARY_END - pos]
        data[pos : pos + len(new)] = new
    with tempfile.TemporaryDirectory() as d:
        bag = Path(d) / "bag"
        shutil.copytree(SAMPLE_BAG, bag)
        (bag / MCAP.name).write_bytes(bytes(data))
        try:
            check_bag(bag)
            refused = False
        except BajaError as exc:
            _one_line(exc)
            refused = True
        assert refused or bytes(data) == DATA
        _every_reader(bag, Path(d))


@SETTINGS
@given(
    st.sampled_from(["lz4", "zstd"]),
    st.integers(0, 40),
    st.integers(-3, 3) | st.integers(-(10**6), 10**9),
    st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), max_size=3),
    st.integers(0, 3 << 20),
)
def test_compressed_chunks(compression, n_messages, size_error, corrupt, padding):
    raw = inner_records(n_messages) + b"\0" * padding if n_messages else b"\0" * padding
    data = bytearray(compress(raw, compression))
    for pos, value in corrupt:
        data[pos % len(data)] = value
    stated = max(0, len(raw) + size_error)
    with tempfile.TemporaryDirectory() as d:
        bag = write_bag(Path(d) / "bag", mcap_file([chunk(raw, compression, stated, compressed=bytes(data))]))
        tracemalloc.start()
        try:
            try:
                check_bag(bag)
                refused = False
            except BajaError as exc:
                _one_line(exc)
                refused = True
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak < min(stated, len(raw)) + (16 << 20), f"{peak} bytes traced"  # never the whole expansion
        if stated != len(raw):
            assert refused, "a chunk decompressing to another size than stated passed"
        elif not corrupt:
            assert not refused
        _every_reader(bag, Path(d))


HEADER, ROWS = sample_table()
CMAP = load_channel_map(SEED_MAP)
NAME = st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters=',"\r\n'), max_size=20)


@SETTINGS
@given(
    st.lists(st.sampled_from(HEADER) | NAME, max_size=60),
    st.integers(0, 2 * MAX_COLUMNS),
    st.booleans(),
    st.permutations(range(len(HEADER))),
)
def test_any_header(extra, repeat, keep_sample, order):
    """Sample names reordered, random and repeated names, up to twice the column bound."""
    names = [HEADER[i] for i in order] if keep_sample else []
    names += extra + [f"x{k % 7}" for k in range(repeat)]
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "x.csv"
        body = "\n".join(",".join(ROWS[k][HEADER.index(n)] if n in HEADER else "0" for n in names) for k in range(5))
        path.write_text(",".join(names) + "\n" + body + "\n", encoding="utf-8")
        try:
            table = read_csv(path, CMAP)
        except BajaError as exc:
            _one_line(exc)
            assert len(str(exc)) < 8000, len(str(exc))  # names are listed briefly, never all of them
            if len(names) > MAX_COLUMNS:
                assert f"{len(names)} columns" in str(exc)
            return
        assert sorted(set(names)) == sorted(names) and len(names) <= MAX_COLUMNS and len(table) == 5
