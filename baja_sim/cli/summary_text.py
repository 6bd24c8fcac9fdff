"""The text form of every ``baja`` summary: the figures a person reads, from the same dict
``--json`` prints.

One formatter for every command, so that every summary reads alike:

- numbers to :data:`SIGNIFICANT` significant digits (no 16-digit floats, no exponent between
  1e-4 and 1e6);
- every figure with its unit, found from the key: :data:`KEY_UNITS` for the keys without a
  unit suffix (``weighted_rms_wb`` [m/s^2], ``vdv_wb`` [m/s^1.75], ...), else the key's suffix
  in :data:`SUFFIX_UNITS` (``_m`` m, ``_mps2`` m/s^2, ``_deg_s`` deg/s, ``_a`` A, ``_n`` N, ...);
- a list of four figures is one per corner, labelled FL / FR / RL / RR (REP-103 corner order of
  every per-wheel output); a ``*_axle`` pair is front / rear;
- a nested mapping is an indented sub-table; a list of mappings (or a mapping of mappings) with
  plain values is a table with a header row, units in brackets;
- integer control-mode codes (``mode 1/strategy 0``) are shown by their names;
- the files read (``config``) and written (``plots``, ``out``, ...) are listed at the end as
  ``read`` and ``wrote``.

Never a Python dict or list repr. The JSON form (:func:`baja_sim.cli.output.emit` with
``--json``) is not touched by any of this: scripts keep parsing the same keys and values.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

#: Significant digits of every printed figure (the demo's Wb 2.047 has four).
SIGNIFICANT = 4

#: Unit of a key by its suffix, longest suffix first (so ``_deg_s`` wins over ``_s``).
SUFFIX_UNITS: tuple[tuple[str, str], ...] = (
    ("_ns_per_mm", "N s/mm"),
    ("_ns_per_m", "N s/m"),
    ("_n_per_mm", "N/mm"),
    ("_n_per_m", "N/m"),
    ("_per_mm", "1/mm"),
    ("_per_m", "1/m"),
    ("_deg_s", "deg/s"),
    ("_kgm2", "kg m^2"),
    ("_radps", "rad/s"),
    ("_nspm", "N s/m"),
    ("_mps2", "m/s^2"),
    ("_mps", "m/s"),
    ("_kmh", "km/h"),
    ("_npm", "N/m"),
    ("_pct", "%"),
    ("_deg", "deg"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
    ("_ms", "ms"),
    ("_ns", "ns"),
    ("_pa", "Pa"),
    ("_mm", "mm"),
    ("_nm", "N m"),
    ("_m", "m"),
    ("_s", "s"),
    ("_n", "N"),
    ("_a", "A"),
    ("_w", "W"),
    ("_v", "V"),
    ("_g", "g"),
)

#: Units of the keys whose name carries no unit suffix (or a misleading one).
KEY_UNITS: dict[str, str] = {
    # BS 6841 / ISO 2631-1 comfort figures of the CoM vertical acceleration
    "weighted_rms_wb": "m/s^2",
    "weighted_rms_wk": "m/s^2",
    "weighted_rms_wb_lp20hz": "m/s^2",
    "unweighted_rms": "m/s^2",
    "body_accel_rms": "m/s^2",
    "vdv_wb": "m/s^1.75",
    "vdv_wk": "m/s^1.75",
    "crest_factor_wb": "",
    # wheel (upright) vertical acceleration RMS
    "wheel_rms": "m/s^2",
    "wheel_rms_lp20hz": "m/s^2",
    "wheel_rms_lp20hz_axle": "m/s^2",
    # the quarter car's speed: metres per second, not milliseconds
    "speed_ms": "m/s",
    # exponents and ratios whose names end like a unit
    "polytropic_n": "",
    "preload_relative_error": "",
    # validation figures of one channel (the channel's own SI unit is not known here)
    "nrms": "",
    "correlation": "",
    # the sweep's gain axis and the hybrid bias
    "gain": "N s/m",
    "bias": "",
    "c_fac": "",
}

#: Units of a key inside a named sub-table (``parent.key``), where the key alone says none:
#: the command regression of ``baja replay --mode controller`` (currents [A], force demands [N]).
PATH_UNITS: dict[str, str] = {
    "current.max_abs_diff": "A",
    "current.rms_diff": "A",
    "force_demand.max_abs_diff": "N",
    "force_demand.rms_diff": "N",
    # baja hil: CPU time per control period and its share of one core
    "cpu_ms_per_period.rig": "ms",
    "cpu_ms_per_period.control_stack": "ms",
    "cpu_percent_of_a_core.rig": "%",
    "cpu_percent_of_a_core.control_stack": "%",
}

#: Labels of a per-wheel list of four and of a per-axle pair.
CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
AXLES: tuple[str, ...] = ("front", "rear")

#: Keys naming files the command read, and files it wrote.
READ_KEYS: tuple[str, ...] = ("config", "tir_file", "parameter_files")
WRITTEN_KEYS: tuple[str, ...] = ("plots", "plot", "files", "out", "csv", "json", "outputs", "report")

#: Numbers on one line of a long list (a measured curve); the rest on the next lines.
LIST_WRAP = 8

#: ``mode M/strategy S`` as ``DamperForceDemand`` carries it (``baja replay --mode controller``).
_MODE_CODE = re.compile(r"^mode (?P<mode>\d+)/strategy (?P<strategy>\d+)$")


def unit_of(key: str, parent: str | None = None) -> str:
    """The unit of the figure ``key`` names (inside the sub-table ``parent``): :data:`PATH_UNITS`,
    :data:`KEY_UNITS`, else its suffix in :data:`SUFFIX_UNITS`; ``""`` for a count or a
    dimensionless figure."""
    table = None if parent is None else f"{parent.rsplit('.', 1)[-1]}.{key}"  # the innermost sub-table
    if table is not None and table in PATH_UNITS:
        return PATH_UNITS[table]
    if key in KEY_UNITS:
        return KEY_UNITS[key]
    for suffix, unit in SUFFIX_UNITS:
        if key.endswith(suffix) and len(key) > len(suffix):
            return unit
    return ""


def number(value: float, digits: int = SIGNIFICANT) -> str:
    """``value`` to ``digits`` significant digits, trailing zeros dropped: 2.586, 0.01782,
    6321, 1000; exponent form below 1e-4 and from 1e6 on."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if mag < -4 or mag >= 6:
        return f"{x:.{digits - 1}e}"
    text = f"{x:.{max(0, digits - 1 - mag)}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    # rounding up to the next decade (999.96 -> 1000.0) keeps the form; "-0" is 0
    return "0" if text in ("-0", "") else text


