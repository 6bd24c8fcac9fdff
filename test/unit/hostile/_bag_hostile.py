"""Inputs for the hostile bag / CSV tests: CSV texts in the seed layout, small-chunk CRC bags.

Everything here is written with the sample CSV's header and rows, or with the mcap
library directly (not the project's writer), so the tests also run against a writer
that is being fixed.
"""

from __future__ import annotations

import zlib
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[3]
SAMPLES = REPO / "bags" / "samples"
SAMPLE_CSV = SAMPLES / "synthetic_bump.csv"
SAMPLE_BAG = SAMPLES / "synthetic_bump"
SEED_MAP = REPO / "config" / "channels" / "seed_edaq.yaml"


def sample_table() -> tuple[list[str], list[list[str]]]:
    """Header and data rows (cells as text) of the shipped sample CSV."""
    lines = [ln for ln in SAMPLE_CSV.read_text().splitlines() if ln and not ln.startswith("#")]
    return lines[0].split(","), [ln.split(",") for ln in lines[1:]]


def csv_text(rows: int | None = None, t0: float = 0.0, dt: float = 0.01, edit=None) -> str:
    """The sample's header and cells, ``rows`` rows (the sample's rows repeated), time t0 + k dt.

    ``edit(k, cells)`` may change the cells of row k in place.
    """
    header, data = sample_table()
    n = len(data) if rows is None else rows
    out = [",".join(header)]
    for k in range(n):
        cells = list(data[k % len(data)])
        cells[0] = repr(t0 + k * dt) if (t0 or dt != 0.01) else f"{k * dt:.2f}"
        if edit is not None:
            edit(k, cells)
        out.append(",".join(cells))
    return "\n".join(out) + "\n"


def write_seed_map(path: Path, **changes) -> Path:
    """The seed channel map with top-level keys (or the time unit, ``time_unit=``) changed."""
    body = yaml.safe_load(SEED_MAP.read_text())["channel_map"]
    unit = changes.pop("time_unit", None)
    if unit is not None:
        body["time"] = {**body["time"], "unit": unit}
    body.update(changes)
    path.write_text(yaml.safe_dump({"channel_map": body}, sort_keys=False))
    return path


def small_chunk_bag(dst: Path, chunk_size: int = 32 * 1024, src: Path = SAMPLE_BAG) -> Path:
    """``src``'s messages in a new single-file MCAP (mcap library writer, chunk CRCs on,
    small chunks), no metadata.yaml. Returns the .mcap path."""
    from mcap.reader import make_reader
    from mcap.writer import CompressionType, Writer

    dst.mkdir(parents=True)
    path = dst / f"{dst.name}.mcap"
    with open(next(src.glob("*.mcap")), "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        msgs = [(ch.id, m.log_time, m.publish_time, m.sequence, m.data) for _s, ch, m in reader.iter_messages()]
    with open(path, "wb") as out:
        w = Writer(out, chunk_size=chunk_size, compression=CompressionType.NONE, enable_crcs=True)
        w.start(profile="ros2", library="test")
        for s in summary.schemas.values():
            w.register_schema(s.name, s.encoding, s.data)  # ids 1.. in the same order
        for c in summary.channels.values():
            w.register_channel(c.topic, c.message_encoding, c.schema_id, c.metadata)
        for cid, lt, pt, seq, data in msgs:
            w.add_message(cid, lt, data, pt, seq)
        w.finish()
    return path


def chunk_messages(path: Path) -> list[tuple[int, int, list[bytes]]]:
    """(start, end, [message data]) of each chunk, by a walk of the chunk records (independent of the project)."""
    import struct

    buf = path.read_bytes()
    pos, out = 8, []
    while pos + 9 <= len(buf):
        op, length = struct.unpack_from("<BQ", buf, pos)
        if op == 0x06:
            body = buf[pos + 9 : pos + 9 + length]
            (n,) = struct.unpack_from("<I", body, 28)
            (size,) = struct.unpack_from("<Q", body, 32 + n)
            raw = body[40 + n : 40 + n + size]
            assert zlib.crc32(raw) == struct.unpack_from("<I", body, 24)[0]
            q, datas = 0, []
            while q < len(raw):
                rop, rlen = struct.unpack_from("<BQ", raw, q)
                if rop == 0x05:
                    datas.append(bytes(raw[q + 9 + 22 : q + 9 + rlen]))
                q += 9 + rlen
            out.append((pos, pos + 9 + length, datas))
        if op == 0x02:
            break
        pos += 9 + length
    return out
