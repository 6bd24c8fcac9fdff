"""The memory a run may take, and the refusal of one that would take more.

Every duration, rate and grid a user gives (``--duration-s``, a record's sample rate, a sweep's
batch) sets the size of arrays allocated up front. A run whose arrays would not fit is refused
before anything is allocated, with the figure: what the request needs, what a default run
needs, and the longest that fits, e.g.

    ride: duration_s = 1e+09 s needs 2.8 TB of memory (20 s needs 55 MB); the budget is
    12 GB (half of this machine's 24 GB): expected duration_s <= 8.7e+03 s

The budget is :data:`BUDGET_FRACTION` of the physical memory (the rest stays for the operating
system, numba's compiler and the other processes of a desk machine); ``BAJA_MEMORY_BUDGET_BYTES``
sets it explicitly (tests, a machine shared with other jobs). The callers derive the bytes per
sample from the arrays they allocate (:mod:`baja_sim.api`).
"""

from __future__ import annotations

import math
import os

from baja_control.errors import ConfigError

#: Share of the physical memory one run may take: half, the other half for the operating
#: system, numba's compiler and what else runs on the desk machine.
BUDGET_FRACTION = 0.5
#: Environment variable that sets the budget [bytes] instead (a positive integer).
BUDGET_ENV = "BAJA_MEMORY_BUDGET_BYTES"


def physical_memory_bytes() -> int:
    """The machine's physical memory [bytes] (``sysconf``); 8 GiB where it cannot be read."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return 8 << 30


def budget_bytes() -> tuple[int, str]:
    """(budget [bytes], where it comes from, for messages)."""
    text = os.environ.get(BUDGET_ENV, "").strip()
    if text:
        try:
            value = int(text)
        except ValueError:
            value = 0
        if value <= 0:
            raise ConfigError(f"{BUDGET_ENV} = {text[:40]!r}; expected a positive number of bytes")
        return value, f"set by {BUDGET_ENV}"
    phys = physical_memory_bytes()
    return int(phys * BUDGET_FRACTION), f"{BUDGET_FRACTION:.0%} of this machine's {human_bytes(phys)}"


def human_bytes(n: float) -> str:
    """``n`` bytes in decimal units with two significant digits: ``0.4 GB``, ``2.5 TB``."""
    if not math.isfinite(n):
        return "an unbounded amount"
    for unit, scale in (("EB", 1e18), ("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= 0.1 * scale:
            return f"{n / scale:.2g} {unit}"
    return f"{n:.0f} B"


def fmt(x: float) -> str:
    """A number for a message: four significant digits, never 300 of them."""
    return f"{x:.4g}"


def require_fits(
    what: str,
    name: str,
    value: float,
    unit: str,
    bytes_per_unit: float,
    fixed_bytes: float = 0.0,
    reference: float | None = None,
) -> float:
    """Refuse (ConfigError) a request of ``value`` [unit] whose arrays need more than the budget.

    ``bytes_per_unit``: the bytes the run allocates per unit of ``name`` (per second of a
    duration, per sample of a grid); ``fixed_bytes`` what it needs whatever the value;
    ``reference``: a typical value quoted beside it. Returns the bytes needed.
    """
    need = fixed_bytes + bytes_per_unit * value if math.isfinite(value) else math.inf
    budget, origin = budget_bytes()
    if need <= budget:
        return need
    most = max(0.0, (budget - fixed_bytes) / bytes_per_unit) if bytes_per_unit > 0 else math.inf
    ref = ""
    if reference is not None:
        ref = f" ({fmt(reference)} {unit} needs {human_bytes(fixed_bytes + bytes_per_unit * reference)})"
    raise ConfigError(
        f"{what}: {name} = {fmt(value)} {unit} needs {human_bytes(need)} of memory{ref}; the budget is "
        f"{human_bytes(budget)} ({origin}): expected {name} <= {fmt(most)} {unit}"
    )
