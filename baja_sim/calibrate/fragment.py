"""Write the identified set: a vehicle config fragment and the ensemble file, atomically.

The fragment is a ROS 2 parameter file (``/vehicle_simulator: ros__parameters: ...``)
with only the leaves the fitted values change, each commented with its plausible range,
its spread and whether the data determine it; it is checked by loading it over the base
file before it is moved into place. Pass it after ``config/vehicle.yaml`` (later files
win) or to ``baja report seed --vehicle``. An existing file is never replaced unless
``force``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from baja_control.atomic import write_text_atomic
from baja_control.errors import ConfigError, missing_file
from baja_control.params import load_params_files
from baja_sim.calibrate.space import split_component
from baja_sim.identify.output import yaml_float
from baja_sim.vehicle_params import VehicleParams

NODE = "vehicle_simulator"


def atomic_write(path: Path, text: str, force: bool, check=None) -> None:
    """:func:`baja_control.atomic.write_text_atomic` for ``--out`` (a fragment must land in a
    directory the user made: a missing one is refused, not created)."""
    path = Path(path)
    if path.exists() and not force:
        raise ConfigError(f"{path}: exists; refusing to overwrite (use --force)")
    if not path.parent.is_dir():
        raise ConfigError(missing_file("--out", path.parent, f"expected the directory of {path} to exist", "directory"))
    write_text_atomic(path, text, force=force, option="--out", check=check)


def _literal(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_literal(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return yaml_float(v, 8)
    if isinstance(v, str):
        return json.dumps(v)
    return str(v)


#: The study whose measured figures are the targets (config/calibration/targets.yaml).
STUDY = '"Controllable suspension design using magnetorheological fluid" (University of Pretoria)'


def _header(result, command: str) -> list[str]:
    """What the file is: the fit that wrote it, against what, with which search and result."""
    glob = result.optimiser.get("global", {})
    local = result.optimiser.get("local", {})
    search = ""
    if glob:
        search = (
            f"# Search: differential evolution, popsize {glob.get('popsize')} x {glob.get('nit')} generations "
            f"(random seed {glob.get('seed')}), then least squares ({local.get('nfev')} evaluations); "
            f"{result.n_evaluations} model evaluations in all."
        )
    names = ", ".join(t.name for t in result.targets)
    return [
        f"# Vehicle parameters identified by `{command}`: the leaves of config/vehicle.yaml the fit changes,",
        "# found among buildable and drivable cars (sag, instant centres, strokes, no lift, spin or drift).",
        (
            f"# Fitted to {len(result.targets)} targets ({names}): chi^2 {result.best.chi2:.3f} "
            f"(base {result.base.chi2:.3f}). The shipped config/calibration/targets.yaml holds the figures "
            f"measured on the car and the passive ride study of the dissertation {STUDY}."
        ),
        *([search] if search else []),
        "# The ensemble of good fits is written with it (`--ensemble-out`; default <this file's stem>.ensemble.json).",
    ]


def fragment_text(result, command: str) -> str:
    """YAML text of the identified set (see module doc)."""
    space = result.space
    best = result.best_values()
    leaves = space.changed_leaves(best)
    rows = {r["key"]: r for r in result.parameter_table()}
    by_leaf: dict[str, str] = {}
    for key, r in rows.items():
        spread = f"good fits {r['ensemble_min']:.4g}..{r['ensemble_max']:.4g}"
        sd = f", 1-sigma {r['sd']:.3g} = {r['sd_over_prior']:.2f} x prior"
        note = (
            f"identified {r['identified']:.5g} {r['unit']} in [{r['lo']:g}, {r['hi']:g}] ({r['verdict']}{sd}; {spread})"
        )
        leaf, index = split_component(key)
        if index is None:
            by_leaf[key] = note
        else:  # a coordinate of a point: the notes of its fitted coordinates on the point's line
            by_leaf[leaf] = (by_leaf[leaf] + "; " if leaf in by_leaf else "") + f"[{index}] {note}"
    derived = {p.key for p in space.parameters if p.derived}
    lines = [
        *_header(result, command),
        "# Load after config/vehicle.yaml (later files win), or: baja report study --vehicle THIS_FILE.",
        "# 'undetermined' = the measured figures do not fix the value (it stays a stated assumption).",
    ]
    if derived:
        lines.append("# Derived fitted keys: " + "; ".join(f"{k} -> {by_leaf[k]}" for k in sorted(derived)))
    lines += [f"/{NODE}:", "  ros__parameters:"]
    groups: dict[str, list[tuple[str, Any]]] = {}
    for dotted, v in leaves.items():
        g, _, name = dotted.partition(".")
        groups.setdefault(g, []).append((name, v))
    for g, items in groups.items():
        lines.append(f"    {g}:")
        for name, v in items:
            leaf_note = by_leaf.get(f"{g}.{name}")
            if leaf_note is None:
                leaf_note = (
                    "follows from: " + ", ".join(sorted(k for k in derived if k.split(".")[0] == g))
                    if any(k.split(".")[0] == g for k in derived)
                    else "follows from the fitted keys"
                )
            lines.append(f"      {name}: {_literal(v)}  # {leaf_note}")
    return "\n".join(lines) + "\n"


def write_fragment(result, path: Path, base_config: Path | list[Path], command: str, force: bool = False) -> None:
    """Write the fragment atomically, checked laid over ``base_config`` (a file, or the merged files)."""
    text = fragment_text(result, command)
    bases = list(base_config) if isinstance(base_config, list) else [base_config]

    def check(tmp: Path) -> None:
        load_params_files([*bases, tmp], VehicleParams, NODE)

    atomic_write(Path(path), text, force, check)


def ensemble_document(result, settings_desc: dict, base_config: list[Path] | None) -> dict[str, Any]:
    """Everything ``baja report study --ensemble`` needs: table, best and members' values
    (``base_config``: the ``--vehicle`` files laid over the default config/vehicle.yaml; None: that file alone)."""
    sp = result.space
    return {
        "base_config": None if not base_config else [str(f) for f in base_config],
        "parameters": [
            {"key": p.key, "lo": p.lo, "hi": p.hi, "unit": p.unit, "source": p.source} for p in sp.parameters
        ],
        "best": {p.key: float(v) for p, v in zip(sp.parameters, result.best_values())},
        "members": [
            {"chi2": e.chi2, "values": {p.key: float(v) for p, v in zip(sp.parameters, sp.values(e.u))}}
            for e in result.members
        ],
        "summary": result.summary(),
        "experiments": settings_desc,
    }


def write_ensemble(doc: dict[str, Any], path: Path, force: bool = False) -> None:
    from baja_sim.json_data import to_jsonable

    def check(tmp: Path) -> None:
        json.loads(tmp.read_text())

    atomic_write(Path(path), json.dumps(to_jsonable(doc), indent=1) + "\n", force, check)
