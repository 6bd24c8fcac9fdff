"""Read a rosbag2 bag (MCAP or SQLite3) into typed messages, with clear errors.

Before a bag is read: the files its metadata names must lie inside the bag folder, its
MCAP chunks must be intact (baja_sim.bag.integrity: CRCs, sizes, structure), and
each topic read must have today's field layout (baja_sim.bag.schema). Each failure
is a one-line error naming the bag (and file offset, topic, field).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baja_control.errors import FileFormatError, missing_file
from baja_control.recording.typestore import typestore
from baja_sim.bag.integrity import check_bag


@dataclass(frozen=True)
class BagMessage:
    topic: str
    msgtype: str
    log_time_ns: int  # receive (log) time [ns] on the recorder's clock
    msg: Any  # rosbags-deserialised message (attribute access like the ROS message)


def open_reader(path: str | Path, check: bool = True):  # -> rosbags.rosbag2.Reader
    """A rosbags Reader of the bag, opened; ``check``: run baja_sim.bag.integrity first."""
    from rosbags.rosbag2 import Reader

    path = Path(path)
    if not path.exists():
        raise FileFormatError(missing_file("bag", path, kind="file or directory"))
    if path.is_dir() and not (path / "metadata.yaml").exists():
        # rosbags would say "Expected metadata file ... does not exist": the one wording instead
        raise FileFormatError(
            missing_file(
                "bag", path / "metadata.yaml", "expected a bag directory as the recorder or baja bag import writes it"
            )
        )
    if check:
        check_bag(path)
    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:  # rosbags raises its own ReaderError for many cases
        raise FileFormatError(f"{path}: cannot open bag: {exc}") from None
    return reader


def check_layouts(bag: str | Path, connections) -> None:
    """Each rosbags connection's stored definition has today's layout (baja_sim.bag.schema)."""
    from baja_sim.bag.schema import check_layout

    store = typestore()
    for c in connections:
        msgdef = getattr(c, "msgdef", None)
        text = getattr(msgdef, "data", "") or ""
        fmt = getattr(getattr(msgdef, "format", None), "name", "MSG")
        check_layout(bag, c.topic, c.msgtype, "ros2idl" if fmt == "IDL" else "ros2msg", text, store)


def read_messages(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """Every message of ``topics`` (all when None) in log-time order."""
    store = typestore()
    reader = open_reader(path)
    try:
        wanted = set(topics) if topics is not None else None
        connections = [c for c in reader.connections if wanted is None or c.topic in wanted]
        check_layouts(path, connections)
        stream = reader.messages(connections=connections)
        while True:
            try:
                item = next(stream, None)
                if item is None:
                    break
                conn, timestamp, raw = item
                msg = store.deserialize_cdr(raw, conn.msgtype)
            except Exception as exc:  # rosbags' ReaderError / SerdeError on a damaged or odd file
                raise FileFormatError(
                    f"{path}: cannot read the bag to its end ({type(exc).__name__}: "
                    f"{str(exc)[:200]}); it may be truncated or corrupt: try 'baja bag recover'"
                ) from None
            yield BagMessage(conn.topic, conn.msgtype, timestamp, msg)
    finally:
        reader.close()


def topic_summary(path: str | Path) -> dict[str, dict[str, Any]]:
    """Per topic: message type and count (from the bag's metadata)."""
    reader = open_reader(path)
    try:
        return {c.topic: {"msgtype": c.msgtype, "count": c.msgcount} for c in reader.connections}
    finally:
        reader.close()
