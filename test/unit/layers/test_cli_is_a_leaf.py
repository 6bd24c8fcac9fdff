"""Nothing outside the command line imports it: baja_sim.cli parses and prints, the runs are
baja_sim.api's. Checked on the static import graph, and the import-linter contract that
`make lint` runs is checked to name every other top-level module of baja_sim."""

from __future__ import annotations

import configparser
import pkgutil
from pathlib import Path

import grimp

REPO = Path(__file__).resolve().parents[3]


def test_no_module_outside_the_cli_imports_it():
    graph = grimp.build_graph("baja_control", "baja_sim")
    cli = {m for m in graph.modules if m == "baja_sim.cli" or m.startswith("baja_sim.cli.")}
    importers = {imp for m in cli for imp in graph.find_modules_that_directly_import(m)} - cli
    assert not importers, f"outside baja_sim.cli and importing it: {sorted(importers)}"


def test_the_contract_covers_every_other_module_of_baja_sim():
    import baja_sim

    cfg = configparser.ConfigParser()
    cfg.read(REPO / ".importlinter")
    contract = cfg["importlinter:contract:cli-is-a-leaf"]
    sources = set(contract["source_modules"].split())
    assert contract["forbidden_modules"].split() == ["baja_sim.cli"]
    top = {f"baja_sim.{m.name}" for m in pkgutil.iter_modules(baja_sim.__path__)} - {"baja_sim.cli"}
    assert top - sources == set(), f"add to the cli-is-a-leaf contract in .importlinter: {sorted(top - sources)}"
    assert "baja_control" in sources
