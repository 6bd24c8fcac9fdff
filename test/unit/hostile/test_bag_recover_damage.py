"""``bag recover`` on a damaged bag: every damaged chunk is reported, every intact chunk kept."""

from __future__ import annotations

import json
import random

from mcap.reader import make_reader

from baja_sim.bag.recover import recover
from baja_sim.cli.main import main

from ._bag_hostile import chunk_messages, small_chunk_bag


def _recovered_datas(bag) -> list[bytes]:
    with open(next(bag.glob("*.mcap")), "rb") as fh:
        return sorted(m.data for _s, _c, m in make_reader(fh).iter_messages())


def _damage(path, positions):
    data = bytearray(path.read_bytes())
    for p in positions:
        data[p] ^= 0x5A
    path.write_bytes(bytes(data))


def test_flipped_bytes_in_three_chunks(tmp_path):
    mcap = small_chunk_bag(tmp_path / "src")
    chunks = chunk_messages(mcap)
    assert len(chunks) >= 10
    total = sum(len(d) for _a, _b, d in chunks)
    hit = {2, 5, 9}
    positions = [(chunks[2][0] + chunks[2][1]) // 2, chunks[5][0] + 3, (chunks[9][0] + chunks[9][1]) // 2 + 17]
    _damage(mcap, positions)  # chunk 5: its record length (resynchronise after it)
    report = recover(tmp_path / "src", tmp_path / "rec")
    reported = {b["offset"] for b in report["bad_chunks"]}
    assert reported == {chunks[i][0] for i in hit}
    assert all(b["reason"] for b in report["bad_chunks"])
    kept = sorted(d for i, (_a, _b, ds) in enumerate(chunks) if i not in hit for d in ds)
    assert report["messages"] == len(kept) and report["messages_claimed"] == total == 3005
    assert report["messages_lost"] == total - len(kept) > 0
    assert _recovered_datas(tmp_path / "rec") == kept


def test_two_hundred_flipped_bytes_exit_non_zero(tmp_path, capsys):
    mcap = small_chunk_bag(tmp_path / "src", chunk_size=8 * 1024)
    chunks = chunk_messages(mcap)
    rng = random.Random(16)
    data_end = chunks[-1][1]
    positions = rng.sample(range(8, data_end), 200)
    _damage(mcap, positions)
    code = main(["bag", "recover", str(tmp_path / "src"), "--out", str(tmp_path / "rec"), "--json"])
    captured = capsys.readouterr()
    assert code != 0
    intact = [i for i, (a, b, _d) in enumerate(chunks) if not any(a <= p < b for p in positions)]
    if (tmp_path / "rec").exists():
        report = json.loads(captured.out)
        assert report["bad_chunks"] and report["messages"] < report["messages_claimed"] == 3005
        kept = set(_recovered_datas(tmp_path / "rec"))
        assert all(d in kept for i in intact for d in chunks[i][2])  # every intact chunk kept
    else:
        assert not intact
    assert "\n" not in captured.err.strip()


def test_an_undamaged_bag_recovers_with_exit_zero(tmp_path, capsys):
    small_chunk_bag(tmp_path / "src")
    assert main(["bag", "recover", str(tmp_path / "src"), "--out", str(tmp_path / "rec"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["bad_chunks"] == [] and report["messages"] == report["messages_claimed"] == 3005
