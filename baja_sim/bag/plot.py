"""A quick look at a bag (``baja bag plot``): one figure per topic, one panel per numeric field.

Each field's unit comes from its message definition: the project's ``.msg`` files state it in
the comment above the field (``# Commanded current [A], ...``), else its name's SI suffix
(``_m``, ``_mps``, ``_n``, ...); the standard sensor messages' fields have their REP-103 units.
Four-element arrays of the project's messages are the corners FL, FR, RL, RR. Figures are
written aside and renamed into place, and only over figures this command wrote before (:mod:`baja_sim.owned_files`).
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import ConfigError

TOOL = "bag-plot"
CORNERS = ("FL", "FR", "RL", "RR")
#: REP-103 units of the standard messages' fields the project records.
STANDARD_UNITS = {
    "linear_acceleration": "m/s^2",
    "angular_velocity": "rad/s",
    "orientation": "1 (quaternion)",
}
#: SI suffixes of the project's field names (REP-103 units).
SUFFIX_UNITS = {
    "m": "m",
    "mps": "m/s",
    "mps2": "m/s^2",
    "n": "N",
    "a": "A",
    "v": "V",
    "s": "s",
    "rad": "rad",
    "radps": "rad/s",
    "ohm": "ohm",
    "nspm": "N s/m",
    "c": "degC",
    "hz": "Hz",
    "pa": "Pa",
}
_FIELD = re.compile(r"^\s*[A-Za-z0-9_/]+(\[\d*\])?\s+(?P<name>[a-z][a-z0-9_]*)\s*$")
_UNIT = re.compile(r"\[([^\]]+)\]")


def field_units(msgdef: str) -> dict[str, str]:
    """Unit of each top-level field of a .msg text, from the ``[unit]`` in the comment above it."""
    units: dict[str, str] = {}
    comment = ""
    for line in msgdef.splitlines():
        if line.startswith("=" * 10):  # rosbags appends the nested definitions after a rule
            break
        stripped = line.strip()
        if stripped.startswith("#"):
            comment += " " + stripped
            continue
        m = _FIELD.match(line.split("#", 1)[0])
        if m and "=" not in line:
            unit = _UNIT.search(comment)
            if unit:
                units[m.group("name")] = unit.group(1)
        comment = ""
    return units


def _numeric_fields(msg: Any, prefix: str = "") -> Iterable[tuple[str, np.ndarray]]:
    """(dotted name, values) of every numeric scalar, array or nested field but the header."""
    names = getattr(msg, "__dataclass_fields__", None)
    if names is None:
        return
    for name in names:
        if name in ("header", "__msgtype__") or not name[:1].islower():
            continue  # ROS field names are lower case; upper case are the message's constants
        value = getattr(msg, name)
        if isinstance(value, bool | int | float | np.integer | np.floating):
            yield prefix + name, np.atleast_1d(np.asarray(value, dtype=float))
        elif isinstance(value, np.ndarray) and value.dtype.kind in "biuf" and 0 < value.size <= 16:
            yield prefix + name, value.astype(float).ravel()
        elif hasattr(value, "__dataclass_fields__"):
            yield from _numeric_fields(value, f"{prefix}{name}.")


def _collect(bag: Path, topic: str) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    from baja_sim.bag.reader import read_messages

    times: list[float] = []
    columns: dict[str, list[np.ndarray]] = {}
    for m in read_messages(bag, [topic]):
        times.append(m.log_time_ns / 1e9)
        for name, values in _numeric_fields(m.msg):
            columns.setdefault(name, []).append(values)
    series = {}
    for name, rows in columns.items():
        if len(rows) == len(times) and len({r.size for r in rows}) == 1:
            series[name] = np.vstack(rows)
    return np.asarray(times), series


def _panels(series: dict[str, np.ndarray], corners: bool) -> dict[str, list[tuple[str | None, np.ndarray]]]:
    """Panel name -> its lines (label, values): an array's elements share a panel (the corners
    FL..RR for the project's 4-element arrays), a vector's x, y, z (and w) share their parent's;
    covariance matrices (constant in these messages) are left out."""
    panels: dict[str, list[tuple[str | None, np.ndarray]]] = {}
    for name, values in series.items():
        if name.endswith("_covariance"):
            continue
        parent, _, leaf = name.rpartition(".")
        if parent and leaf in ("x", "y", "z", "w") and values.shape[1] == 1:
            panels.setdefault(parent, []).append((leaf, values[:, 0]))
        elif values.shape[1] == 1:
            panels[name] = [(None, values[:, 0])]
        else:
            labels = CORNERS if corners and values.shape[1] == 4 else [f"[{i}]" for i in range(values.shape[1])]
            panels[name] = [(labels[i], values[:, i]) for i in range(values.shape[1])]
    return panels


def message_units(msgtype: str) -> dict[str, str]:
    """Units of a project message's fields from its installed ``.msg`` file ({} for other types)."""
    pkg, _, name = msgtype.partition("/msg/")
    if pkg != "baja_msgs":
        return {}
    from baja_control.recording.typestore import baja_msg_dir

    path = baja_msg_dir() / f"{name}.msg"
    return field_units(path.read_text(encoding="utf-8")) if path.is_file() else {}


