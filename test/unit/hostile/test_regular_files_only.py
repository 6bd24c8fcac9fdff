"""Every file the tools read must be a regular file: a FIFO (or a device, or a folder) given as a bag
file, its metadata.yaml, a CSV export, a YAML file, a .tir, .crg or DBC file is refused with a one-line
error naming it, before it is opened for a blocking read.

Bounded without a timed assertion: while a reader runs, a watcher thread keeps opening the FIFO for
writing without blocking, which succeeds only while someone has it open for reading, and closes it at
once. A reader blocked in ``open`` (or in ``read``) is so released with an empty file, gives some other
outcome than the refusal, and the test fails, instead of hanging.
"""

from __future__ import annotations

import errno
import os
import shutil
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from baja_control.errors import BajaError

from ._bag_hostile import SAMPLE_BAG, SAMPLE_CSV, SEED_MAP

REPO = Path(__file__).resolve().parents[3]


@contextmanager
def _released(fifo: Path) -> Iterator[list[int]]:
    """While the block runs: every reader that opens ``fifo`` meets a writer that closes at once."""
    stop = threading.Event()
    opened: list[int] = []

    def watch() -> None:
        while not stop.is_set():
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError as exc:
                if exc.errno not in (errno.ENXIO, errno.ENOENT):
                    raise
            else:
                opened.append(fd)
                os.close(fd)
            stop.wait(0.01)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    try:
        yield opened
    finally:
        stop.set()
        thread.join()


def _bag_with_fifo(tmp_path: Path, which: str) -> tuple[Path, Path]:
    """(bag folder, the FIFO in it): the sample bag with ``which`` (the .mcap or metadata.yaml) a FIFO."""
    bag = tmp_path / "bag"
    shutil.copytree(SAMPLE_BAG, bag)
    target = bag / ("metadata.yaml" if which == "metadata" else "synthetic_bump.mcap")
    target.unlink()
    os.mkfifo(target)
    return bag, target


def _readers() -> dict[str, Callable[[Path], object]]:
    from baja_control.damper.io import read_csv as read_damper_csv
    from baja_control.deploy.wiring import load_dbc as wiring_dbc
    from baja_control.drivers.dbc import load_dbc
    from baja_control.params.loader import read_yaml
    from baja_control.safe_yaml import load_file
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import read_csv
    from baja_sim.bag.integrity import check_bag
    from baja_sim.bag.reader import read_messages
    from baja_sim.bag.recover import recover
    from baja_sim.cli.comfort_cmd import read_record
    from baja_sim.identify.io import read_bench_csv
    from baja_sim.road.crg import read_crg_tracks
    from baja_sim.road.tandem_cam import contact_patch_from_tir
    from baja_sim.tyre.tir import load_tir

    return {
        "yaml": lambda p: load_file(p),
        "parameter file": lambda p: read_yaml(p),
        "channel map": lambda p: load_channel_map(p),
        "csv import": lambda p: read_csv(p, load_channel_map(SEED_MAP)),
        "bench csv": lambda p: read_bench_csv(p),
        "damper csv": lambda p: read_damper_csv(p),
        "comfort record": lambda p: read_record(str(p)),
        "tir": lambda p: load_tir(p),
        "tir contact patch": lambda p: contact_patch_from_tir(p),
        "crg": lambda p: read_crg_tracks(p, 1.2, 0.01),
        "dbc": lambda p: load_dbc(p),
        "dbc wiring": lambda p: wiring_dbc(p),
        "bag file": lambda p: check_bag(p),
        "bag recover": lambda p: recover(p, p.parent / "recovered"),
        "bag messages": lambda p: list(read_messages(p)),
    }


READERS = sorted(_readers())


def _refused(read: Callable[[Path], object], arg: Path, fifo: Path) -> str:
    with _released(fifo):
        with pytest.raises(BajaError) as err:
            read(arg)
    msg = str(err.value)
    assert "\n" not in msg, msg
    assert "FIFO" in msg and "expected a regular file" in msg, msg
    return msg


@pytest.mark.parametrize("name", READERS)
def test_a_fifo_given_as_a_file_is_refused(tmp_path, name):
    fifo = tmp_path / "input"
    os.mkfifo(fifo)
    msg = _refused(_readers()[name], fifo, fifo)
    assert str(fifo) in msg


BAG_READERS = {
    "integrity": lambda b: __import__("baja_sim.bag.integrity", fromlist=["check_bag"]).check_bag(b),
    "validation read": lambda b: __import__("baja_sim.bag.measured", fromlist=["x"]).load_measured(b),
    "rosbags read": lambda b: __import__("baja_sim.bag.measured", fromlist=["x"]).load_measured(b, fast=False),
    "messages": lambda b: list(__import__("baja_sim.bag.reader", fromlist=["x"]).read_messages(b)),
    "recover": lambda b: __import__("baja_sim.bag.recover", fromlist=["x"]).recover(b, b.parent / "recovered"),
}


@pytest.mark.parametrize("which", ["mcap", "metadata"])
@pytest.mark.parametrize("name", sorted(BAG_READERS))
def test_a_fifo_inside_a_bag_is_refused(tmp_path, which, name):
    bag, fifo = _bag_with_fifo(tmp_path, which)
    if name == "recover" and which == "metadata":
        # recover rebuilds a bag whose metadata.yaml is lost: it never reads this one, and must not block on it
        with _released(fifo) as opened:
            report = __import__("baja_sim.bag.recover", fromlist=["x"]).recover(bag, tmp_path / "recovered")
        assert report["messages"] > 0 and not opened
        return
    msg = _refused(BAG_READERS[name], bag, fifo)
    assert fifo.name in msg


def test_a_config_fifo_ends_a_command_with_one_line(tmp_path, capsys):
    from baja_sim.cli.main import main

    fifo = tmp_path / "vehicle.yaml"
    os.mkfifo(fifo)
    with _released(fifo):
        rc = main(["ride", "--vehicle", str(fifo), "--duration-s", "0.1"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "FIFO" in err and str(fifo) in err, err


@pytest.mark.parametrize("kind", ["directory", "character device"])
def test_a_folder_or_a_device_is_refused(tmp_path, kind):
    from baja_control.safe_yaml import load_file
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import read_csv

    path = tmp_path if kind == "directory" else Path("/dev/zero")  # /dev/zero never ends
    for read in (load_file, lambda p: read_csv(p, load_channel_map(SEED_MAP))):
        with pytest.raises(BajaError, match=f"is a {kind}; expected a regular file"):
            read(path)


def test_the_sample_files_are_still_read():
    """The regular files the tools ship are read as before (the check refuses only what is not one)."""
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import read_csv

    assert len(read_csv(SAMPLE_CSV, load_channel_map(SEED_MAP))) > 100
