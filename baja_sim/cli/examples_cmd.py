"""``baja examples DIR``: the SYNTHETIC inputs the README's examples read (:mod:`baja_sim.examples`)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    p = sub.add_parser(
        "examples",
        help="write SYNTHETIC example inputs into DIR: run.csv, test.csv (damper fit), drive.csv (bag import), "
        "runs/*.csv (identify inertia)",
    )
    p.add_argument("directory", metavar="DIR", help="where to write them (files it did not write are never replaced)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from baja_sim.examples import write_examples

    say = None if args.quiet else (lambda s: print(f"baja examples: {s}", file=sys.stderr, flush=True))
    files = [str(f) for f in write_examples(args.directory, progress=say)]
    emit({"files": files, "synthetic": True}, args.json)
    return 0
