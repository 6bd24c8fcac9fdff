"""Write a new rosbag2 bag (one MCAP file, metadata version 9) so that it is whole or absent.

The bag is written into a hidden sibling folder ``.<name>.partial-<pid>``; the MCAP
file (:class:`_McapFile`, checked against the ``mcap`` library's and rosbags' readers
in the tests) has chunk CRCs, the data-section CRC and the summary CRC on (so readers
detect flipped bits); :meth:`BagWriter.commit` finishes the file,
syncs it, writes ``metadata.yaml`` last (temp file + rename) and renames the folder to
its final name. A bag is complete only when its metadata.yaml is written: an error or
an interrupt (KeyboardInterrupt, SIGTERM turned into one) before commit removes the
partial folder, which this writer created; a SIGKILL leaves it under its hidden
``.partial`` name, without metadata.yaml, so nothing that looks whole.

Each channel's schema is either today's definition from the type store or, for
recovery, a schema record copied byte for byte from another file.
"""

from __future__ import annotations

import os
import shutil
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import yaml

from baja_control.errors import FileFormatError

#: Chunk size [bytes of uncompressed records]: a damaged or unfinished chunk loses at most this much.
CHUNK_SIZE = 256 * 1024
MAGIC = b"\x89MCAP0\r\n"


def _s(text: str) -> bytes:
    raw = text.encode("utf-8")
    return struct.pack("<I", len(raw)) + raw


def _record(op: int, body: bytes) -> bytes:
    return struct.pack("<BQ", op, len(body)) + body


