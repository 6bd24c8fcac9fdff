"""CSV files of damper test data: header ``time_s,displacement_m,current_a,force_n``, one row
per sample, SI units; lines starting with '#' are comments (synthetic files say so there)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt

from baja_control.errors import FileFormatError, missing_file

COLUMNS = ("time_s", "displacement_m", "current_a", "force_n")


def write_csv(
    path: str | Path,
    time_s: npt.ArrayLike,
    displacement_m: npt.ArrayLike,
    current_a: npt.ArrayLike,
    force_n: npt.ArrayLike,
    comment: str = "",
) -> None:
    data = np.column_stack([np.asarray(a, float) for a in (time_s, displacement_m, current_a, force_n)])
    header = "".join(f"# {line}\n" for line in comment.splitlines()) + ",".join(COLUMNS)
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.9g")


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Columns by name, plus ``line``: the 1-based file line of each row (for messages that
    name the line). FileFormatError for a missing file, a wrong header or unparsable rows
    (value checks such as NaN or non-increasing time are left to fitting.prepare)."""
    from baja_control.infile import read_regular_text

    p = Path(path)
    if not p.exists():
        raise FileFormatError(missing_file("CSV file", p))
    text = read_regular_text(p, origin=str(p), errors="replace")  # no FIFO, device, folder
    numbered = [
        (n, ln) for n, ln in enumerate(text.splitlines(), start=1) if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not numbered:
        raise FileFormatError(f"{p}: empty; expected header {','.join(COLUMNS)}")
    header = tuple(h.strip() for h in numbered[0][1].split(","))
    if header != COLUMNS:
        raise FileFormatError(f"{p} line {numbered[0][0]}: header {','.join(header)!r}; expected {','.join(COLUMNS)!r}")
    rows = []
    for n, ln in numbered[1:]:
        cells = ln.split(",")
        if len(cells) != len(COLUMNS):
            raise FileFormatError(f"{p} line {n}: {len(cells)} values; expected {len(COLUMNS)}")
        try:
            rows.append([float(c) for c in cells])
        except ValueError as exc:
            raise FileFormatError(f"{p} line {n}: unparsable row ({exc}); expected {len(COLUMNS)} numbers") from exc
    data = np.array(rows, dtype=float).reshape(-1, len(COLUMNS))
    out = {name: data[:, j] for j, name in enumerate(COLUMNS)}
    out["line"] = np.array([n for n, _ in numbered[1:]], dtype=np.int64)
    return out
