"""A rosbag2 (version 9, MCAP storage) bag writer for messages that are already serialized CDR.

The recorder node hands over the bytes it received (``raw=True`` subscriptions),
so nothing is deserialised or serialised here. ``write`` only appends to a
buffer; the buffer goes to the MCAP file as chunks (``mcap.writer.Writer``,
chunk CRCs and the data-section CRC on, so a flipped bit is found on read) when
it exceeds ``max_buffer_bytes`` or ``max_buffer_age_s``, or on ``flush()``.
``close()`` writes the MCAP summary and footer, fsyncs the file, and only then
writes ``metadata.yaml`` (atomically): a bag folder without metadata.yaml is an
incomplete recording by definition (``baja bag recover`` rebuilds one).

A write that fails (``OSError``: a full disk, ENOSPC; an I/O error) raises
:class:`BagWriteError`, one line naming the ``.mcap`` file and the errno, and fails the
writer: nothing more is written, and ``close()`` then only closes the file (no summary, no
metadata.yaml), so the bag is an incomplete recording whose chunks written before the error
read back.

Layout as ROS 2 Jazzy's rosbag2 writes it, so ``ros2 bag info/play`` and rosbags
read it: MCAP profile ``ros2``; one schema per message type (encoding ``ros2msg``,
the full definition with its dependencies); one channel per topic (encoding
``cdr``) whose metadata holds ``offered_qos_profiles`` (YAML text) and
``topic_type_hash`` (RIHS01); a ``rosbag2`` metadata record with ``ROS_DISTRO``;
metadata.yaml version 9 with the offered QoS profiles as a list of mappings
(lowercase policy names, durations as ``sec``/``nsec``), so ``ros2 bag play``
offers the recorded publishers' QoS again.

While a bag is open its writer holds an exclusive ``flock(2)`` on the .mcap file: the
kernel drops it when the file is closed or the process dies (even by SIGKILL), so another
process (log rotation) can tell a bag being written from a finished or abandoned one.

Pure Python (no rclpy): the QoS profiles come in as plain mappings.
"""

from __future__ import annotations

import errno as errno_names
import fcntl
import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NoReturn

from baja_control.atomic import write_text_atomic
from baja_control.errors import BajaError, ConfigError

ROS_DISTRO = "jazzy"
METADATA_VERSION = 9
QOS_KEYS = (
    "history",
    "depth",
    "reliability",
    "durability",
    "deadline",
    "lifespan",
    "liveliness",
    "liveliness_lease_duration",
    "avoid_ros_namespace_conventions",
)
COMPRESSIONS = ("none", "zstd")
#: The MCAP header's library field of every bag this writer starts (log rotation reads it).
WRITER_LIBRARY = "baja_control.recording.mcap_bag"
METADATA_NAME = "metadata.yaml"  # written beside <name>.mcap at close
_RECORD_OVERHEAD_B = 31  # opcode, length, channel id, sequence, log and publish time of an MCAP Message record


def _dump_yaml(data: Any) -> str:
    import yaml

    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    return yaml.dump(data, Dumper=dumper, sort_keys=False, default_flow_style=False)


