"""The last line of ``baja hil`` and ``baja replay --mode controller``: PASS or FAIL and why.

Each verdict is the same test the command's exit code comes from (0 PASS, 1 FAIL), so the
line and the code can never disagree. In text mode the line ends stdout; with ``--json`` it
goes to stderr, so the JSON a script parses is unchanged.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Any

from baja_sim.cli.summary_text import number


def hil_verdict(result: Mapping[str, Any], clean: bool) -> tuple[bool, str]:
    """(passed, reason) of a HIL run: samples reached the board, its currents within the
    current tolerance of the offline chain, and on a ``clean`` drive (no ``--stop-after``) no
    fail-safe command."""
    samples = int(result.get("samples") or 0)
    diff, tol = result.get("max_current_diff_a"), result.get("current_tolerance_a")
    failsafe = int(result.get("failsafe_commands") or 0)
    if samples <= 0:
        return False, "no sample of the drive reached the board"
    if diff is None:
        return False, f"{samples} samples, but no board current to compare with the offline chain"
    if tol is None or diff > tol:
        return False, (
            f"the board's currents differ from the offline chain by up to {number(diff)} A "
            f"(tolerance {'-' if tol is None else number(tol)} A)"
        )
    if clean and failsafe > 0:
        return False, f"{failsafe} fail-safe commands on a drive without an interruption"
    reason = (
        f"{samples} samples; board currents within {number(diff)} A of the offline chain (tolerance {number(tol)} A)"
    )
    if clean:
        return True, reason + "; no fail-safe command"
    after = result.get("failsafe_after_stop_ms")
    reached = "not reached the board" if after is None else f"reached the board {number(after)} ms after the stop"
    return True, f"{reason}; the fail-safe {reached}"


def replay_verdict(result: Mapping[str, Any], allow_incomplete: bool) -> tuple[bool, str]:
    """(passed, reason) of a controller replay: the replayed commands reproduce the recorded
    ones within the tolerances (a bag without recorded commands has nothing to regress: PASS on
    the commands replayed); ``allow_incomplete`` accepts a difference (the bag lost samples)."""
    reg = result.get("regression")
    commands = (result.get("commanded") or {}).get("commands", 0)
    if reg is None:
        return True, f"{commands} commands replayed; the bag holds no recorded commands to compare with"
    parts = []
    for key, unit, tol in (("current", "A", "tolerance_a"), ("force_demand", "N", "tolerance_n")):
        entry = reg.get(key) or {}
        if not entry.get("common"):
            parts.append(f"{key}: no stamp in both bags")
        else:
            parts.append(f"{key} max diff {number(entry['max_abs_diff'])} {unit} (tolerance {number(reg[tol])} {unit})")
    figures = "; ".join(parts)
    if reg.get("reproduced"):
        return True, f"the replayed commands reproduce the recorded ones: {figures}"
    if allow_incomplete:
        return True, f"accepted with --allow-incomplete, the replayed commands differ: {figures}"
    return False, f"the replayed commands differ from the recorded ones: {figures}"


def print_verdict(passed: bool, reason: str, as_json: bool) -> int:
    """Print ``PASS: reason`` / ``FAIL: reason`` (stdout, or stderr with ``--json``); the exit code."""
    print(f"{'PASS' if passed else 'FAIL'}: {reason}", file=sys.stderr if as_json else sys.stdout)
    return 0 if passed else 1