def unit_of(name: str, units: dict[str, str]) -> str:
    """The unit of dotted field ``name``: its definition's comment, its SI suffix, REP-103, or none stated."""
    top = name.split(".", 1)[0]
    if top in units:
        return units[top]
    if top in STANDARD_UNITS:
        return STANDARD_UNITS[top]
    suffix = top.rsplit("_", 1)[-1] if "_" in top else ""
    return SUFFIX_UNITS.get(suffix, "unit not stated")


def _write_figure(fig: Any, path: Path) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=90, format="png")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def plot_bag(bag: str | Path, out: str | Path, topics: Iterable[str] | None = None, max_panels: int = 12) -> list[str]:
    """One PNG per topic of ``bag`` (all, or ``topics``) in ``out``; the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from baja_sim.bag.reader import open_reader
    from baja_sim.owned_files import claim

    bag, out = Path(bag), Path(out)
    reader = open_reader(bag)
    try:
        types = {c.topic: c.msgtype for c in reader.connections}
    finally:
        reader.close()
    wanted = list(topics) if topics else sorted(types)
    unknown = [t for t in wanted if t not in types]
    if unknown:
        raise ConfigError(f"--topic: {', '.join(unknown)} not in {bag}; expected one of {sorted(types)}")
    written = []
    for topic in wanted:
        msgtype = types[topic]
        t, series = _collect(bag, topic)
        if not series:
            continue
        units = message_units(msgtype)
        panels = _panels(series, corners=msgtype.startswith("baja_msgs/"))
        shown = list(panels)[:max_panels]
        path = claim(out / (topic.strip("/").replace("/", "_") + ".png"), TOOL, option="--out")
        fig, axes = plt.subplots(len(shown), 1, figsize=(8, 1.7 * len(shown) + 0.8), sharex=True, squeeze=False)
        for ax, name in zip(axes[:, 0], shown, strict=False):
            lines = panels[name]
            for label, values in lines:
                ax.plot(t - t[0], values, lw=0.8, label=label)
            ax.set_ylabel(f"{name}\n[{unit_of(name, units)}]", fontsize=7)
            if len(lines) > 1:
                ax.legend(fontsize=6, loc="upper right", ncol=min(len(lines), 4))
        axes[-1, 0].set_xlabel(f"time since the topic's first message [s] (log time, first at {t[0]:.3f} s)")
        more = f", {len(panels) - len(shown)} more fields not shown" if len(panels) > len(shown) else ""
        fig.suptitle(f"{topic} ({msgtype}), {bag.name}: {len(t)} messages{more}", fontsize=9)
        fig.tight_layout(rect=(0, 0, 1, 0.97))
        _write_figure(fig, path)
        plt.close(fig)
        written.append(str(path))
    return written
