"""``baja comfort``: frequency-weighted RMS, VDV and crest factor of a measured acceleration record."""

from __future__ import annotations

import argparse
import os
from typing import Any

from baja_sim.cli.output import add_json_flag, emit

HEADER = ("time_s", "accel_ms2")


def register(sub: Any) -> None:
    parser = sub.add_parser("comfort", help="ISO 2631-1 / BS 6841 weighted RMS, VDV and crest factor of a CSV record")
    parser.add_argument("file", metavar="FILE.csv", help="CSV with header 'time_s,accel_ms2' [s, m/s^2]")
    parser.add_argument(
        "--weighting",
        default="Wb",
        choices=("Wb", "Wc", "Wd", "We", "Wf", "Wk"),
        help="frequency weighting (default Wb, BS 6841 vertical as in the seed)",
    )
    parser.add_argument(
        "--method",
        default="fft",
        choices=("fft", "iir"),
        help="exact analog response via FFT (default) or causal pre-warped IIR",
    )
    add_json_flag(parser)
    parser.set_defaults(func=run)


def read_record(path: str):
    """(time_s, accel_ms2, file line of each row) arrays from a two-column CSV; FileFormatError
    naming file and line."""
    import csv

    import numpy as np

    from baja_control.errors import FileFormatError
    from baja_control.infile import require_regular

    if os.path.exists(path):  # no FIFO, device or folder
        require_regular(path, origin=path)
    try:
        handle = open(path, newline="", encoding="utf-8")
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot read: {exc.strerror}") from None
    with handle:
        rows = csv.reader(handle)
        try:
            header = next(rows)
        except StopIteration:
            raise FileFormatError(f"{path}: empty file; expected header {','.join(HEADER)}") from None
        except (csv.Error, UnicodeDecodeError) as exc:
            raise FileFormatError(f"{path}:1: not a CSV file ({exc})") from None
        names = [h.strip() for h in header]
        if names[:2] != list(HEADER) or len(names) != 2:
            raise FileFormatError(f"{path}:1: header {','.join(names)!r}; expected exactly {','.join(HEADER)!r}")
        t: list[float] = []
        a: list[float] = []
        lines: list[int] = []
        try:
            for row in rows:
                line = rows.line_num
                if not row or all(not c.strip() for c in row):
                    continue
                if len(row) != 2:
                    raise FileFormatError(f"{path}:{line}: {len(row)} columns; expected 2 (time_s, accel_ms2)")
                try:
                    t.append(float(row[0]))
                    a.append(float(row[1]))
                    lines.append(line)
                except ValueError:
                    raise FileFormatError(f"{path}:{line}: {row!r} is not two numbers") from None
        except (csv.Error, UnicodeDecodeError) as exc:
            raise FileFormatError(f"{path}: not a CSV file ({exc})") from None
    if len(t) < 4:
        raise FileFormatError(f"{path}: {len(t)} data rows; expected at least 4")
    return np.asarray(t), np.asarray(a), np.asarray(lines)


#: Largest accepted deviation of a sample period from the record's median period, as a fraction
#: of it: logger stamps jitter by a few per cent; the record is resampled onto the median rate
#: by linear interpolation, which beyond this smears the signal (a period 1.25 T apart is
#: already a quarter sample) and a lost sample (a period 2 T) would be interpolated over.
PERIOD_JITTER = 0.25


def check_sampling(path: str, t, lines) -> None:
    """FileFormatError naming the line where a period leaves median(dt) x (1 +- PERIOD_JITTER)."""
    import numpy as np

    from baja_control.errors import FileFormatError

    dt = np.diff(t)
    if dt.size == 0 or np.any(dt <= 0):
        return  # the weighting names time that does not increase
    median = float(np.median(dt))
    off = np.abs(dt - median) / median
    k = int(np.argmax(off))
    if off[k] > PERIOD_JITTER:
        raise FileFormatError(
            f"{path}:{int(lines[k + 1])}: sample period {dt[k]:.4g} s ({t[k]:.10g} -> {t[k + 1]:.10g} s) is "
            f"{100 * off[k]:.3g} % off the record's median {median:.4g} s; expected within {100 * PERIOD_JITTER:g} % "
            "(regular sampling with jitter; a gap, a lost sample or irregular sampling is not a comfort record)"
        )


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from baja_control.errors import DataError, FileFormatError
    from baja_sim.metrics.comfort import comfort_summary

    t, a, lines = read_record(args.file)
    check_sampling(args.file, t, lines)
    try:
        summary = comfort_summary(a, args.weighting, time_s=t, method=args.method)
    except DataError as exc:
        raise FileFormatError(f"{args.file}: {exc}") from None
    dt = np.diff(t)
    result = summary.as_dict()
    result["sample_rate_hz"] = result.pop("fs_hz")  # the key every command uses for a sample rate
    result.update(
        {
            "samples": int(t.size),
            "uniform_time_stamps": bool(np.ptp(dt) <= 1e-6 * np.median(dt)),
            "method": args.method,
            "file": args.file,
        }
    )
    emit(result, args.json)
    return 0
