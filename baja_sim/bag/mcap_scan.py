"""A record-level walk of an MCAP file that locates damage (spec: https://mcap.dev/spec).

After the magic, records are ``opcode u8, length u64 LE, content``. The walk reads
every record that lies wholly in the file; a Chunk record is checked (its sizes agree,
it decompresses (none, zstd, lz4), its CRC when non-zero, optionally its inner
records parse) and its Schema, Channel and Message records are collected. A record
that cannot be a record (unknown opcode, a length past the end of the file while a
valid chunk follows, inconsistent chunk sizes) is damage: the walk resynchronises at
the next byte position where a consistent Chunk record header starts (or the data end
record), so one damaged length field does not hide the rest of the file. A record
that runs past the end with nothing valid after it is the tail a killed writer left
(``stopped``), not damage.

Independently, the summary section is read from the end of the file (footer, summary
CRC when non-zero): the Statistics record gives the message count the file claims,
the Chunk Index records where every chunk should be (a chunk the walk did not find
intact there is reported), Schema/Channel records fill the ids a damaged chunk lost.
The data-section CRC (Data End record) is checked when non-zero.
"""

from __future__ import annotations

import mmap
import struct
import zlib
from dataclasses import dataclass, field

MAGIC = b"\x89MCAP0\r\n"
OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x02, 0x03, 0x04, 0x05, 0x06
OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_STATISTICS, OP_DATA_END = 0x07, 0x08, 0x0B, 0x0F
VALID_OPS = frozenset(range(0x01, 0x11))
COMPRESSIONS = ("", "zstd", "lz4")
_FOOTER_LEN = 9 + 20  # record header + summary start, summary offset start, summary CRC


@dataclass
class Damage:
    offset: int  # of the record in the file
    reason: str
    chunk: bool  # a Chunk record (its messages are lost)
    channel_ids: set[int] = field(default_factory=set)


@dataclass
class Scan:
    schemas: dict[int, tuple[str, str, bytes]] = field(default_factory=dict)  # id -> (name, encoding, data)
    # id -> (schema id, topic, encoding, offered QoS text)
    channels: dict[int, tuple[int, str, str, str]] = field(default_factory=dict)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)  # (channel id, log time ns, data)
    good_chunks: list[int] = field(default_factory=list)  # offsets
    order: list[tuple[str, int]] = field(default_factory=list)  # ("chunk", offset) / ("message", index), file order
    damage: list[Damage] = field(default_factory=list)
    bytes_total: int = 0
    bytes_used: int = 0  # end of the last record the walk read
    has_footer: bool = False
    stopped: str = ""
    data_crc_ok: bool | None = None  # None: no Data End record or CRC 0
    summary_ok: bool | None = None  # None: no summary
    summary_why: str = ""  # why summary_ok is False
    claimed: int | None = None  # message count of the Statistics record
    summary_chunks: dict[int, set[int]] = field(default_factory=dict)  # chunk offset -> channel ids (index)

    @property
    def complete_chunks(self) -> int:
        return len(self.good_chunks)

    def topics(self, ids: set[int]) -> list[str]:
        return sorted(self.channels[c][1] for c in ids if c in self.channels)


def crc32_range(buf, a: int, b: int, piece: int = 1 << 24) -> int:
    """CRC-32 of buf[a:b], in pieces (an mmap of a large file is not copied whole)."""
    crc = 0
    for i in range(a, b, piece):
        j = min(i + piece, b)
        crc = zlib.crc32(buf[i:j], crc)
        release(buf, i, j)
    return crc


def release(buf, a: int, b: int) -> None:
    """Let the kernel drop the pages of buf[a:b] from this process when buf is an mmap
    (a scan of a large file then does not hold it all as resident memory)."""
    if isinstance(buf, mmap.mmap) and hasattr(mmap, "MADV_DONTNEED"):
        start = a - a % mmap.PAGESIZE
        if b > start:
            buf.madvise(mmap.MADV_DONTNEED, start, b - start)


class _Malformed(Exception):
    pass


def _str(buf, pos: int) -> tuple[str, int]:
    (n,) = struct.unpack_from("<I", buf, pos)
    if pos + 4 + n > len(buf):
        raise _Malformed(f"string of {n} bytes past the end of its record")
    return bytes(buf[pos + 4 : pos + 4 + n]).decode("utf-8"), pos + 4 + n


def _schema(body) -> tuple[int, tuple[str, str, bytes]]:
    (sid,) = struct.unpack_from("<H", body, 0)
    name, p = _str(body, 2)
    enc, p = _str(body, p)
    (n,) = struct.unpack_from("<I", body, p)
    if p + 4 + n != len(body):
        raise _Malformed("schema data length disagrees with the record length")
    return sid, (name, enc, bytes(body[p + 4 : p + 4 + n]))


