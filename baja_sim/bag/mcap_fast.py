"""A strict, fast path to the raw messages of chosen topics of a single-file MCAP rosbag2 bag.

The rosbags reader parses metadata.yaml with ruamel (every topic's QoS string too)
and walks each message through several Python objects; for replay, opening and
reading the shipped 6 s sample cost about as much as half its simulation. This
path parses metadata.yaml with libyaml and reads the MCAP file with the ``mcap``
library (CRCs validated, summary section required, messages in log-time order).

Damage is an error here too: :func:`open_fast` first runs
baja_sim.bag.integrity.check_bag (files inside the bag folder, chunk CRCs and
structure), whose one-line errors propagate; :meth:`FastBag.rows` checks the field
layout of the topics it returns (baja_sim.bag.schema). Otherwise it is strict on
purpose: it returns None, and the caller uses the rosbags reader (which then gives
its usual errors), whenever the bag is anything but a plain consistent case: not
MCAP, several files, file-level compression, no summary (truncated), a channel whose
topic or schema disagrees with metadata.yaml, or message counts that differ from
metadata.yaml.
So every bag it reads, it reads as rosbags would (same topics, types, counts, log
times and bytes, in log-time order).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class Connection:
    """What the replay uses of a rosbags Connection."""

    topic: str
    msgtype: str
    msgcount: int


class _Bad(Exception):
    """Anything unexpected: the caller falls back to rosbags."""


def _metadata(bag: Path) -> tuple[Path, list[Connection]]:
    from baja_control.errors import FileFormatError
    from baja_control.safe_yaml import load_file

    info = load_file(bag / "metadata.yaml", what="bag metadata", error=FileFormatError)["rosbag2_bagfile_information"]
    if info.get("storage_identifier") != "mcap" or info.get("compression_format") or info.get("compression_mode"):
        raise _Bad("not a plain MCAP bag")
    from baja_sim.bag.integrity import bag_files

    found = bag_files(bag)  # the one resolver of a bag's files (the integrity check read the same file)
    files = found[1] if found is not None else []
    if len(files) != 1:
        raise _Bad("not a single-file bag")
    conns = []
    for entry in info.get("topics_with_message_count") or []:
        meta = entry["topic_metadata"]
        if meta.get("serialization_format", "cdr") != "cdr":
            raise _Bad("not CDR")
        conns.append(Connection(str(meta["name"]), str(meta["type"]), int(entry["message_count"])))
    if len({c.topic for c in conns}) != len(conns):
        raise _Bad("a topic with several types")
    return files[0], conns


def open_fast(bag: str | Path) -> FastBag | None:
    """The bag, read and checked as the module docstring says, or None (use rosbags)."""
    from baja_sim.bag.integrity import check_bag

    check_bag(bag)  # damage and paths outside the bag: one-line errors, not a fallback
    try:
        return FastBag(Path(bag))
    except Exception:
        return None


class FastBag:
    """``connections`` (metadata order) and every message as (topic, log time [ns], raw bytes, msgtype)."""

    def __init__(self, bag: Path) -> None:
        from mcap.reader import make_reader

        from baja_control.infile import open_regular

        self.bag = bag
        path, self.connections = _metadata(bag)
        types = {c.topic: c.msgtype for c in self.connections}
        with open_regular(path, origin=f"{bag}: {path.name}") as fh:
            if fh.read(len(MAGIC)) != MAGIC:
                raise _Bad("not MCAP")
            fh.seek(0)
            reader = make_reader(fh, validate_crcs=True)
            summary = reader.get_summary()
            if summary is None:
                raise _Bad("no summary section (truncated?)")
            self._schemas = {}
            for ch in summary.channels.values():
                schema = summary.schemas.get(ch.schema_id)
                if ch.topic not in types or schema is None or schema.name != types[ch.topic]:
                    raise _Bad(f"channel {ch.topic!r} disagrees with metadata.yaml")
                self._schemas[ch.topic] = (schema.encoding, schema.data.decode("utf-8"))
            rows = [
                (ch.topic, m.log_time, m.data, types[ch.topic])
                for _schema, ch, m in reader.iter_messages(log_time_order=True)
            ]
        counts: dict[str, int] = {}
        for r in rows:
            counts[r[0]] = counts.get(r[0], 0) + 1
        if any(counts.get(c.topic, 0) != c.msgcount for c in self.connections):
            raise _Bad("message counts differ from metadata.yaml")
        self._rows = rows

    def rows(self, topics: list[str]) -> list[tuple[str, int, bytes, str]]:
        from baja_control.recording.typestore import typestore
        from baja_sim.bag.schema import check_layout

        wanted = set(topics)
        for c in self.connections:
            if c.topic in wanted and c.topic in self._schemas:
                check_layout(self.bag, c.topic, c.msgtype, *self._schemas[c.topic], typestore())
        return [r for r in self._rows if r[0] in wanted]
