"""Rebuild a bag whose writer died or whose file is damaged, from its intact chunks.

The MCAP file is walked record by record (baja_sim.bag.mcap_scan): every chunk
that is whole and intact (sizes, decompression, CRC when non-zero, inner records) is
kept; every damaged chunk or record is reported with its offset and why; after
damage the walk resynchronises at the next consistent chunk, so one damaged length
field does not lose the rest of the file. The messages are written, in file order,
into a NEW bag (baja_sim.bag.new_bag: CRCs, metadata.yaml last), with the
source's OWN schema records copied byte for byte (a bag written with an older
message layout stays that layout, labelled as it was), which rosbags and the mcap
library both open. The original is never touched.

The report says how many messages were kept against the count the file's summary
(or metadata.yaml) claims; ``complete`` is False when anything was lost (a damaged
chunk, a truncated tail, fewer messages than claimed), and the CLI then exits 1.

What reaches the disk before a kill: a writer collects messages in an in-memory
chunk and writes a chunk record only when it is full, followed by its message index
records; so a SIGKILL loses the open chunk and keeps every closed one.
"""

from __future__ import annotations

import mmap
import os
import shutil
from contextlib import contextmanager
from pathlib import Path

from baja_control.errors import FileFormatError
from baja_control.infile import open_regular, require_regular
from baja_sim.bag.integrity import bag_metadata, resolve_files
from baja_sim.bag.mcap_scan import MAGIC, Scan, iter_messages, scan_mcap_buffer


def scan_mcap(path: str | Path, keep_messages: bool = True) -> Scan:
    """The scan of one MCAP file (baja_sim.bag.mcap_scan); ``keep_messages``: the chunks' messages too."""
    with _mapped(Path(path)) as buf:
        return scan_mcap_buffer(buf, keep_messages=keep_messages)


@contextmanager
def _mapped(path: Path):
    if not path.exists():
        raise FileFormatError(f"{path}: missing file; not an MCAP file")
    with open_regular(path, origin=str(path)) as fh:  # a FIFO or a device is refused, not read
        if os.fstat(fh.fileno()).st_size == 0:
            raise FileFormatError(f"{path}: empty file; not an MCAP file")
        with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as buf:
            if buf[: len(MAGIC)] != MAGIC:
                raise FileFormatError(f"{path}: not an MCAP file (no magic bytes at the start)")
            yield buf


def find_mcap(bag: str | Path) -> Path:
    """The bag's one MCAP file: the one its metadata.yaml names (baja_sim.bag.integrity.bag_files,
    the resolver every reader uses), else the one ``*.mcap`` of the folder (metadata.yaml lost)."""
    bag = Path(bag)
    if bag.exists() and not bag.is_dir():
        return require_regular(bag, what="bag")
    try:
        info = bag_metadata(bag)
    except FileFormatError:
        info = None  # an unreadable metadata.yaml: the folder's one .mcap file is recovered
    if info is not None:
        files = [f for f in resolve_files(bag, info.get("relative_file_paths") or []) if f.suffix == ".mcap"]
    if info is None or not any(f.exists() for f in files):  # no metadata.yaml, or it names no file there
        files = sorted(bag.glob("*.mcap")) if bag.is_dir() else []
    if len(files) != 1:
        raise FileFormatError(f"{bag}: expected one .mcap file in the bag directory, found {len(files)}")
    return files[0]


def _metadata_info(bag_dir: Path) -> dict:
    """The source's metadata.yaml (claimed count, type hashes) when it has a readable one."""
    meta = bag_dir / "metadata.yaml"
    try:
        from baja_control.safe_yaml import load_file

        info = load_file(meta, what="bag metadata", error=FileFormatError)["rosbag2_bagfile_information"]
        hashes = {
            (t["topic_metadata"]["name"], t["topic_metadata"]["type"]): str(
                t["topic_metadata"].get("type_description_hash") or ""
            )
            for t in info.get("topics_with_message_count") or []
        }
        return {"message_count": int(info["message_count"]), "hashes": hashes}
    except Exception:
        return {}


def _rihs01(store, topic: str, name: str, encoding: str, data: bytes, hashes: dict) -> str:
    """The type hash for metadata.yaml: the source's, else today's when the definition is today's, else ''."""
    if (topic, name) in hashes:
        return hashes[(topic, name)]
    if name in store.types:
        text, _ = store.generate_msgdef(name, ros_version=2)
        if encoding == "ros2msg" and text.encode() == data:
            return store.hash_rihs01(name)
    return ""