def _is_number(v: Any) -> bool:
    return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))


def _scalar(v: Any) -> bool:
    return v is None or isinstance(v, (str, int, float, bool))


def plain(value: Any) -> str:
    """A scalar as text: numbers by :func:`number`, None as ``-``."""
    if value is None:
        return "-"
    if isinstance(value, (bool, int, float)):
        return number(value)
    return str(value)


def mode_names() -> tuple[dict[int, str], dict[int, str]]:
    """(control mode code -> law name, decision strategy code -> name), from the codes of
    :mod:`baja_control.names` and the ``DamperForceDemand`` constants they equal."""
    from baja_control.names import LAW_CODES

    modes = {code: law for law, code in LAW_CODES.items()}
    modes.setdefault(6, "handling_relative")  # DamperForceDemand.MODE_HANDLING_RELATIVE
    strategies = {0: "fixed", 1: "ride", 2: "handling"}  # DamperForceDemand.STRATEGY_*
    return modes, strategies


def mode_text(code: str) -> str:
    """``mode 1/strategy 0`` -> ``skyhook (fixed law)``; any other text unchanged."""
    m = _MODE_CODE.match(code)
    if m is None:
        return code
    modes, strategies = mode_names()
    mode, strategy = int(m["mode"]), int(m["strategy"])
    law = modes.get(mode, f"mode {mode}")
    state = strategies.get(strategy, f"strategy {strategy}")
    return f"{law} (fixed law)" if state == "fixed" else f"{law} (decision strategy: {state} mode)"


