"""Hand-built MCAP files for the hostile tests (records packed from the spec, https://mcap.dev/spec,
with no code of the project): chunks whose header lies about their decompressed size, and the
summary section of a real bag located for bit flips."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"


def record(op: int, body: bytes) -> bytes:
    return struct.pack("<BQ", op, len(body)) + body


def _s(text: str) -> bytes:
    b = text.encode()
    return struct.pack("<I", len(b)) + b


def inner_records(n_messages: int = 3) -> bytes:
    """Schema 1, channel 1 and ``n_messages`` small messages (the records of one chunk)."""
    schema = record(0x03, struct.pack("<H", 1) + _s("std_msgs/msg/Empty") + _s("ros2msg") + _s(""))
    channel = record(0x04, struct.pack("<HH", 1, 1) + _s("/t") + _s("cdr") + struct.pack("<I", 0))
    msgs = b"".join(
        record(0x05, struct.pack("<HIQQ", 1, k, 1000 + k, 1000 + k) + b"\x00\x01\x00\x00") for k in range(n_messages)
    )
    return schema + channel + msgs


def compress(raw: bytes, compression: str) -> bytes:
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.compress(raw)
    if compression == "zstd":
        import zstandard

        return zstandard.ZstdCompressor().compress(raw)  # writes the content size into the frame
    return raw


def chunk(raw: bytes, compression: str, stated_size: int | None = None, compressed: bytes | None = None) -> bytes:
    """A Chunk record of ``raw`` (CRC of raw), its header stating ``stated_size`` (default len(raw))."""
    data = compress(raw, compression) if compressed is None else compressed
    usize = len(raw) if stated_size is None else stated_size
    body = struct.pack("<QQQI", 1000, 2000, usize, zlib.crc32(raw)) + _s(compression)
    body += struct.pack("<Q", len(data)) + data
    return record(0x06, body)


def mcap_file(chunks: list[bytes]) -> bytes:
    """Magic, header, the chunks, a Data End record, a footer without summary, magic."""
    header = record(0x01, _s("ros2") + _s("test"))
    body = MAGIC + header + b"".join(chunks)
    body += record(0x0F, struct.pack("<I", 0))
    return body + record(0x02, struct.pack("<QQI", 0, 0, 0)) + MAGIC


def write_bag(folder: Path, data: bytes, name: str = "bomb") -> Path:
    """A bag folder ``folder`` with ``<name>.mcap`` holding ``data`` and a metadata.yaml naming it."""
    folder.mkdir(parents=True)
    (folder / f"{name}.mcap").write_bytes(data)
    (folder / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n"
        f"  relative_file_paths: [{name}.mcap]\n  duration: {{nanoseconds: 1000}}\n"
        "  starting_time: {nanoseconds_since_epoch: 1000}\n  message_count: 3\n"
        "  topics_with_message_count:\n  - topic_metadata: {name: /t, type: std_msgs/msg/Empty, "
        "serialization_format: cdr, offered_qos_profiles: ''}\n    message_count: 3\n"
        "  compression_format: ''\n  compression_mode: ''\n  files: []\n  custom_data: {}\n"
        "  ros_distro: jazzy\n"
    )
    return folder


def summary_span(data: bytes) -> tuple[int, int]:
    """(start of the summary section, start of the footer record) of an MCAP file."""
    footer = len(data) - 8 - 29
    (start,) = struct.unpack_from("<Q", data, footer + 9)
    return start, footer
