"""Production code never imports the test helpers (baja_sim.testing), and the car side draws
nothing: checked on the static import graph, and the import-linter contracts that `make lint`
runs are checked to name every top-level module of baja_sim but the helpers themselves."""

from __future__ import annotations

import configparser
import pkgutil
from pathlib import Path

import grimp

REPO = Path(__file__).resolve().parents[3]
TESTING = "baja_sim.testing"


def _contract(name: str) -> configparser.SectionProxy:
    cfg = configparser.ConfigParser()
    cfg.read(REPO / ".importlinter")
    return cfg[f"importlinter:contract:{name}"]


def test_no_production_module_imports_the_test_helpers() -> None:
    graph = grimp.build_graph("baja_control", "baja_sim")
    helpers = {m for m in graph.modules if m == TESTING or m.startswith(TESTING + ".")}
    importers = {imp for m in helpers for imp in graph.find_modules_that_directly_import(m)} - helpers
    assert not importers, f"production modules importing {TESTING}: {sorted(importers)}"


def test_the_contract_covers_every_production_module() -> None:
    import baja_sim

    contract = _contract("production-not-testing")
    sources = set(contract["source_modules"].split())
    assert contract["forbidden_modules"].split() == [TESTING]
    top = {f"baja_sim.{m.name}" for m in pkgutil.iter_modules(baja_sim.__path__)} - {TESTING}
    assert top - sources == set(), (
        f"add to the production-not-testing contract in .importlinter: {sorted(top - sources)}"
    )
    assert "baja_control" in sources


def test_the_car_side_imports_no_plotting_library() -> None:
    contract = _contract("car-side-draws-nothing")
    assert contract["source_modules"].split() == ["baja_control"]
    assert "matplotlib" in contract["forbidden_modules"].split()
    graph = grimp.build_graph("baja_control", include_external_packages=True)
    assert "matplotlib" not in graph.modules or not graph.find_modules_that_directly_import("matplotlib")
