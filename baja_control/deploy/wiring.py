"""The CAN wiring table of a DBC file, as docs/hardware.md shows it.

One row per signal: the frame (id, name, sender, period, length; on its first row) and the signal's place and
scaling (start bit and length in the DBC's numbering, byte order, signedness, physical =
raw * scale + offset, range, unit, named values). The document holds the table between
``<!-- dbc-table <path> -->`` and ``<!-- /dbc-table -->``; :func:`update_document` rewrites
every such block from its DBC, and a test checks the document against the DBC, so the two
cannot drift.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, FileFormatError

BLOCK = re.compile(r"(<!-- dbc-table (?P<path>\S+) -->\n)(?P<body>.*?)(<!-- /dbc-table -->)", re.DOTALL)
HEADER = (
    "| id | frame | from | period | bits | signal | byte order | scale, offset | range | unit | values |\n"
    "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
)


def _num(x: Any) -> str:
    if x is None:
        return "-"
    f = float(x)
    return str(int(f)) if f.is_integer() else f"{f:g}"


def load_dbc(path: Path) -> Any:
    import cantools
    from cantools.database.errors import UnsupportedDatabaseFormatError

    from baja_control.infile import require_regular

    if Path(path).exists():  # cantools opens it by name: no FIFO, device, folder
        require_regular(path, origin=f"'{path}': DBC file")
    try:
        return cantools.database.load_file(str(path), database_format="dbc")
    except FileNotFoundError:
        raise ConfigError(f"'{path}': no such DBC file") from None
    except (UnsupportedDatabaseFormatError, OSError, UnicodeDecodeError, ValueError) as exc:
        raise FileFormatError(f"'{path}': not a readable DBC file: {str(exc).splitlines()[0]}") from None


def dbc_table(path: Path) -> str:
    """The Markdown table of every frame and signal of the DBC at ``path``."""
    db = load_dbc(path)
    rows = []
    for msg in sorted(db.messages, key=lambda m: m.frame_id):
        period = f"{msg.cycle_time} ms" if msg.cycle_time else "event"
        ident = f"0x{msg.frame_id:03X}" + (" (ext)" if msg.is_extended_frame else "")
        frame = f"`{msg.name}` ({msg.length} B)"
        sender = ", ".join(msg.senders) or "-"
        for i, sig in enumerate(sorted(msg.signals, key=lambda s: s.start)):
            if i:  # the frame's columns on its first row only
                ident = frame = sender = period = ""
            bits = f"{sig.start}" if sig.length == 1 else f"{sig.start}+{sig.length}"
            order = ("little" if sig.byte_order == "little_endian" else "big") + (", signed" if sig.is_signed else "")
            values = ", ".join(f"{int(k)} {v}" for k, v in sorted(sig.choices.items())) if sig.choices else ""
            rows.append(
                f"| {ident} | {frame} | {sender} | {period} | {bits} | `{sig.name}` | {order} | "
                f"{_num(sig.scale)}, {_num(sig.offset)} | {_num(sig.minimum)}..{_num(sig.maximum)} | "
                f"{sig.unit or ''} | {values} |"
            )
    return HEADER + "\n".join(rows) + "\n"


def pending_note(path: str) -> str:
    return f"(`{path}` is not in this tree yet: `baja-deploy can-table --update docs/hardware.md` fills this in.)\n"


def expected_body(path: str, root: Path) -> str:
    file = root / path
    return dbc_table(file) if file.exists() else pending_note(path)


def update_document(text: str, root: Path) -> str:
    """``text`` with every dbc-table block regenerated from its DBC (paths relative to ``root``)."""
    return BLOCK.sub(lambda m: m.group(1) + expected_body(m.group("path"), root) + m.group(4), text)


def blocks(text: str) -> dict[str, str]:
    """DBC path -> the table body the document holds."""
    return {m.group("path"): m.group("body") for m in BLOCK.finditer(text)}
