"""Checks every reader of a bag runs first: the files it names are regular files in the bag
folder (one resolver, :func:`bag_files`), its MCAP chunks are intact (CRCs, sizes, record
structure, decompressed sizes as stated) and so is its summary section (footer, CRC).

:func:`check_bag` raises a one-line error naming the bag, the file, the offset of the
first damaged chunk or record and the topics of that chunk when known (DataError for a CRC mismatch, FileFormatError
for a broken record structure); a truncated
file (a writer killed before its footer) is left to the reader, which reports it.
"""

from __future__ import annotations

import mmap
import os
from pathlib import Path, PurePosixPath

from baja_control.errors import DataError, FileFormatError, brief
from baja_control.infile import open_regular, require_regular


def bag_files(bag: str | Path) -> tuple[str, list[Path]] | None:
    """(storage identifier, files) from the bag's metadata.yaml: the one resolver of a bag's
    files that every reader uses (the integrity check, the validation and controller replays,
    ``bag recover``), so all of them read the same bytes. None when there is no metadata.yaml
    (the reader reports that).

    A name is a file in the bag folder: ``<bag>/<name>``, as rosbags opens it (it keeps only the
    last part of each name). A leading folder equal to the bag's own name (older rosbag2 wrote
    ``<bag>/<bag>_0.db3``) is the same file; any other folder, ``..``, an absolute path or a
    symlink resolving outside the bag folder is refused, and so is a name that is not a regular
    file (a FIFO would block the reader, a device never ends)."""
    bag = Path(bag)
    info = bag_metadata(bag)
    if info is None:
        return None
    return str(info.get("storage_identifier", "")), resolve_files(bag, info.get("relative_file_paths") or [])


def bag_metadata(bag: Path) -> dict | None:
    """The ``rosbag2_bagfile_information`` mapping of the bag folder's metadata.yaml; None without one."""
    meta = bag / "metadata.yaml"
    if not bag.is_dir() or not meta.exists():
        return None
    from baja_control.safe_yaml import load_file

    body = load_file(meta, what="bag metadata", error=FileFormatError, origin=str(meta))
    info = body.get("rosbag2_bagfile_information") if isinstance(body, dict) else None
    if not isinstance(info, dict):
        raise FileFormatError(f"{meta}: no 'rosbag2_bagfile_information' mapping; not a rosbag2 bag")
    return info


def resolve_files(bag: Path, names: object) -> list[Path]:
    """The files ``names`` (metadata.yaml's ``relative_file_paths``) mean in the bag folder ``bag``;
    the rules of :func:`bag_files`."""
    meta = bag / "metadata.yaml"
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise FileFormatError(f"{meta}: 'relative_file_paths' is {brief(names)}; expected a list of file names")
    root = bag.resolve()
    files = []
    for name in names:
        pure = PurePosixPath(name)
        folders = [p for p in pure.parts[:-1] if p != "."]
        if pure.is_absolute() or ".." in pure.parts:
            raise FileFormatError(
                f"{meta}: relative_file_paths names {brief(name)}, outside the bag folder; refused "
                f"(expected a file name in '{bag}')"
            )
        if folders and folders != [bag.name]:
            raise FileFormatError(
                f"{meta}: relative_file_paths names {brief(name)}, a file in a sub-folder; refused "
                f"(readers open '{bag / pure.name}': expected a file name in the bag folder)"
            )
        path = bag / pure.name
        target = path.resolve()
        if target != root and root not in target.parents:
            raise FileFormatError(
                f"{meta}: relative_file_paths names {brief(name)}, which resolves to '{target}', "
                f"outside the bag folder; refused"
            )
        if path.exists():  # a missing file: the reader says so
            require_regular(path, origin=f"{bag}: {pure.name}")
        files.append(path)
    return files


def check_mcap(path: Path, bag: Path | None = None) -> None:
    """Raise DataError at the first damaged chunk or record of the MCAP file ``path``, or when its
    summary section (footer, summary CRC, summary records) is damaged."""
    from baja_sim.bag.mcap_scan import MAGIC, scan_mcap_buffer

    label = f"{bag}: {path.name}" if bag is not None else str(path)
    if not path.exists():
        return  # missing: the reader says so
    with open_regular(path, origin=label) as fh:
        if os.fstat(fh.fileno()).st_size == 0:
            return  # empty: the reader says so
        with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as buf:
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
    if scan.summary_ok is False:  # the chunks are intact: a new summary can be written from them
        raise DataError(
            f"{label}: {scan.summary_why}; the bag's index (schemas, channels, chunk index, counts) "
            f"is damaged, its chunks are intact: 'baja bag recover' rebuilds the index from them"
        )


def check_bag(bag: str | Path) -> None:
    """Both checks of the module docstring for a bag folder (or a single .mcap file)."""
    bag = Path(bag)
    if bag.exists() and not bag.is_dir():
        check_mcap(require_regular(bag, what="bag"))
        return
    found = bag_files(bag)
    if found is None:
        return
    storage, files = found
    if storage == "mcap" or any(f.suffix == ".mcap" for f in files):
        for f in files:
            check_mcap(f, bag)