class _McapFile:
    """A chunked, uncompressed MCAP file (spec: https://mcap.dev/spec) with every CRC on.

    Schema and Channel records go to the data section when added (before any message
    that uses them) and again to the summary; messages go into chunks of about
    ``chunk_size`` bytes, each followed by its Message Index records; the summary has
    the Statistics, Chunk Index and Summary Offset records; the Data End record holds
    the data-section CRC, the footer the summary CRC. :meth:`add_rows` assembles a
    block of messages as one byte matrix (numpy) instead of one record at a time.
    """

    def __init__(self, fh, chunk_size: int, library: str) -> None:
        self._fh, self._chunk_size = fh, chunk_size
        self._crc, self._pos = 0, 0
        self._schemas: list[bytes] = []
        self._channels: list[bytes] = []
        self._chunk_indexes: list[bytes] = []
        self._counts: dict[int, int] = {}
        self._t0: int | None = None
        self._t1: int | None = None
        self._open = bytearray()  # records of the open chunk
        # channel -> (log time, offset) pairs of add_message, or the (log times, offsets) arrays of add_rows
        self._open_index: dict[int, list[tuple[int, int]] | tuple[np.ndarray, np.ndarray]] = {}
        self._open_t: list[int | None] = [None, None]
        self._emit(MAGIC + _record(0x01, _s("ros2") + _s(library)))

    def _emit(self, data: bytes) -> None:
        self._fh.write(data)
        self._crc = zlib.crc32(data, self._crc)
        self._pos += len(data)

    def add_schema(self, sid: int, name: str, encoding: str, data: bytes) -> None:
        rec = _record(0x03, struct.pack("<H", sid) + _s(name) + _s(encoding) + struct.pack("<I", len(data)) + data)
        self._schemas.append(rec)
        self._emit(rec)

    def add_channel(self, cid: int, sid: int, topic: str, metadata: dict[str, str]) -> None:
        meta = b"".join(_s(k) + _s(v) for k, v in metadata.items())
        rec = _record(0x04, struct.pack("<HH", cid, sid) + _s(topic) + _s("cdr") + struct.pack("<I", len(meta)) + meta)
        self._channels.append(rec)
        self._counts[cid] = 0
        self._emit(rec)

    def _times(self, t0: int, t1: int) -> None:
        self._t0 = t0 if self._t0 is None else min(self._t0, t0)
        self._t1 = t1 if self._t1 is None else max(self._t1, t1)
        o = self._open_t
        o[0] = t0 if o[0] is None else min(o[0], t0)
        o[1] = t1 if o[1] is None else max(o[1], t1)

    def add_message(self, cid: int, log_time: int, data: bytes) -> None:
        # a chunk of add_message holds lists (add_rows closes the open chunk and writes chunks of its own)
        entries = cast("list[tuple[int, int]]", self._open_index.setdefault(cid, []))
        entries.append((log_time, len(self._open)))
        self._open += struct.pack("<BQHIQQ", 0x05, 22 + len(data), cid, 0, log_time, log_time)
        self._open += data
        self._counts[cid] += 1
        self._times(log_time, log_time)
        if len(self._open) >= self._chunk_size:
            self._close_chunk()

    def add_rows(self, cids: list[int], stamps: np.ndarray, mats: list[np.ndarray]) -> None:
        """Row k: one message per channel ``cids[j]`` with data ``mats[j][k]``, log time ``stamps[k]``."""
        self._close_chunk()
        n = int(stamps.size)
        if n == 0:
            return
        sizes = [int(m.shape[1]) for m in mats]
        starts = np.cumsum([0] + [31 + s for s in sizes])
        width = int(starts[-1])
        rows = np.empty((n, width), dtype=np.uint8)
        t = np.ascontiguousarray(stamps.astype("<u8")).view(np.uint8).reshape(n, 8)
        for j, (cid, mat) in enumerate(zip(cids, mats)):
            p = int(starts[j])
            rows[:, p] = 0x05
            rows[:, p + 1 : p + 9] = np.frombuffer(struct.pack("<Q", 22 + sizes[j]), dtype=np.uint8)
            rows[:, p + 9 : p + 11] = np.frombuffer(struct.pack("<H", cid), dtype=np.uint8)
            rows[:, p + 11 : p + 15] = 0
            rows[:, p + 15 : p + 23] = t
            rows[:, p + 23 : p + 31] = t
            rows[:, p + 31 : p + 31 + sizes[j]] = mat
            self._counts[cid] += n
        per_chunk = max(1, self._chunk_size // width)
        for a in range(0, n, per_chunk):
            b = min(n, a + per_chunk)
            self._open = bytearray(rows[a:b].tobytes())
            offsets = np.arange(b - a, dtype=np.uint64) * np.uint64(width)
            self._open_index = {cid: (stamps[a:b], offsets + np.uint64(starts[j])) for j, cid in enumerate(cids)}
            self._open_t = [None, None]
            self._times(int(stamps[a:b].min()), int(stamps[a:b].max()))
            self._close_chunk()

    def _close_chunk(self) -> None:
        if not self._open:
            return
        records = bytes(self._open)
        t0, t1 = self._open_t
        body = (
            struct.pack("<QQQI", t0, t1, len(records), zlib.crc32(records)) + _s("") + struct.pack("<Q", len(records))
        )
        start = self._pos
        self._emit(_record(0x06, body + records))
        chunk_len = self._pos - start
        index_offsets = []
        for cid, entries in self._open_index.items():
            if isinstance(entries, tuple):  # (log times, offsets) arrays of add_rows
                pairs = np.empty((entries[0].size, 2), dtype="<u8")
                pairs[:, 0], pairs[:, 1] = entries[0], entries[1]
                blob = pairs.tobytes()
            else:
                blob = struct.pack(f"<{2 * len(entries)}Q", *(v for e in entries for v in e))
            index_offsets.append((cid, self._pos))
            self._emit(_record(0x07, struct.pack("<HI", cid, len(blob)) + blob))
        index_len = self._pos - start - chunk_len
        offs = b"".join(struct.pack("<HQ", c, o) for c, o in index_offsets)
        self._chunk_indexes.append(
            _record(
                0x08,
                struct.pack("<QQQQ", t0, t1, start, chunk_len)
                + struct.pack("<I", len(offs))
                + offs
                + struct.pack("<Q", index_len)
                + _s("")
                + struct.pack("<QQ", len(records), len(records)),
            )
        )
        self._open, self._open_index, self._open_t = bytearray(), {}, [None, None]

    def finish(self) -> None:
        self._close_chunk()
        self._emit(_record(0x0F, struct.pack("<I", self._crc)))  # the CRC of everything before this record
        self._crc = 0  # from here: the summary CRC (summary start .. the footer's fields before its CRC)
        summary_start = self._pos
        groups: list[tuple[int, ...]] = []  # (op, start) while a group is written, then (op, start, length)
        for op, recs in ((0x03, self._schemas), (0x04, self._channels)):
            if recs:
                groups.append((op, self._pos))
                for r in recs:
                    self._emit(r)
                groups[-1] = (op, groups[-1][1], self._pos - groups[-1][1])
        counts = b"".join(struct.pack("<HQ", c, n) for c, n in sorted(self._counts.items()))
        groups.append((0x0B, self._pos))
        self._emit(
            _record(
                0x0B,
                struct.pack(
                    "<QHIIIIQQ",
                    sum(self._counts.values()),
                    len(self._schemas),
                    len(self._channels),
                    0,
                    0,
                    len(self._chunk_indexes),
                    self._t0 or 0,
                    self._t1 or 0,
                )
                + struct.pack("<I", len(counts))
                + counts,
            )
        )
        groups[-1] = (0x0B, groups[-1][1], self._pos - groups[-1][1])
        if self._chunk_indexes:
            groups.append((0x08, self._pos))
            for r in self._chunk_indexes:
                self._emit(r)
            groups[-1] = (0x08, groups[-1][1], self._pos - groups[-1][1])
        offsets_start = self._pos
        for op, start, length in groups:
            self._emit(_record(0x0E, struct.pack("<BQQ", op, start, length)))
        head = struct.pack("<BQQQ", 0x02, 20, summary_start, offsets_start)
        self._fh.write(head + struct.pack("<I", zlib.crc32(head, self._crc)) + MAGIC)


@dataclass
class _Topic:
    channel_id: int
    topic: str
    msgtype: str
    rihs01: str
    count: int = 0


class BagWriter:
    """``with BagWriter(out) as w: cid = w.add_connection(...); w.write(cid, t_ns, data); w.commit()``.

    Leaving the ``with`` block without :meth:`commit` (an exception, Ctrl-C) removes
    the partial folder. ``folder`` is where extra files of the bag go before commit.
    """

    def __init__(self, out: str | Path, chunk_size: int = CHUNK_SIZE, library: str = "baja") -> None:
        self.out = Path(out)
        if self.out.exists() or self.out.is_symlink():
            raise FileFormatError(f"'{self.out}' already exists; expected a new bag directory (nothing is overwritten)")
        from baja_sim.bag.workdir import refuse_inside_bag

        refuse_inside_bag(self.out.parent, "--out")  # a bag is never written into another bag
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.folder = self.out.parent / f".{self.out.name}.partial-{os.getpid()}"
        self.folder.mkdir()  # raises if a stale one of this pid exists: never reuse a folder we did not make now
        self.file = self.folder / f"{self.out.name}.mcap"
        self._fh = open(self.file, "xb", buffering=1 << 20)
        self._mcap = _McapFile(self._fh, chunk_size, library)
        self._schemas: dict[tuple[str, str, bytes], int] = {}
        self._topics: dict[int, _Topic] = {}
        self._t0: int | None = None
        self._t1: int | None = None
        self._done = False

    # --- connections -----------------------------------------------------------------
    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        key = (name, encoding, bytes(data))
        if key not in self._schemas:
            self._schemas[key] = len(self._schemas) + 1
            self._mcap.add_schema(self._schemas[key], name, encoding, bytes(data))
        return self._schemas[key]

    def add_connection(
        self, topic: str, msgtype: str, store=None, schema: tuple[str, bytes] | None = None, rihs01: str = ""
    ) -> int:
        """A channel of ``msgtype`` on ``topic``; its schema is today's definition from ``store``,
        or ``schema`` = (encoding, data) copied from another file. Returns the channel id."""
        if schema is None:
            text, _md5 = store.generate_msgdef(msgtype, ros_version=2)
            encoding = "ros2idl" if text.startswith("=" * 80 + "\nIDL: ") else "ros2msg"
            schema = (encoding, text.encode())
            rihs01 = rihs01 or store.hash_rihs01(msgtype)
        sid = self.add_schema(msgtype, schema[0], schema[1])
        cid = len(self._topics) + 1
        self._mcap.add_channel(cid, sid, topic, {"offered_qos_profiles": ""})
        self._topics[cid] = _Topic(cid, topic, msgtype, rihs01)
        return cid

    # --- messages --------------------------------------------------------------------
    def write(self, channel_id: int, log_time_ns: int, data: bytes) -> None:
        self._mcap.add_message(channel_id, log_time_ns, bytes(data))
        self._topics[channel_id].count += 1
        self._span(log_time_ns, log_time_ns)

    def write_rows(self, channel_ids: list[int], log_times_ns: np.ndarray, data: list[np.ndarray]) -> None:
        """A block at once: row k is one message on each ``channel_ids[j]``, bytes ``data[j][k]``
        ((N, L_j) uint8), log time ``log_times_ns[k]`` (the importer's fast path)."""
        if log_times_ns.size == 0:
            return
        self._mcap.add_rows(channel_ids, np.asarray(log_times_ns, dtype=np.int64), data)
        for cid in channel_ids:
            self._topics[cid].count += int(log_times_ns.size)
        self._span(int(log_times_ns.min()), int(log_times_ns.max()))

    def _span(self, t0: int, t1: int) -> None:
        self._t0 = t0 if self._t0 is None else min(self._t0, t0)
        self._t1 = t1 if self._t1 is None else max(self._t1, t1)

    def counts(self) -> dict[str, int]:
        return {t.topic: t.count for t in self._topics.values()}

    # --- end -------------------------------------------------------------------------
    def commit(self) -> Path:
        """Finish the MCAP file, write metadata.yaml, move the folder to ``out``; return ``out``."""
        self._mcap.finish()
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        meta = self.folder / "metadata.yaml"
        tmp = meta.with_name(".metadata.yaml.tmp")
        tmp.write_text(yaml.safe_dump(self._metadata(), sort_keys=False))
        os.replace(tmp, meta)
        if self.out.exists() or self.out.is_symlink():  # appeared while we were writing: keep ours aside
            raise FileFormatError(
                f"'{self.out}' appeared while the bag was written; the bag is left in '{self.folder}'"
            )
        os.rename(self.folder, self.out)
        self._done = True
        return self.out

    def abort(self) -> None:
        """Remove the partial folder (this writer made it and everything in it)."""
        if self._done:
            return
        try:
            self._fh.close()
        except OSError:  # the buffered tail cannot be written (the disk that failed): the file goes anyway
            pass
        finally:
            shutil.rmtree(self.folder, ignore_errors=True)
            self._done = True

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if isinstance(exc, OSError) and exc.filename is None:  # a write or fsync of the open file failed
            exc.filename = str(self.out)
        if not self._done:
            self.abort()

    def _metadata(self) -> dict:
        t0, t1 = (self._t0 or 0), (self._t1 or 0)
        total = sum(t.count for t in self._topics.values())
        return {
            "rosbag2_bagfile_information": {
                "version": 9,
                "storage_identifier": "mcap",
                "duration": {"nanoseconds": t1 - t0},
                "starting_time": {"nanoseconds_since_epoch": t0},
                "message_count": total,
                "topics_with_message_count": [
                    {
                        "topic_metadata": {
                            "name": t.topic,
                            "type": t.msgtype,
                            "serialization_format": "cdr",
                            "offered_qos_profiles": [],
                            "type_description_hash": t.rihs01,
                        },
                        "message_count": t.count,
                    }
                    for t in self._topics.values()
                ],
                "compression_format": "",
                "compression_mode": "",
                "relative_file_paths": [self.file.name],
                "files": [
                    {
                        "path": self.file.name,
                        "starting_time": {"nanoseconds_since_epoch": t0},
                        "duration": {"nanoseconds": t1 - t0},
                        "message_count": total,
                    }
                ],
                "custom_data": None,
                "ros_distro": "jazzy",
            }
        }