def _channel(body) -> tuple[int, tuple[int, str, str, str]]:
    """(id, (schema id, topic, message encoding, offered QoS text: its metadata's
    ``offered_qos_profiles``, '' without one or when the metadata does not parse: the QoS is
    a courtesy to ``ros2 bag play``, never a reason to drop a chunk))."""
    cid, sid = struct.unpack_from("<HH", body, 0)
    topic, p = _str(body, 4)
    enc, p = _str(body, p)
    qos = ""
    try:
        (n,) = struct.unpack_from("<I", body, p)
        end, p = min(p + 4 + n, len(body)), p + 4
        while p < end:
            key, p = _str(body, p)
            value, p = _str(body, p)
            qos = value if key == "offered_qos_profiles" else qos
    except (struct.error, UnicodeDecodeError, _Malformed):
        qos = ""
    return cid, (sid, topic, enc, qos)


def _inner(raw: bytes, scan: Scan, keep: bool) -> None:
    """Schema, Channel and Message records of a chunk's decompressed content (all or nothing)."""
    pos, schemas, channels, messages = 0, {}, {}, []
    try:
        while pos < len(raw):
            op, length = struct.unpack_from("<BQ", raw, pos)
            end = pos + 9 + length
            if end > len(raw):
                raise _Malformed(f"inner record at {pos} runs past the chunk")
            body = raw[pos + 9 : end]
            if op == OP_SCHEMA:
                sid, s = _schema(body)
                schemas[sid] = s
            elif op == OP_CHANNEL:
                cid, c = _channel(body)
                channels[cid] = c
            elif op == OP_MESSAGE:
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", body, 0)
                if keep:
                    messages.append((cid, log_time, bytes(body[22:])))
            elif op not in VALID_OPS:
                raise _Malformed(f"unknown inner opcode 0x{op:02x} at {pos}")
            pos = end
    except (struct.error, UnicodeDecodeError) as exc:
        raise _Malformed(str(exc)) from None
    scan.schemas.update(schemas)
    scan.channels.update(channels)
    scan.messages.extend(messages)


def _chunk_header(buf, pos: int, end: int) -> tuple[int, int, int, str, int, int] | None:
    """(usize, crc, data start, compression, csize, record end) when a consistent Chunk record starts at pos."""
    if pos + 9 + 40 > end or buf[pos] != OP_CHUNK:
        return None
    (length,) = struct.unpack_from("<Q", buf, pos + 1)
    body = pos + 9
    if body + length > end or length < 40:
        return None
    t0, t1, usize, crc, n = struct.unpack_from("<QQQII", buf, body)
    if n > 8 or t0 > t1:
        return None
    try:
        comp = bytes(buf[body + 32 : body + 32 + n]).decode("ascii")
    except UnicodeDecodeError:
        return None
    if comp not in COMPRESSIONS:
        return None
    (csize,) = struct.unpack_from("<Q", buf, body + 32 + n)
    if 40 + n + csize != length or (comp == "" and csize != usize):
        return None
    return usize, crc, body + 40 + n, comp, csize, body + length


#: Largest decompressed chunk this reader takes [bytes]. rosbag2 and the project's writers close
#: a chunk near 1 MB (one larger message makes one larger chunk); a stated size beyond this is
#: refused before anything is allocated for it.
MAX_CHUNK_BYTES = 256 << 20
#: Output of one decompression step [bytes]: memory grows with what a chunk really holds, never
#: past its stated size plus one step, whatever its compressed data expands to.
_PIECE = 1 << 20


class SizeMismatch(Exception):
    """A chunk decompresses to another size than its header states."""


def _decompress(data: bytes, comp: str, usize: int) -> bytes:
    """The chunk's records, decompressed in steps and stopped once past ``usize`` (a chunk of a
    few kB whose data expands to gigabytes costs at most usize + one step)."""
    if comp == "":
        return data
    if usize > MAX_CHUNK_BYTES:
        raise SizeMismatch(
            f"its header states {usize} bytes decompressed, more than the {MAX_CHUNK_BYTES} this reader takes"
        )
    out = bytearray()
    if comp == "zstd":
        import zstandard

        with zstandard.ZstdDecompressor().stream_reader(data, read_across_frames=True) as reader:
            while len(out) <= usize:
                piece = reader.read(_PIECE)
                if not piece:
                    break
                out += piece
    else:
        import lz4.frame

        dec = lz4.frame.LZ4FrameDecompressor()
        piece = dec.decompress(data, max_length=_PIECE)
        out += piece
        while not dec.eof and not dec.needs_input and len(out) <= usize:
            out += dec.decompress(b"", max_length=_PIECE)
        if not dec.eof and len(out) <= usize:
            raise SizeMismatch(f"its lz4 data ends inside a frame after {len(out)} bytes; the header states {usize}")
    if len(out) > usize:
        raise SizeMismatch(f"decompresses to more than the {usize} bytes its header states (stopped there)")
    return bytes(out)


