"""Printing results: JSON (``--json``) or the text of :mod:`baja_sim.cli.summary_text`."""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from typing import Any, TextIO

from baja_sim.json_data import to_jsonable


def emit(
    result: Mapping[str, Any] | Sequence[Any],
    as_json: bool,
    out: TextIO | None = None,
    title: str | None = None,
    notes: Mapping[str, str] | None = None,
) -> None:
    """Print ``result`` as JSON, or as text a person reads (:func:`summary_text.format_summary`:
    significant digits, units, corner labels, sub-tables; ``title`` first and ``notes`` beside
    their keys). The JSON is the result as it is: ``title`` and ``notes`` are text only."""
    out = out or sys.stdout
    data = to_jsonable(result)
    if as_json:
        json.dump(data, out, indent=2)
        out.write("\n")
        return
    from baja_sim.cli.summary_text import format_summary

    out.write(format_summary(data, title=title, notes=notes))


def add_json_flag(parser: Any) -> None:
    """``--json``, and ``--quiet`` (no notices or progress) unless the command has its own."""
    parser.add_argument("--json", action="store_true", help="print machine-readable JSON")
    add_quiet_flag(parser)


def add_quiet_flag(parser: Any) -> None:
    """``--quiet``: no notices (kernel compilation) and no progress on stderr; errors and
    results are still printed. Added once per parser."""
    if "--quiet" not in parser._option_string_actions:
        parser.add_argument(
            "--quiet", action="store_true", help="no notices or progress on stderr (errors and results still print)"
        )
