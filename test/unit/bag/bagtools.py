"""Write modified copies of a bag (rosbags only) to make damaged inputs for the tests."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from baja_control.recording.typestore import typestore

Row = tuple[str, str, int, object]  # topic, msgtype, log time, deserialised message


def rewrite(src: Path, dst: Path, edit: Callable[[list[Row]], Iterable[Row]]) -> Path:
    store = typestore()
    with Reader(src) as reader:
        rows = [(c.topic, c.msgtype, ts, store.deserialize_cdr(raw, c.msgtype)) for c, ts, raw in reader.messages()]
    writer = Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    conns: dict[tuple[str, str], object] = {}
    try:
        for topic, msgtype, ts, msg in edit(rows):
            if (topic, msgtype) not in conns:
                conns[(topic, msgtype)] = writer.add_connection(topic, msgtype, typestore=store)
            writer.write(conns[(topic, msgtype)], ts, store.serialize_cdr(msg, msgtype))
    finally:
        writer.close()
    return dst
