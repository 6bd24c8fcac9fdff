"""Printing results: JSON (``--json``) or aligned human-readable text."""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from typing import Any, TextIO

from baja_sim.json_data import to_jsonable


def emit(result: Mapping[str, Any] | Sequence[Any], as_json: bool, out: TextIO | None = None) -> None:
    """Print ``result`` as JSON or as ``key: value`` lines."""
    out = out or sys.stdout
    data = to_jsonable(result)
    if as_json:
        json.dump(data, out, indent=2)
        out.write("\n")
        return
    if isinstance(data, Mapping):
        width = max((len(k) for k in data), default=0)
        for key, value in data.items():
            out.write(f"{key:<{width}}  {value}\n")
    else:
        for row in data:
            out.write(f"{row}\n")


def add_json_flag(parser: Any) -> None:
    parser.add_argument("--json", action="store_true", help="print machine-readable JSON")