def _check_chunk(buf, pos: int, end: int, scan: Scan, keep: bool, parse: bool) -> tuple[str | None, int | None]:
    """(why it is damaged or None, where the walk goes on: the record end, or None to resynchronise)."""
    head = _chunk_header(buf, pos, end)
    if head is None:
        return "its record header is inconsistent (sizes, compression or times)", None
    usize, crc, start, comp, csize, rec_end = head
    try:
        raw = _decompress(bytes(buf[start : start + csize]), comp, usize)
        release(buf, pos, rec_end)
    except SizeMismatch as exc:
        return str(exc), rec_end
    except Exception as exc:
        return f"cannot decompress ({type(exc).__name__})", rec_end
    if len(raw) != usize:
        return f"{len(raw)} bytes decompressed, the header says {usize}", rec_end
    if crc:
        got = zlib.crc32(raw)
        if got != crc:
            return f"CRC mismatch (stored 0x{crc:08x}, computed 0x{got:08x})", rec_end
    if parse:
        try:
            _inner(raw, scan, keep)
        except _Malformed as exc:
            return f"malformed inner records ({exc})", rec_end
    return None, rec_end


def chunk_messages(buf, offset: int) -> list[tuple[int, int, bytes]]:
    """(channel id, log time, data) of the intact chunk at ``offset`` (one the scan found good)."""
    head = _chunk_header(buf, offset, len(buf))
    if head is None:
        raise ValueError(f"no consistent chunk at offset {offset}")
    usize, _crc, start, comp, csize, rec_end = head
    raw = _decompress(bytes(buf[start : start + csize]), comp, usize)
    release(buf, offset, rec_end)
    inner = Scan()
    _inner(raw, inner, keep=True)
    return inner.messages


def iter_messages(buf, scan: Scan):
    """Every message of the scan's intact chunks and top-level records, in file order, one chunk at a time."""
    for kind, where in scan.order:
        if kind == "chunk":
            yield from chunk_messages(buf, where)
        else:
            yield scan.messages[where]


def _resync(buf, start: int, end: int) -> int | None:
    """The next position >= start where a consistent Chunk record (or the Data End record) starts."""
    pos = start
    while True:
        q = buf.find(b"\x06", pos, end)
        d = buf.find(b"\x0f\x04\x00\x00\x00\x00\x00\x00\x00", pos, end)
        if q < 0 and d < 0:
            return None
        if d >= 0 and (q < 0 or d < q):
            return d
        if _chunk_header(buf, q, end) is not None:
            return q
        pos = q + 1