def check_qos(topic: str, profiles: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """``profiles`` as rosbag2 version 9 offered QoS mappings (the keys of QOS_KEYS), else ConfigError."""
    out = []
    for i, prof in enumerate(profiles):
        if not isinstance(prof, Mapping):
            raise ConfigError(f"topic '{topic}': offered QoS profile {i} is {type(prof).__name__}; expected a mapping")
        missing = [k for k in QOS_KEYS if k not in prof]
        if missing:
            raise ConfigError(
                f"topic '{topic}': offered QoS profile {i} lacks {', '.join(missing)}; "
                f"expected the rosbag2 version 9 keys {', '.join(QOS_KEYS)}"
            )
        out.append({k: prof[k] for k in QOS_KEYS})
    return out


class BagWriteError(BajaError):
    """Writing the bag failed (a full disk, an I/O error); ``errno`` is the system's error number."""

    def __init__(self, message: str, errno: int | None) -> None:
        super().__init__(message)
        self.errno = errno


def write_error_text(path: Path, exc: OSError) -> str:
    """``bag file '<path>': write failed: errno 28 ENOSPC (No space left on device)``."""
    code = exc.errno
    name = errno_names.errorcode.get(code, "?") if code is not None else "?"
    reason = exc.strerror or (os.strerror(code) if code is not None else str(exc))
    return f"bag file '{path}': write failed: errno {code} {name} ({reason})"


class BagWriter:
    """Write one new bag folder ``path`` (``<path>/<name>.mcap`` + ``metadata.yaml``).

    Not thread-safe: one thread calls every method (the recorder's writer thread).
    Log times are nanoseconds on the recorder's clock (sim time in lockstep runs).
    """

    def __init__(
        self,
        path: str | Path,
        *,
        compression: str = "none",
        max_buffer_bytes: int = 1 << 20,
        max_buffer_age_s: float = 1.0,
        typestore: Any = None,
        file_stem: str | None = None,
        library: str = WRITER_LIBRARY,
    ) -> None:
        """``file_stem``: the .mcap file's name without suffix (default the folder's name: a bag
        written in a staging folder keeps its final name); ``library``: the MCAP header's
        library field (only the recorder's bags carry :data:`WRITER_LIBRARY`, which log
        rotation and the recorder's parts go by)."""
        from mcap.writer import CompressionType, Writer

        if compression not in COMPRESSIONS:
            raise ConfigError(f"bag compression '{compression}' is not supported; expected one of {COMPRESSIONS}")
        if max_buffer_bytes < 1 or not max_buffer_age_s > 0.0:
            raise ConfigError(f"bag buffer limits {max_buffer_bytes} B, {max_buffer_age_s} s; expected both > 0")
        self.path = Path(path)
        if self.path.exists():
            raise ConfigError(f"bag path '{self.path}' already exists; expected a new directory")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.mkdir()
        except FileExistsError:  # created by someone else since the check
            raise ConfigError(f"bag path '{self.path}' already exists; expected a new directory") from None
        except OSError as exc:
            raise BagWriteError(write_error_text(self.path, exc), exc.errno) from None
        if typestore is None:
            from baja_control.recording.typestore import typestore as default_store

            typestore = default_store()
        self._store = typestore
        self.mcap_path = self.path / f"{file_stem or self.path.name}.mcap"
        try:
            self._fh = open(self.mcap_path, "xb")
        except OSError as exc:  # the folder made just now is removed again: nothing half-made stays
            self.path.rmdir()
            raise BagWriteError(write_error_text(self.mcap_path, exc), exc.errno) from None
        # Held until the file is closed (or the process dies): the bag is being written. A file
        # system without flock (ENOLCK) records all the same; rotation then goes by the age.
        try:
            fcntl.flock(self._fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            self.locked = True
        except OSError:
            self.locked = False
        self._mcap = Writer(
            self._fh,
            chunk_size=max_buffer_bytes,
            compression=CompressionType.ZSTD if compression == "zstd" else CompressionType.NONE,
            enable_crcs=True,
            enable_data_crcs=True,
        )
        self._mcap.start(profile="ros2", library=library)
        self._fh.flush()  # the header (the writer's name) on disk now: a killed recording carries it
        self._max_bytes = max_buffer_bytes
        self._max_age_s = max_buffer_age_s
        self._schemas: dict[tuple[str, str, bytes], int] = {}  # (name, encoding, data) -> schema id
        self._topics: dict[int, dict[str, Any]] = {}  # channel id -> topic metadata (metadata.yaml form)
        self._by_name: dict[str, int] = {}
        self._counts: dict[int, int] = {}
        self._buf: list[tuple[int, int, bytes]] = []
        self._buf_bytes = 0
        self._buf_since = 0.0  # time.monotonic() of the oldest buffered message
        self._t_min = 2**64
        self._t_max = -1
        self.flush_count = 0  # chunks written by flush() (empty flushes are not counted)
        self.closed = False
        self.failed: BagWriteError | None = None  # the write error that ended the bag, None while it writes

    # -- registration -------------------------------------------------------------------------
    def add_topic(
        self,
        name: str,
        msgtype: str,
        offered_qos: Sequence[Mapping[str, Any]],
        *,
        schema: tuple[str, bytes] | None = None,
        type_hash: str = "",
    ) -> int:
        """Register ``name`` (fully qualified) with its type and its publishers' offered QoS; its channel id.

        The schema is today's definition of ``msgtype`` from the type store (with its RIHS01
        hash), or ``schema`` = (encoding, data) copied byte for byte from another file with
        the ``type_hash`` known for it ('' when none is: a recovered bag of an older layout).
        """
        if self.failed is not None:
            raise self.failed
        if self.closed:
            raise ConfigError(f"bag '{self.path}' is closed; cannot add topic '{name}'")
        if name in self._by_name:
            raise ConfigError(f"bag '{self.path}': topic '{name}' is already registered")
        profiles = check_qos(name, offered_qos)
        if schema is None:
            try:
                msgdef, _md5 = self._store.generate_msgdef(msgtype, ros_version=2)
                type_hash = self._store.hash_rihs01(msgtype)
            except Exception as exc:
                raise ConfigError(
                    f"topic '{name}': message type '{msgtype}' is not in the type store ({exc})"
                ) from None
            schema = ("ros2msg", msgdef.encode("utf-8"))
        qos_text = _dump_yaml(profiles).strip() if profiles else ""
        key = (msgtype, schema[0], bytes(schema[1]))
        try:
            if key not in self._schemas:
                self._schemas[key] = self._mcap.register_schema(msgtype, schema[0], key[2])
            cid = self._mcap.register_channel(
                name,
                "cdr",
                self._schemas[key],
                {"offered_qos_profiles": qos_text, "topic_type_hash": type_hash},
            )
        except OSError as exc:
            self._fail(exc)
        self._by_name[name] = cid
        self._counts[cid] = 0
        self._topics[cid] = {
            "name": name,
            "type": msgtype,
            "serialization_format": "cdr",
            "offered_qos_profiles": profiles,
            "type_description_hash": type_hash,
        }
        return cid

    # -- messages -----------------------------------------------------------------------------
    def write(self, channel_id: int, log_time_ns: int, data: bytes) -> None:
        """Buffer one serialized message; the buffer is flushed when it is too big or too old."""
        if self.failed is not None:
            raise self.failed
        if channel_id not in self._counts:
            raise ConfigError(f"bag '{self.path}': channel id {channel_id} was not returned by add_topic")
        if not 0 <= log_time_ns < 2**64:
            raise ConfigError(f"bag '{self.path}': log time {log_time_ns} ns out of range; expected 0 <= t < 2^64")
        if not self._buf:
            self._buf_since = time.monotonic()
        self._buf.append((channel_id, log_time_ns, data))
        self._buf_bytes += len(data) + _RECORD_OVERHEAD_B
        if self._buf_bytes >= self._max_bytes or time.monotonic() - self._buf_since >= self._max_age_s:
            self.flush()

    def flush(self) -> None:
        """Write the buffered messages as MCAP chunk(s) and flush the file (no fsync)."""
        if self.failed is not None:
            raise self.failed
        if not self._buf:
            return
        buf, self._buf, self._buf_bytes = self._buf, [], 0
        counts, span = dict(self._counts), (self._t_min, self._t_max)
        try:
            self._write_chunk(buf)
        except OSError as exc:  # the chunk is not (wholly) in the file: it is not counted
            self._counts, (self._t_min, self._t_max) = counts, span
            self._fail(exc)
        self.flush_count += 1

    def _fail(self, exc: OSError) -> NoReturn:
        self.failed = BagWriteError(write_error_text(self.mcap_path, exc), exc.errno)
        raise self.failed from None

    def _write_chunk(self, buf: list[tuple[int, int, bytes]]) -> None:
        add = self._mcap.add_message
        counts = self._counts
        t_min, t_max = self._t_min, self._t_max
        for cid, t, data in buf:
            add(cid, t, data, t)
            counts[cid] += 1
            if t < t_min:
                t_min = t
            if t > t_max:
                t_max = t
        self._t_min, self._t_max = t_min, t_max
        self._mcap.flush()
        self._fh.flush()  # the chunk reaches the file now: a full disk is found at this chunk

    def flush_if_due(self) -> None:
        """Flush when the buffer is over its size or age limit (for a writer that goes quiet)."""
        if self.failed is not None:
            raise self.failed
        if self._buf and (self._buf_bytes >= self._max_bytes or time.monotonic() - self._buf_since >= self._max_age_s):
            self.flush()

    @property
    def buffered(self) -> int:
        """Messages waiting in the buffer."""
        return len(self._buf)

    def message_counts(self) -> dict[str, int]:
        """Messages written so far (flushed) per topic name."""
        return {self._topics[cid]["name"]: n for cid, n in self._counts.items()}

    # -- the end ------------------------------------------------------------------------------
    def close(self) -> None:
        """Flush, write the MCAP summary and footer, fsync, then metadata.yaml (atomically, last).

        After a write error (now or before) only the file is closed, nothing more written:
        the bag stays incomplete (no metadata.yaml); the error is raised (BagWriteError).
        """
        if self.closed:
            return
        if self.failed is None:
            try:
                self.flush()
                self._mcap.add_metadata("rosbag2", {"ROS_DISTRO": ROS_DISTRO})
                self._mcap.finish()
                self._fh.flush()
                os.fsync(self._fh.fileno())
            except BagWriteError:
                pass
            except OSError as exc:
                try:
                    self._fail(exc)
                except BagWriteError:
                    pass
        if self.failed is not None:
            self.abandon()
            raise self.failed
        self.closed = True
        try:
            write_text_atomic(self.path / METADATA_NAME, _dump_yaml(self._metadata()), force=True)
        finally:
            self._fh.close()  # releases the lock: the bag is complete

    def discard(self) -> None:
        """Close and remove the bag before anything was written to it (its own two entries only:
        the ``.mcap`` it made and the folder, which must be empty then)."""
        if self.flush_count or self._buf:
            raise ConfigError(f"bag '{self.path}' holds messages; it is closed, not discarded")
        self.abandon()
        self.mcap_path.unlink(missing_ok=True)
        self.path.rmdir()

    def abandon(self) -> None:
        """Close the file and write nothing more: after a write error (what its buffer still
        holds cannot be written: the disk said so), or a bag its maker removes."""
        self.closed = True
        try:
            self._fh.close()
        except OSError:  # the buffered rest fails again; the descriptor is closed all the same
            pass

    def _metadata(self) -> dict[str, Any]:
        total = sum(self._counts.values())
        start = self._t_min if total else 0
        duration = self._t_max - self._t_min if total else 0

        def span() -> dict[str, dict[str, int]]:  # a new mapping each time: no YAML anchors in the file
            return {"starting_time": {"nanoseconds_since_epoch": start}, "duration": {"nanoseconds": duration}}

        return {
            "rosbag2_bagfile_information": {
                "version": METADATA_VERSION,
                "storage_identifier": "mcap",
                "relative_file_paths": [self.mcap_path.name],
                **span(),
                "message_count": total,
                "topics_with_message_count": [
                    {"topic_metadata": meta, "message_count": self._counts[cid]} for cid, meta in self._topics.items()
                ],
                "compression_format": "",
                "compression_mode": "",
                "files": [{"path": self.mcap_path.name, **span(), "message_count": total}],
                "custom_data": None,
                "ros_distro": ROS_DISTRO,
            }
        }

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
