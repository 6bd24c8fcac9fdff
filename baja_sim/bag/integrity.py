"""Checks every reader of a bag runs first: the files it names stay inside the bag folder,
and its MCAP chunks are intact (CRCs, sizes, record structure).

:func:`check_bag` raises a one-line error naming the bag, the file, the offset of the
first damaged chunk or record and the topics of that chunk when known (DataError for a CRC mismatch, FileFormatError
for a broken record structure); a truncated
file (a writer killed before its footer) is left to the reader, which reports it.
"""

from __future__ import annotations

import mmap
from pathlib import Path

from baja_control.errors import DataError, FileFormatError


def bag_files(bag: str | Path) -> tuple[str, list[Path]] | None:
    """(storage identifier, files) from the bag's metadata.yaml, each checked to resolve
    inside the bag folder (``..``, absolute paths and symlinks pointing out are refused);
    None when there is no metadata.yaml (the reader reports that)."""
    bag = Path(bag)
    meta = bag / "metadata.yaml"
    if not bag.is_dir() or not meta.is_file():
        return None
    from baja_control.safe_yaml import load_file

    body = load_file(meta, what="bag metadata", error=FileFormatError, origin=str(meta))
    info = body.get("rosbag2_bagfile_information") if isinstance(body, dict) else None
    if not isinstance(info, dict):
        raise FileFormatError(f"{meta}: no 'rosbag2_bagfile_information' mapping; not a rosbag2 bag")
    names = info.get("relative_file_paths") or []
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise FileFormatError(f"{meta}: 'relative_file_paths' is {names!r}; expected a list of file names")
    root = bag.resolve()
    files = []
    for name in names:
        target = (bag / name).resolve()
        if target != root and root not in target.parents:
            raise FileFormatError(
                f"{meta}: relative_file_paths names '{name}', which resolves to '{target}', "
                f"outside the bag folder; refused"
            )
        files.append(target)
    return str(info.get("storage_identifier", "")), files


def check_mcap(path: Path, bag: Path | None = None) -> None:
    """Raise DataError at the first damaged chunk or record of the MCAP file ``path``."""
    from baja_sim.bag.mcap_scan import MAGIC, scan_mcap_buffer

    label = f"{bag}: {path.name}" if bag is not None else str(path)
    if not path.is_file() or path.stat().st_size == 0:
        return  # missing / empty: the reader says so
    with open(path, "rb") as fh, mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as buf:
        if buf[: len(MAGIC)] != MAGIC:
            return  # not MCAP: the reader says so
        scan = scan_mcap_buffer(buf, keep_messages=False, parse_chunks=False)
    if scan.damage:
        d = scan.damage[0]
        topics = scan.topics(d.channel_ids)
        what = "chunk" if d.chunk else "record"
        more = f"; {len(scan.damage) - 1} more damaged chunks/records" if len(scan.damage) > 1 else ""
        error = DataError if d.reason.startswith("CRC") else FileFormatError  # flipped bits vs broken structure
        raise error(
            f"{label}: {what} at offset {d.offset}: {d.reason}"
            f"{' (topics ' + ', '.join(topics) + ')' if topics else ''}{more}; the bag is damaged: "
            f"'baja bag recover' copies its intact chunks into a new bag"
        )
    if scan.data_crc_ok is False:
        raise DataError(
            f"{label}: data section CRC mismatch (damage outside the chunks' own CRCs: an index or "
            f"header record); the bag is damaged: 'baja bag recover' rebuilds it"
        )


def check_bag(bag: str | Path) -> None:
    """Both checks of the module docstring for a bag folder (or a single .mcap file)."""
    bag = Path(bag)
    if bag.is_file():
        check_mcap(bag)
        return
    found = bag_files(bag)
    if found is None:
        return
    storage, files = found
    if storage == "mcap" or any(f.suffix == ".mcap" for f in files):
        for f in files:
            check_mcap(f, bag)
