"""The identified vehicle and its calibration ensemble (``baja calibrate``) as parameter sets.

The ensemble file (``<fragment stem>.ensemble.json``) holds the fitted parameters' table, the
identified values (``best``) and the other good fits (``members``, each its physical values by
parameter key). :func:`load_ensemble` maps them onto the base vehicle; ``max_members`` bounds
how many are evaluated (the identified set always, the others spread evenly over the file's
order so a bound keeps the ensemble's spread rather than its first few).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import ConfigError, FileFormatError


@dataclass(frozen=True)
class EnsembleMember:
    """One parameter set: its label, its chi^2 (None if the file gives none) and fitted values by key."""

    label: str
    chi2: float | None
    values: dict[str, float]


@dataclass(frozen=True)
class Ensemble:
    """The identified set first, then the other members; ``units``: fitted key -> unit;
    ``ranges``: fitted key -> (lo, hi) of its plausible range; ``size_in_file``: members the
    file holds (identified included)."""

    members: tuple[EnsembleMember, ...]
    units: dict[str, str]
    ranges: dict[str, tuple[float, float]]
    size_in_file: int
    params: tuple[Any, ...]  # VehicleParams of each member, in order


def read_ensemble(path: Path) -> dict[str, Any]:
    """The ensemble file's document (FileFormatError naming the file and what is missing)."""
    try:
        doc = json.loads(Path(path).read_text())
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot read ensemble file: {exc.strerror or exc}") from None
    except json.JSONDecodeError as exc:
        raise FileFormatError(
            f"{path}: not JSON (line {exc.lineno}): {exc.msg}; expected a baja calibrate ensemble file"
        ) from None
    for key in ("parameters", "best", "members", "summary"):
        if not isinstance(doc, dict) or key not in doc:
            raise FileFormatError(f"{path}: no '{key}' entry; expected a baja calibrate ensemble file")
    return doc


def _space(doc: dict[str, Any], path: Path, overlays: Sequence[Path] = ()):
    from baja_control.params import load_params_files
    from baja_sim.calibrate import DEFAULT_VEHICLE
    from baja_sim.calibrate.space import ParameterSpace, parse_parameters
    from baja_sim.vehicle_params import VehicleParams

    recorded = doc.get("base_config")
    # a list: the --vehicle overlays over the default car; one name (an earlier release): the base itself
    if isinstance(recorded, list):
        base_files = [Path(DEFAULT_VEHICLE), *(Path(str(f)) for f in recorded)]
    else:
        base_files = [Path(recorded or DEFAULT_VEHICLE)]
    # The members differ from the identified set in the fitted keys only; every other value,
    # the modelling choices the fit ran on among them (kinematics, tyre lag), is the identified
    # fragment's, beside the ensemble file (``<stem>.ensemble.json`` -> ``<stem>.yaml``), with
    # the report's own ``overlays`` (the fragment among them, in their order) laid over it.
    extra = [Path(f) for f in overlays]
    fragment = path.with_name(path.name.removesuffix(".ensemble.json") + ".yaml")
    if path.name.endswith(".ensemble.json") and fragment.is_file():
        if not any(f.resolve() == fragment.resolve() for f in extra):
            extra.insert(0, fragment)
    base = load_params_files([*base_files, *extra], VehicleParams, "vehicle_simulator")
    rows = [
        {k: r[k] for k in ("key", "lo", "hi", "source") if k in r} for r in doc["parameters"] if isinstance(r, dict)
    ]
    return ParameterSpace(parse_parameters({"parameters": rows}, str(path)), base)


def chosen_indices(n_others: int, max_others: int) -> list[int]:
    """Indices of ``max_others`` of ``n_others`` members, evenly spread over their order (all if fewer)."""
    if max_others >= n_others:
        return list(range(n_others))
    if max_others <= 0:
        return []
    return sorted({int(round(x)) for x in np.linspace(0, n_others - 1, max_others)})