def _offered_qos(text: str) -> list:
    """The offered QoS profiles a source channel's metadata holds (rosbag2's YAML list), when
    they read as rosbag2 version 9 profiles; else none (the recovered messages matter more)."""
    from baja_control.errors import BajaError
    from baja_control.recording.mcap_bag import check_qos
    from baja_control.safe_yaml import load_text

    try:
        profiles = load_text(text, "offered_qos_profiles", error=FileFormatError) if text.strip() else []
        return check_qos("", profiles) if isinstance(profiles, list) else []
    except BajaError:
        return []


def recover(bag: str | Path, out: str | Path | None = None) -> dict:
    """Scan ``bag`` (a bag directory or its .mcap) and write the recovered bag to ``out``."""
    src = find_mcap(bag)
    bag_dir = src.parent if Path(bag).is_file() else Path(bag)
    out = Path(out) if out is not None else bag_dir.with_name(bag_dir.name + "-recovered")
    if out.exists():
        raise FileFormatError(f"--out: '{out}' already exists; expected a new directory")
    with _mapped(src) as buf:
        scan = scan_mcap_buffer(buf, keep_messages=False)  # pass 1: where the intact chunks are
        report = _write(src, bag_dir, out, buf, scan)  # pass 2: their messages, one chunk at a time
    return report


def _write(src: Path, bag_dir: Path, out: Path, buf, scan: Scan) -> dict:
    from baja_control.recording.typestore import typestore
    from baja_sim.bag.new_bag import NewBag

    bad = [
        {"offset": d.offset, "reason": d.reason, "topics": scan.topics(d.channel_ids)} for d in scan.damage if d.chunk
    ]
    records = [{"offset": d.offset, "reason": d.reason} for d in scan.damage if not d.chunk]
    meta = _metadata_info(bag_dir)
    claimed = scan.claimed if scan.claimed is not None else meta.get("message_count")
    store = typestore()
    counts: dict[str, int] = {}
    kept = 0
    with NewBag(out) as bag:
        writer = bag.writer
        conns: dict[int, int] = {}
        for cid, ts, data in iter_messages(buf, scan):
            if cid not in conns:
                if cid not in scan.channels or scan.channels[cid][0] not in scan.schemas:
                    raise FileFormatError(f"{src}: messages on channel id {cid} whose Channel/Schema record was lost")
                sid, topic, _enc, qos = scan.channels[cid]
                name, encoding, schema = scan.schemas[sid]
                conns[cid] = writer.add_topic(
                    topic,
                    name,
                    _offered_qos(qos),
                    schema=(encoding, schema),
                    type_hash=_rihs01(store, topic, name, encoding, schema, meta.get("hashes", {})),
                )
                counts[topic] = 0
            writer.write(conns[cid], ts, data)
            counts[scan.channels[cid][1]] += 1
            kept += 1
        if kept == 0:  # leaving the block removes the empty partial bag
            first = (bad or records or [{"offset": None, "reason": scan.stopped or "empty file"}])[0]
            raise FileFormatError(
                f"{src}: no complete chunk with messages intact ({len(bad)} damaged chunks; first: "
                f"offset {first['offset']}: {first['reason']}); nothing to recover"
            )
        if (bag_dir / "run").is_dir():
            shutil.copytree(bag_dir / "run", bag.folder / "run", symlinks=True)
        bag.commit()
    lost = None if claimed is None else max(claimed - kept, 0)
    discarded = scan.bytes_total - scan.bytes_used
    complete = (
        not bad
        and not records
        and discarded == 0
        and (claimed is None or kept >= claimed)
        and scan.data_crc_ok is not False
    )
    return {
        "source": str(src),
        "bag": str(out),
        "complete": complete,
        "had_footer": scan.has_footer,
        "complete_chunks": len(scan.good_chunks),
        "bad_chunks": bad,
        "damaged_records": records,
        "messages": kept,
        "messages_claimed": claimed,
        "messages_lost": lost,
        "topics": counts,
        "data_section_crc_ok": scan.data_crc_ok,
        "summary_ok": scan.summary_ok,  # None: no summary section (a writer killed before its footer)
        "summary_damage": scan.summary_why,
        "bytes_in_file": scan.bytes_total,
        "bytes_discarded": discarded,
        "stopped_at": scan.stopped,
    }
