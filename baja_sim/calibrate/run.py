"""``baja calibrate`` without the argument parsing: load, check outputs, fit, write."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from baja_control.errors import ConfigError, missing_file
from baja_sim.calibrate import config_file
from baja_sim.calibrate.experiments import EXPERIMENTS, ExperimentSettings
from baja_sim.calibrate.fit import FitOptions, calibrate
from baja_sim.calibrate.fragment import ensemble_document, write_ensemble, write_fragment
from baja_sim.calibrate.space import ParameterSpace, load_parameters
from baja_sim.calibrate.targets import load_targets


def ensemble_path_for(out: Path) -> Path:
    return out.with_name(out.stem + ".ensemble.json")


def run_calibration(
    out: str | Path,
    parameters: str | Path | None = None,
    targets: str | Path | None = None,
    vehicle: str | Path | Sequence[str | Path] | None = None,
    ensemble_out: str | Path | None = None,
    force: bool = False,
    quick: bool = False,
    popsize: int | None = None,
    maxiter: int | None = None,
    seed: int = 0,
    ride_duration_s: float | None = None,
    progress: bool = True,
    command: str = "baja calibrate",
    polish_nfev: int | None = None,
    settings_overrides: dict[str, Any] | None = None,
) -> dict[str, Any]:
    from baja_control.params import load_params_files
    from baja_sim.vehicle_params import VehicleParams

    out = Path(out)
    ens_out = Path(ensemble_out) if ensemble_out else ensemble_path_for(out)
    for option, p in (("--out", out), ("--ensemble-out", ens_out)):  # refuse before a long run, not after it
        if p.exists() and not force:
            raise ConfigError(f"{p}: exists; refusing to overwrite (use --force)")
        if not p.parent.exists():
            raise ConfigError(missing_file(option, p.parent, f"expected the directory of {p} to exist", "directory"))
    from baja_sim.api import vehicle_files

    overlays = [] if vehicle is None else [vehicle] if isinstance(vehicle, (str, Path)) else list(vehicle)
    base_paths = vehicle_files(config_file("vehicle.yaml"), overlays)
    base = load_params_files(base_paths, VehicleParams, "vehicle_simulator")
    table = load_parameters(parameters or config_file("calibration/parameters.yaml"))
    tgts = load_targets(targets or config_file("calibration/targets.yaml"), EXPERIMENTS)
    space = ParameterSpace(table, base)
    for fp, v in zip(table, space.base_values()):
        if not fp.lo <= v <= fp.hi:
            print(
                f"calibrate: note: base value of {fp.key} = {v:g} is outside its range [{fp.lo:g}, {fp.hi:g}]; "
                "the search starts from the nearest bound",
                file=sys.stderr,
            )
    settings = ExperimentSettings.quick() if quick else ExperimentSettings()
    if ride_duration_s is not None:
        settings = replace(settings, ride_duration_s=float(ride_duration_s))
    if settings_overrides:
        settings = replace(settings, **settings_overrides)
    opts = FitOptions.quick() if quick else FitOptions()
    opts = replace(
        opts,
        seed=int(seed),
        **({"popsize": int(popsize)} if popsize else {}),
        **({"maxiter": int(maxiter)} if maxiter is not None else {}),
        **({"polish_nfev": int(polish_nfev)} if polish_nfev is not None else {}),
    )
    say = (lambda s: print(s, file=sys.stderr, flush=True)) if progress else None
    result = calibrate(space, tgts, settings, opts, progress=say)
    write_fragment(result, out, base_paths, command, force=force)
    # the overlays are recorded only when given: the default resolves anywhere (installed share)
    write_ensemble(ensemble_document(result, settings.describe(), base_paths[1:]), ens_out, force=force)
    summary = {"fragment": str(out), "ensemble": str(ens_out), "experiments": settings.describe(), **result.summary()}
    return summary


def text_report(summary: dict[str, Any]) -> str:
    """Human-readable tables of a calibration summary."""
    L = [
        (
            f"chi^2 {summary['chi2']:.3f} (base {summary['chi2_base']:.3f}) over {summary['n_targets']} targets, "
            f"{summary['n_parameters']} parameters, {summary['n_evaluations']} evaluations; "
            f"{summary['ensemble_size']} good fits (delta chi^2 <= {summary['ensemble_delta_chi2']:.2f})"
        ),
        "",
        "target                     measured     base    model  residual  (/sigma)  good-fit range",
    ]
    for t in summary["targets"]:
        L.append(
            f"{t['name']:<24} {t['measured']:>10.4g} {t['base_model']:>8.4g} {t['model']:>8.4g} "
            f"{t['residual']:>+9.3g} {t['normalised']:>+8.2f}   "
            f"{t['ensemble_min']:.4g}..{t['ensemble_max']:.4g} {t['unit']}"
        )
    L += [
        "",
        (
            "parameter                                  base  identified   1-sigma  sd/prior  flat   "
            "good-fit range        verdict"
        ),
    ]
    for p in summary["parameters"]:
        L.append(
            f"{p['key']:<40} {p['base']:>7.4g} {p['identified']:>10.4g} {p['sd']:>9.3g} "
            f"{p['sd_over_prior']:>8.2f} {p['flat_share']:>5.2f} "
            f"  {p['ensemble_min']:.4g}..{p['ensemble_max']:.4g} {p['unit']:<5} {p['verdict']}"
        )
    L += [
        "",
        "sd/prior: posterior over prior (uniform on the range) sd; flat: share of the axis in the flat subspace",
        "flat directions (singular value < 1: the data do not fix this combination; a basis, not unique):",
    ]
    for d in summary["flat_directions"] or [{"singular_value": float("nan"), "combination": {"none": 0}}]:
        L.append(f"  s = {d['singular_value']:.3g}: " + ", ".join(f"{v:+.2f} {k}" for k, v in d["combination"].items()))
    if summary.get("kept_at_base"):
        L += ["", "kept at their base values (undetermined; chi^2 cost < 1): " + ", ".join(summary["kept_at_base"])]
    L += [
        "",
        f"identified set: {summary['optimiser']['identified']}",
        f"wrote {summary['fragment']} and {summary['ensemble']}",
    ]
    return "\n".join(L)