def load_ensemble(path: Path, max_members: int, overlays: Sequence[Path] = ()) -> Ensemble:
    """The identified set and up to ``max_members - 1`` others of the ensemble file ``path``,
    each on the calibration's car with ``overlays`` laid over it (the fitted keys the ensemble's)."""
    if max_members < 1:
        raise ConfigError(f"members: {max_members}; expected at least 1 (the identified set)")
    doc = read_ensemble(path)
    space = _space(doc, path, overlays)
    try:
        keys = [p.key for p in space.parameters]
        best = EnsembleMember("identified", None, {k: float(doc["best"][k]) for k in keys})
        others = doc["members"][1:]  # the first member is the identified set itself
        picked = [
            EnsembleMember(
                f"member {i + 1}",
                float(others[i]["chi2"]) if others[i].get("chi2") is not None else None,
                {k: float(others[i]["values"][k]) for k in keys},
            )
            for i in chosen_indices(len(others), max_members - 1)
        ]
        chi2_best = doc["members"][0].get("chi2") if doc["members"] else None
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        raise FileFormatError(
            f"{path}: entry {exc!s} missing or malformed; expected a baja calibrate ensemble file"
        ) from None
    members = (EnsembleMember(best.label, None if chi2_best is None else float(chi2_best), best.values), *picked)
    params = tuple(space.params(np.array([m.values[k] for k in keys])) for m in members)
    return Ensemble(
        members,
        {p.key: p.unit for p in space.parameters},
        {p.key: (p.lo, p.hi) for p in space.parameters},
        1 + len(doc["members"][1:]),
        params,
    )


def identified_only(files: Sequence[Path]) -> Ensemble:
    """The car of ``files`` (config/vehicle.yaml, then the overlays, later files winning) as a
    one-member ensemble (no ensemble file)."""
    from baja_control.params import load_params_files
    from baja_sim.vehicle_params import VehicleParams

    vp = load_params_files(list(files), VehicleParams, "vehicle_simulator")
    return Ensemble((EnsembleMember("identified", None, {}),), {}, {}, 1, (vp,))


def run_validation(
    files: Sequence[Path],
    ensemble: Path | None,
    duration_s: float = 20.0,
    sensitivity: bool = True,
    progress: bool = True,
):
    """Quick-grid validation of the car of ``files`` (config/vehicle.yaml, then the overlays, an
    identified fragment among them) and of the ensemble file:
    :func:`baja_sim.calibrate.validation.validate` on before / after / members. Without an
    ensemble "before" is the first file's car, "after" the merged car; with one, the
    ensemble's own base (the car its calibration ran on) and its members."""
    import sys

    from baja_control.params import load_params, load_params_files
    from baja_sim.calibrate.fit import PRIOR_PRECISION
    from baja_sim.calibrate.validation import Validation, quick_studies, table51_figures, validate
    from baja_sim.studies.report.checks import trend_checks
    from baja_sim.vehicle_params import VehicleParams

    say: Callable[[str], None] | None = (lambda m: print(m, file=sys.stderr, flush=True)) if progress else None
    if ensemble is None:
        base = load_params(files[0], VehicleParams, "vehicle_simulator")
        after = load_params_files(list(files), VehicleParams, "vehicle_simulator")
        res = quick_studies([base, after], duration_s=duration_s, progress=say)
        return Validation(
            ["before", "after"], [table51_figures(r) for r in res], [trend_checks(r) for r in res], [], 0.1
        )
    doc = read_ensemble(ensemble)
    space = _space(doc, ensemble, files[1:])
    try:
        table = space.parameters
        best = np.array([p.unit_coordinate(float(doc["best"][p.key])) for p in table])
        members = [np.array([p.unit_coordinate(float(m["values"][p.key])) for p in table]) for m in doc["members"][1:]]
        sd = {
            r["key"]: (r["sd"] / (r["hi"] - r["lo"]) if r.get("sd") is not None else PRIOR_PRECISION**-0.5)
            for r in doc["summary"]["parameters"]
        }
        sd_unit = np.array([sd[p.key] for p in table])
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise FileFormatError(
            f"{ensemble}: entry {exc!s} missing or malformed; expected a baja calibrate ensemble file"
        ) from None
    return validate(
        space, best, sd_unit, members, space.base, duration_s=duration_s, do_sensitivity=sensitivity, progress=say
    )