def _summary(buf, scan: Scan) -> None:
    """Footer and summary section, read from the end of the file."""
    n = len(buf)
    if n < len(MAGIC) + _FOOTER_LEN or bytes(buf[n - 8 :]) != MAGIC:
        return  # no closing magic: a writer stopped before its footer (truncated), not damage
    f = n - 8 - _FOOTER_LEN
    op, length = struct.unpack_from("<BQ", buf, f)

    def bad(why: str) -> None:
        scan.summary_ok, scan.summary_why = False, why

    if op != OP_FOOTER or length != 20:
        return bad(f"the closing magic is not preceded by a footer record (opcode 0x{op:02x}, length {length})")
    scan.has_footer = True
    start, _offsets, crc = struct.unpack_from("<QQI", buf, f + 9)
    if start == 0:
        return
    if not len(MAGIC) <= start <= f:
        return bad(f"the footer's summary start {start} lies outside the file's records (8..{f})")
    if crc:
        got = crc32_range(buf, start, f + 9 + 16)
        if got != crc:
            return bad(f"summary section CRC mismatch (stored 0x{crc:08x}, computed 0x{got:08x})")
    pos, schemas, channels, chunks, claimed = start, {}, {}, {}, None
    try:
        while pos < f:
            op, length = struct.unpack_from("<BQ", buf, pos)
            if pos + 9 + length > f:  # before the copy: a length read from the file bounds it
                raise _Malformed("summary record past the footer")
            body = bytes(buf[pos + 9 : pos + 9 + length])
            if op == OP_SCHEMA:
                sid, s = _schema(body)
                schemas[sid] = s
            elif op == OP_CHANNEL:
                cid, c = _channel(body)
                channels[cid] = c
            elif op == OP_CHUNK_INDEX:
                _t0, _t1, offset, _len, nbytes = struct.unpack_from("<QQQQI", body, 0)
                if 36 + nbytes > len(body):
                    raise _Malformed(f"chunk index of {nbytes} bytes of message index offsets past its record")
                ids = {struct.unpack_from("<H", body, 36 + 10 * k)[0] for k in range(nbytes // 10)}
                chunks[offset] = ids
            elif op == OP_STATISTICS:
                (claimed,) = struct.unpack_from("<Q", body, 0)
            pos += 9 + length
    except (struct.error, UnicodeDecodeError, _Malformed) as exc:
        return bad(f"malformed summary record at offset {pos} ({exc})")
    scan.summary_ok = True
    for sid, s in schemas.items():
        scan.schemas.setdefault(sid, s)
    for cid, c in channels.items():
        scan.channels.setdefault(cid, c)
    scan.summary_chunks, scan.claimed = chunks, claimed


def scan_mcap_buffer(buf, keep_messages: bool = True, parse_chunks: bool = True) -> Scan:
    """Walk ``buf`` (bytes or an mmap of the file); see the module docstring."""
    scan = Scan(bytes_total=len(buf))
    end = len(buf)
    pos = len(MAGIC)
    last_bad: Damage | None = None
    while pos < end:
        if end - pos == len(MAGIC) and bytes(buf[pos:end]) == MAGIC:
            pos = end
            break
        if end - pos < 9:
            scan.stopped = f"{end - pos} bytes of an incomplete record header at offset {pos}"
            break
        op, length = struct.unpack_from("<BQ", buf, pos)
        body_end = pos + 9 + length
        if op not in VALID_OPS or body_end > end:
            nxt = _resync(buf, pos + 1, end)
            if nxt is None and op in VALID_OPS:
                scan.stopped = (
                    f"record 0x{op:02x} at offset {pos} needs {length} bytes, {end - pos - 9} left (truncated)"
                )
                break
            why = (
                f"unknown record opcode 0x{op:02x}"
                if op not in VALID_OPS
                else (f"record 0x{op:02x} claims {length} bytes, past the end of the file")
            )
            last_bad = Damage(pos, why, chunk=False)
            scan.damage.append(last_bad)
            if nxt is None:
                scan.stopped = f"nothing readable after the damage at offset {pos}"
                break
            pos = nxt
            continue
        if op == OP_CHUNK:
            chunk_why, nxt = _check_chunk(buf, pos, end, scan, keep_messages, parse_chunks)
            if chunk_why is None:
                assert nxt is not None  # invariant of _check_chunk: an undamaged chunk ends at its record end
                scan.good_chunks.append(pos)
                scan.order.append(("chunk", pos))
                last_bad = None
                pos = nxt
                continue
            last_bad = Damage(pos, chunk_why, chunk=True)
            scan.damage.append(last_bad)
            if nxt is None:
                nxt = _resync(buf, pos + 1, end)
                if nxt is None:
                    scan.stopped = f"nothing readable after the damaged chunk at offset {pos}"
                    break
            pos = nxt
            continue
        body = buf[pos + 9 : body_end]
        try:
            if op == OP_MESSAGE_INDEX:
                if last_bad is not None and last_bad.chunk:
                    last_bad.channel_ids.add(struct.unpack_from("<H", body, 0)[0])
                release(buf, pos, body_end)
                pos = body_end
                continue
            if op == OP_SCHEMA:
                sid, s = _schema(body)
                scan.schemas[sid] = s
            elif op == OP_CHANNEL:
                cid, c = _channel(body)
                scan.channels[cid] = c
            elif op == OP_MESSAGE:  # outside chunks (unchunked files): always kept, in file order
                cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", body, 0)
                scan.order.append(("message", len(scan.messages)))
                scan.messages.append((cid, log_time, bytes(body[22:])))
            elif op == OP_DATA_END:
                (crc,) = struct.unpack_from("<I", body, 0)
                if crc:
                    scan.data_crc_ok = crc32_range(buf, 0, pos) == crc
        except (struct.error, UnicodeDecodeError, _Malformed) as exc:
            last_bad = Damage(pos, f"malformed record 0x{op:02x} ({exc})", chunk=False)
            scan.damage.append(last_bad)
            nxt = _resync(buf, pos + 1, end)
            if nxt is None:
                scan.stopped = f"nothing readable after the damage at offset {pos}"
                break
            pos = nxt
            continue
        last_bad = None
        pos = body_end
    scan.bytes_used = pos
    _summary(buf, scan)
    _merge_index(scan)
    return scan


def _merge_index(scan: Scan) -> None:
    """Chunks the summary indexes that the walk did not find intact are damage too."""
    if not scan.summary_ok:
        return
    good = set(scan.good_chunks)
    by_offset = {d.offset: d for d in scan.damage}
    for offset, ids in sorted(scan.summary_chunks.items()):
        if offset in good:
            continue
        d = by_offset.get(offset)
        if d is None:
            d = Damage(offset, "indexed in the summary, but no readable chunk record there", chunk=True)
            scan.damage.append(d)
        d.chunk = True
        d.channel_ids |= ids
    scan.damage.sort(key=lambda d: d.offset)
