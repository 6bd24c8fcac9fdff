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