#: Renderers of keys whose value needs more than its unit (text form only).
VALUE_TEXT: dict[str, Callable[[Any], str]] = {
    "modes_seen": lambda v: ", ".join(mode_text(str(m)) for m in v) if v else "-",
}


def value_text(key: str, value: Any, parent: str | None = None) -> str:
    """One figure on one line: scalar, corner or axle list, or a short list."""
    if key in VALUE_TEXT:
        return VALUE_TEXT[key](value)
    unit = unit_of(key, parent)
    tail = f" {unit}" if unit else ""
    if isinstance(value, (list, tuple)):
        if len(value) == 4 and all(_is_number(v) for v in value):
            return "  ".join(f"{c} {plain(v)}" for c, v in zip(CORNERS, value, strict=True)) + tail
        if len(value) == 2 and key.endswith("_axle") and all(_is_number(v) for v in value):
            return "  ".join(f"{a} {plain(v)}" for a, v in zip(AXLES, value, strict=True)) + tail
        if not value:
            return "none"
        return ", ".join(plain(v) for v in value) + (tail if all(_is_number(v) for v in value) else "")
    if value is None:
        return "-"
    return plain(value) + (tail if _is_number(value) else "")


def _header(key: str) -> str:
    unit = unit_of(key)
    return f"{key} [{unit}]" if unit else key


def _table(rows: Sequence[Mapping[str, Any]], first: str | None = None, names: Sequence[str] = ()) -> list[str]:
    """Aligned table of ``rows`` (plain values), columns in order of first appearance,
    numbers right-aligned; ``first``: the header of a leading column holding ``names``."""
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    lead = [first] if first else []
    head = lead + [_header(c) for c in columns]
    body = [([str(names[i])] if first else []) + [plain(row.get(c)) for c in columns] for i, row in enumerate(rows)]
    widths = [max(len(r[i]) for r in [head, *body]) for i in range(len(head))]
    right = [False] * len(lead) + [all(_is_number(row.get(c)) for row in rows) for c in columns]

    def line(cells: list[str]) -> str:
        return "  ".join(c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right, strict=True)).rstrip()

    return [line(head), *(line(b) for b in body)]


def _flat_rows(value: Any) -> bool:
    """A list of mappings, each value a scalar: one table."""
    return (
        isinstance(value, (list, tuple))
        and bool(value)
        and all(isinstance(r, Mapping) and all(_scalar(v) for v in r.values()) for r in value)
    )


def _flat_mapping_of_rows(value: Any) -> bool:
    """A mapping of mappings with scalar values (per-topic, per-channel figures): one table,
    unless a row's key gives a column its own unit (:data:`PATH_UNITS`)."""
    return (
        isinstance(value, Mapping)
        and len(value) > 1
        and all(isinstance(r, Mapping) and r and all(_scalar(v) for v in r.values()) for r in value.values())
        and not any(f"{name}.{k}" in PATH_UNITS for name, r in value.items() for k in r)
    )


