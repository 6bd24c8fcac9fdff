"""``baja list roads|laws|scenarios|models``: the choices the commands take, each with what it is."""

from __future__ import annotations

import argparse
from typing import Any

from baja_sim.catalogue import CATALOGUE
from baja_sim.cli.output import add_json_flag, emit


def register(sub: Any) -> None:
    p = sub.add_parser("list", help="list the control laws, scenarios, roads or damper models, each with what it is")
    p.add_argument("kind", choices=tuple(CATALOGUE), help="what to list")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    entries = CATALOGUE[args.kind]
    if args.json:
        emit([{"name": e.name, "description": e.text} for e in entries], True)
        return 0
    width = max(len(e.name) for e in entries)
    for e in entries:
        print(f"{e.name:<{width}}  {e.text}")
    if args.kind == "roads":
        from baja_sim.road.spec import ROAD_SPECS

        print("\nroad spec: NAME[:OPTION,...]; forms:")
        for form in ROAD_SPECS:
            print(f"  {form}")
    return 0
