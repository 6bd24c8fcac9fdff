"""A bag's metadata.yaml may only name files inside the bag folder (symlinks resolved)."""

from __future__ import annotations

import shutil

import pytest

from baja_control.errors import FileFormatError
from baja_sim.bag.measured import load_measured
from baja_sim.bag.reader import read_messages

from ._bag_hostile import SAMPLE_BAG


def _bag_naming(tmp_path, name: str, link: bool = False):
    other = tmp_path / "other"
    other.mkdir()
    shutil.copy(next(SAMPLE_BAG.glob("*.mcap")), other / "x.mcap")
    bag = tmp_path / "bag"
    bag.mkdir()
    meta = (SAMPLE_BAG / "metadata.yaml").read_text().replace("synthetic_bump.mcap", name)
    (bag / "metadata.yaml").write_text(meta)
    if link:
        (bag / name).symlink_to(other / "x.mcap")
    return bag


@pytest.mark.parametrize("name, link", [("../other/x.mcap", False), ("x.mcap", True)])
@pytest.mark.parametrize("read", [load_measured, lambda b: list(read_messages(b))])
def test_a_file_outside_the_bag_is_refused(tmp_path, name, link, read):
    bag = _bag_naming(tmp_path, name, link)
    with pytest.raises(FileFormatError, match="outside the bag folder") as err:
        read(bag)
    assert name in str(err.value) and "\n" not in str(err.value)


def _bag_with_two_files(tmp_path, name: str, named_good: bool):
    """A bag whose metadata.yaml names ``name`` (in a sub-folder); the file there and the file of the
    same name in the bag folder differ: one intact, one with a flipped bit in a chunk."""
    from ._bag_hostile import chunk_messages

    src = next(SAMPLE_BAG.glob("*.mcap"))
    good = src.read_bytes()
    start, _end, _datas = chunk_messages(src)[0]
    bad = bytearray(good)
    bad[start + 200] ^= 0x10
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "metadata.yaml").write_text((SAMPLE_BAG / "metadata.yaml").read_text().replace("synthetic_bump.mcap", name))
    inner = bag / name
    inner.parent.mkdir(parents=True, exist_ok=True)
    inner.write_bytes(good if named_good else bytes(bad))
    (bag / inner.name).write_bytes(bytes(bad) if named_good else good)
    return bag


READERS = {
    "integrity": lambda b: __import__("baja_sim.bag.integrity", fromlist=["x"]).check_bag(b),
    "validation read": load_measured,
    "rosbags read": lambda b: load_measured(b, fast=False),
    "messages": lambda b: list(read_messages(b)),
    "recover": lambda b: __import__("baja_sim.bag.recover", fromlist=["x"]).recover(b, b.parent / "rec"),
}


@pytest.mark.parametrize("named_good", [True, False])
@pytest.mark.parametrize("read", sorted(READERS))
def test_a_file_in_a_sub_folder_is_refused_by_every_reader(tmp_path, read, named_good):
    """rosbags opens <bag>/x.mcap for 'sub/x.mcap'; a reader following the path would read another
    file: every reader refuses the name instead, whichever of the two files is intact."""
    bag = _bag_with_two_files(tmp_path, "sub/x.mcap", named_good)
    with pytest.raises(FileFormatError, match="a file in a sub-folder; refused") as err:
        READERS[read](bag)
    assert "sub/x.mcap" in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("read", sorted(READERS))
def test_every_reader_reads_the_file_rosbags_reads(tmp_path, read):
    """Older rosbag2 named files '<bag>/<file>'; rosbags reads <bag>/<file> for it, and so does every
    reader: the integrity check finds the damage of that file, not the intact copy in <bag>/<bag>/."""
    from baja_control.errors import DataError

    bag = _bag_with_two_files(tmp_path, "bag/x.mcap", named_good=True)
    if read == "recover":
        report = READERS[read](bag)
        assert report["bad_chunks"] and not report["complete"]  # it recovered the damaged file
        return
    with pytest.raises(DataError, match=r"x\.mcap: chunk at offset \d+: CRC mismatch"):
        READERS[read](bag)