def block(
    data: Mapping[str, Any], indent: str = "", notes: Mapping[str, str] | None = None, parent: str | None = None
) -> list[str]:
    """The lines of one mapping (the sub-table ``parent``): ``key  value unit`` aligned,
    sub-tables indented below their key. ``notes`` by key path (``duration_s``,
    ``figures.duration_s``)."""
    notes = notes or {}
    width = max((len(str(k)) for k in data), default=0)
    lines: list[str] = []
    for key, value in data.items():
        key = str(key)
        path = f"{parent}.{key}" if parent else key
        note = f"  ({notes[path]})" if path in notes else ""
        if _flat_rows(value):
            lines.append(f"{indent}{key}:{note}")
            lines += [f"{indent}  {row}" for row in _table(value)]
        elif _flat_mapping_of_rows(value):
            lines.append(f"{indent}{key}:{note}")
            lines += [f"{indent}  {row}" for row in _table(list(value.values()), "name", list(value))]
        elif isinstance(value, Mapping):
            lines.append(f"{indent}{key}:{note}")
            lines += block(value, indent + "  ", notes, parent=path) if value else [f"{indent}  none"]
        elif isinstance(value, (list, tuple)) and any(isinstance(v, (Mapping, list, tuple)) for v in value):
            lines.append(f"{indent}{key}:{note}")
            for i, item in enumerate(value, 1):
                if isinstance(item, Mapping):
                    lines.append(f"{indent}  [{i}]")
                    lines += block(item, indent + "    ")
                else:
                    lines.append(f"{indent}  {value_text(key, item)}")
        elif (
            isinstance(value, (list, tuple))
            and len(value) > LIST_WRAP + 2
            and all(_is_number(v) for v in value)
            and key not in VALUE_TEXT
        ):
            unit = unit_of(key, parent)
            lines.append(f"{indent}{key}{f' [{unit}]' if unit else ''} ({len(value)} values):{note}")
            for i in range(0, len(value), LIST_WRAP):
                lines.append(f"{indent}  " + ", ".join(plain(v) for v in value[i : i + LIST_WRAP]))
        elif isinstance(value, str) and "\n" in value:
            lines.append(f"{indent}{key}:{note}")
            lines += [f"{indent}  {v}" for v in value.splitlines()]
        else:
            lines.append(f"{indent}{key:<{width}}  {value_text(key, value, parent)}{note}".rstrip())
    return lines


def _files(value: Any) -> list[str]:
    """The file names in ``value`` (a name, a list of them, a mapping of either), each once."""
    if value is None:
        return []
    if isinstance(value, (list, tuple)):
        names = [f for v in value for f in _files(v)]
    elif isinstance(value, Mapping):
        names = [f for v in value.values() for f in _files(v)]
    else:
        names = [str(value)]
    return list(dict.fromkeys(names))


def file_lines(read: Sequence[str], written: Sequence[str]) -> list[str]:
    """``read  FILE`` / ``wrote  FILE`` lines, one file a line."""
    lines: list[str] = []
    for label, files in (("read", read), ("wrote", written)):
        for i, f in enumerate(files):
            lines.append(f"{label if i == 0 else '':<5}  {f}")
    return lines


def format_summary(
    data: Mapping[str, Any] | Sequence[Any],
    title: str | None = None,
    notes: Mapping[str, str] | None = None,
) -> str:
    """The text form of a summary (the dict ``--json`` prints, after
    :func:`baja_sim.json_data.to_jsonable`): ``title`` first, the figures, then the files read
    and written. ``notes``: a short remark printed beside a key, by its path (``duration_s``,
    ``figures.duration_s``: why it is shorter than the run)."""
    lines = [title] if title else []
    if isinstance(data, Mapping):
        figures = {k: v for k, v in data.items() if k not in READ_KEYS + WRITTEN_KEYS}
        read = [f for k in READ_KEYS for f in _files(data.get(k))]
        written = [f for k in WRITTEN_KEYS for f in _files(data.get(k))]
        lines += block(figures, notes=notes)
        lines += file_lines(read, written)
    elif _flat_rows(data):
        lines += _table(data)
    else:
        lines += [plain(v) if _scalar(v) else "\n".join(block({"": v})) for v in data]
    return "\n".join(lines) + "\n"


def law_text(summary: Mapping[str, Any]) -> str:
    """The control of a run as a person reads it: ``skyhook law, G 1200 N s/m`` (the hybrid's
    bias beside), or the passive car when the summary names no law."""
    law = summary.get("control")
    if law is None:
        return "passive car (no controller, MR dampers off)"
    text = f"{law} law"
    if summary.get("gain_nspm") is not None and law != "passive":
        text += f", G {number(summary['gain_nspm'])} N s/m"
    if law == "hybrid" and summary.get("bias") is not None:
        text += f", bias a {number(summary['bias'])}"
    for key in ("damper", "estimator"):
        if summary.get(key) is not None:
            text += f", {summary[key]} {key}"
    return text
