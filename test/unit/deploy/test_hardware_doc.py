"""docs/hardware.md cannot drift from the code: the CAN tables are the DBCs', and every
diagnostic the car-side nodes emit (status name, message, state, fault, value key) is
explained there."""

from __future__ import annotations

import ast
from pathlib import Path

from baja_control.deploy.wiring import blocks, dbc_table, expected_body, pending_note

REPO = Path(__file__).resolve().parents[3]
DOC = REPO / "docs" / "hardware.md"
NODES = REPO / "baja_control" / "nodes"
DRIVER_CORE = REPO / "baja_control" / "drivers" / "damper_can.py"
DAQ_CORE = REPO / "baja_control" / "drivers" / "daq_decoder.py"


def doc_text() -> str:
    return DOC.read_text(encoding="utf-8")


def test_every_dbc_has_its_table_and_it_matches() -> None:
    held = blocks(doc_text())
    for dbc in sorted((REPO / "config" / "can").glob("*.dbc")):
        rel = str(dbc.relative_to(REPO))
        assert rel in held, (
            f"docs/hardware.md has no table for {rel}: add <!-- dbc-table {rel} --> "
            "<!-- /dbc-table --> and run `baja-deploy can-table --update docs/hardware.md`"
        )
    for rel, body in held.items():
        assert body == expected_body(rel, REPO), (
            f"docs/hardware.md: the table of {rel} differs from the DBC; "
            "run `baja-deploy can-table --update docs/hardware.md`"
        )


def test_the_table_is_the_dbcs() -> None:
    # Independent of the generator's layout: every frame id and signal of the DBC is in it,
    # each signal with its scale and unit.
    import cantools

    dbc = REPO / "config" / "can" / "damper_driver.dbc"
    table = dbc_table(dbc)
    rows = {line.split("|")[6].strip().strip("`"): line for line in table.splitlines()[2:]}
    for msg in cantools.database.load_file(str(dbc)).messages:
        assert f"0x{msg.frame_id:03X}" in table and f"{msg.cycle_time} ms" in table
        for sig in msg.signals:
            row = rows[sig.name]
            assert f"| {sig.unit or ''} |" in row and f"{sig.scale:g}, {sig.offset:g}" in row, row
    assert pending_note("config/can/x.dbc") == expected_body("config/can/x.dbc", REPO)


def _strings(node: ast.AST) -> list[str]:
    """String constants and the constant parts of f-strings under ``node``."""
    return [n.value for n in ast.walk(node) if isinstance(n, ast.Constant) and isinstance(n.value, str)]


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"))


def status_names() -> list[str]:
    """The '<part>' of each `diagnostic_array(stamp, f"{node}: <part>", ...)` in the nodes."""
    names = []
    for path in sorted(NODES.glob("*.py")):
        for call in ast.walk(_tree(path)):
            if isinstance(call, ast.Call) and getattr(call.func, "id", "") == "diagnostic_array":
                names += [s for s in _strings(call.args[1]) if s.strip()]
    return names


def diagnostic_value_keys() -> set[str]:
    keys: set[str] = set()
    for path in sorted(NODES.glob("*.py")):
        for fn in ast.walk(_tree(path)):
            if isinstance(fn, ast.FunctionDef) and fn.name == "_diagnostics_message":
                for n in ast.walk(fn):
                    if isinstance(n, ast.Dict):
                        keys |= {k.value for k in n.keys if isinstance(k, ast.Constant)}
                    if (
                        isinstance(n, ast.Subscript)
                        and isinstance(n.ctx, ast.Store)
                        and isinstance(n.slice, ast.Constant)
                    ):
                        keys.add(n.slice.value)
    # the driver and the sensor bridge add their counters (vars(counters))
    for core, name in ((DRIVER_CORE, "DriverCounters"), (DAQ_CORE, "DaqCounters")):
        for cls in ast.walk(_tree(core)):
            if isinstance(cls, ast.ClassDef) and cls.name == name:
                keys |= {
                    s.target.id for s in cls.body if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)
                }
    return keys


def test_the_scan_finds_the_known_diagnostics() -> None:
    assert {": dampers", ": CAN board"} <= set(status_names())
    assert {"failsafe_entries", "state", "lost_frames"} <= diagnostic_value_keys()


def test_every_status_name_and_value_is_explained() -> None:
    text = doc_text()
    for part in status_names():
        assert any(
            f"`{node}{part}`" in text for node in ("damper_controller", "damper_driver", "daq_bridge", "recorder")
        ), part
    missing = sorted(k for k in diagnostic_value_keys() if f"`{k}`" not in text)
    assert not missing, f"docs/hardware.md section 4 does not explain the diagnostic values {missing}"


def test_every_controller_message_and_driver_state_and_fault_is_explained() -> None:
    text = doc_text()
    tree = _tree(NODES / "damper_controller.py")
    (names,) = [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "STATE_NAMES" for t in n.targets)
    ]
    assert isinstance(names, ast.Dict)
    for message in _strings(names):
        assert f"`{message}`" in text, message
    core = _tree(DRIVER_CORE)
    (states,) = [c for c in ast.walk(core) if isinstance(c, ast.ClassDef) and c.name == "DriverState"]
    members = [s.targets[0].id for s in states.body if isinstance(s, ast.Assign)]
    assert len(members) >= 6
    for member in members:
        assert f"`{member}`" in text, member
    (faults,) = [f for f in ast.walk(core) if isinstance(f, ast.FunctionDef) and f.name == "board_faults"]
    body = faults.body[1:] if ast.get_docstring(faults) else faults.body
    phrases = [s for stmt in body for s in _strings(stmt) if s[:1].isalpha()]
    assert len(phrases) >= 7
    for phrase in phrases:
        assert phrase in " ".join(text.split()), phrase
    for reason in ("waiting for the first current command", "OK: commanding the board", "recovering from"):
        assert reason in text


def test_the_guide_has_the_bring_up_sections_and_links() -> None:
    text = doc_text()
    for heading in (
        "## 1. Install",
        "## 2. Wiring",
        "## 3. The order of checks",
        "## 4. What each diagnostic",
        "## 6. Real time",
    ):
        assert heading in text
    order = [
        text.index(s) for s in ("**Board heartbeat.**", "**Sensor rates.**", "**0 A dry run.**", "**Low-gain run.**")
    ]
    assert order == sorted(order)
    assert "(hil.md)" in text and "config/can/daq_logger.dbc" in text
    assert "p99 1.5-1.6 ms" in text  # the measured budget stays
