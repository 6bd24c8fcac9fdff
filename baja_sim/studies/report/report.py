"""``baja report study``: run the studies, check them, write ``report.md``, return the summary.

``studies``: ``full`` runs every study grid (minutes; with ``vehicle`` files on the car they make),
``quick`` only the validation of an identified vehicle (coarse Table 5-1 grid, sensitivities)
and the conclusions, ``conclusions`` only the conclusions across the ensemble (the cheapest
answer to "which of the dissertation's conclusions hold on this car").
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the command line reads STUDIES and DEFAULT_MEMBERS at start-up: no numpy for that
    from baja_sim.studies.report.checks import Check
    from baja_sim.studies.report.conclusions import ConclusionsReport
    from baja_sim.studies.report.table import TableRow

STUDIES = ("full", "quick", "conclusions")
#: Ensemble members evaluated by default (identified set included): 8 x 46 runs, 60-100 s
#: of CPU time in the batch kernel (measured on the 2-core desk machine; the first run also compiles).
DEFAULT_MEMBERS = 8


@dataclass(frozen=True)
class StudySummary:
    """What the command reports: the files, the trend checks' count and detail, the Table 5-1 rows,
    the validation of an identified vehicle (as :mod:`baja_sim.calibrate.validation` gives it) and the
    conclusions across its ensemble."""

    report: str
    vehicle: str | None
    checks_hold: int | None = None
    checks: int | None = None
    table: tuple[TableRow, ...] = ()
    checks_detail: tuple[Check, ...] = ()
    validation: dict[str, Any] | None = None
    conclusions: ConclusionsReport | None = None
    config: tuple[str, ...] = field(default=())

    def to_json(self) -> dict[str, Any]:
        return {
            "report": self.report,
            "vehicle": self.vehicle,
            "config": list(self.config),
            "checks_hold": self.checks_hold,
            "checks": self.checks,
            "table": [r.to_json() for r in self.table],
            "checks_detail": [c.to_json() for c in self.checks_detail],
            "validation": self.validation,
            "conclusions": None if self.conclusions is None else self.conclusions.to_json(),
        }

    def brief(self) -> dict[str, Any]:
        """The lines a person reads: files, trend count, each conclusion's status."""
        out: dict[str, Any] = {"report": self.report, "vehicle": self.vehicle, "config": list(self.config)}
        if self.checks is not None:
            out.update(checks_hold=self.checks_hold, checks=self.checks)
        if self.conclusions is not None:
            for c in self.conclusions.conclusions:
                out[c.name] = f"{c.status} ({c.n_holds} of {len(c.members)} members)"
        return out


def run_report(
    out: Path,
    progress: bool = True,
    duration_s: float = 20.0,
    executor: str = "local",
    vehicle: Path | Sequence[Path] | None = None,
    ensemble: Path | None = None,
    studies: str = "full",
    validation_duration_s: float = 20.0,
    sensitivity: bool = True,
    members: int = DEFAULT_MEMBERS,
) -> StudySummary:
    """Run the studies, write figures and ``report.md``; returns the summary.

    ``vehicle``: vehicle files (an identified fragment of ``baja calibrate`` among them) laid
    over config/vehicle.yaml in order, later files winning, for every study; with them the
    report adds the validation sections (Table 5-1 dissertation / before / after / ensemble,
    sensitivities) and the conclusions across ``ensemble`` (default: :func:`ensemble_beside`
    the files), bounded to ``members`` parameter sets.
    """
    from baja_control.errors import ConfigError
    from baja_sim.api import vehicle_files
    from baja_sim.calibrate.fragment import atomic_write
    from baja_sim.studies.report.run import merged_vehicle_file

    overlays = (vehicle,) if isinstance(vehicle, (str, Path)) else tuple(vehicle or ())
    if studies not in STUDIES:
        raise ConfigError(f"report: studies = {studies!r}; expected one of {', '.join(STUDIES)}")
    if studies != "full" and not overlays:
        raise ConfigError(f"report: --studies {studies} needs --vehicle FILE (it validates an identified vehicle)")
    if members < 1:
        raise ConfigError(f"report: --members {members}; expected at least 1 (the identified set)")
    files = vehicle_files(None, overlays)  # one line naming --vehicle for a file that is no vehicle file
    if overlays and ensemble is None:
        ensemble = ensemble_beside(files[1:])
    out.mkdir(parents=True, exist_ok=True)
    config = str(merged_vehicle_file(files, out)) if overlays else None
    md: list[str] = []
    summary = StudySummary(str(out / "report.md"), config)
    if studies == "full":
        summary = _full_report(out, progress, duration_s, executor, config, md, summary)
    else:
        md.append("# Ch. 5 validation of an identified vehicle (quick grid)\n")
    if overlays:
        named = ", then ".join(str(f) for f in files[1:])
        md.append(
            f"\nVehicle: {named} over {files[0]} (later files win; merged: {config}); ensemble: {ensemble or 'none'}.\n"
        )
        if studies != "conclusions":
            summary = _validation(files, ensemble, validation_duration_s, sensitivity, progress, md, summary)
        summary = _conclusions(out, files, ensemble, members, validation_duration_s, progress, md, summary)
    atomic_write(out / "report.md", "\n".join(md), force=True)  # the report is this tool's own output
    return summary


def ensemble_beside(overlays: Sequence[Path]) -> Path | None:
    """The calibration ensemble of the vehicle overlays: ``<stem>.ensemble.json`` beside the one
    overlay that has one (``baja calibrate --out`` writes both); None if none has. Two overlays
    with an ensemble each are refused (one line): the conclusions need one, named by ``--ensemble``."""
    from baja_control.errors import ConfigError
    from baja_sim.calibrate.run import ensemble_path_for

    by_file: dict[Path, Path] = {}  # the same file named twice is one owner, kept as first named
    for f in map(Path, overlays):
        if ensemble_path_for(f).is_file():
            by_file.setdefault(f.resolve(), f)
    owners = list(by_file.values())
    if len(owners) > 1:
        raise ConfigError(
            f"--vehicle: {owners[0]} and {owners[1]} each have an ensemble beside them; expected one, "
            "or name the ensemble of the conclusions with --ensemble FILE"
        )
    return ensemble_path_for(owners[0]) if owners else None


def _say(progress: bool):
    return (lambda m: print(m, file=sys.stderr, flush=True)) if progress else None


def _validation(
    vehicle: Sequence[Path],
    ensemble: Path | None,
    duration_s: float,
    sensitivity: bool,
    progress: bool,
    md: list[str],
    s,
) -> StudySummary:
    from dataclasses import replace

    from baja_sim.calibrate.validation import markdown
    from baja_sim.studies.report.ensemble import run_validation

    v = run_validation(vehicle, ensemble, duration_s, sensitivity, progress)
    md.append("\n".join(markdown(v, duration_s)) + "\n")
    validation = {
        "table": v.table_rows(),
        "conclusions": v.conclusions(),
        "sensitivity": v.sensitivity,
        "labels": v.labels,
    }
    return replace(s, validation=validation)


def _conclusions(
    out: Path,
    vehicle: Sequence[Path],
    ensemble: Path | None,
    members: int,
    duration_s: float,
    progress: bool,
    md: list[str],
    s: StudySummary,
) -> StudySummary:
    from dataclasses import replace

    from baja_sim.studies.report.conclusions import run_conclusions
    from baja_sim.studies.report.ensemble import identified_only, load_ensemble
    from baja_sim.studies.report.render import conclusions_markdown

    ens = load_ensemble(ensemble, members, vehicle[1:]) if ensemble is not None else identified_only(vehicle)
    rep = run_conclusions(ens, duration_s=duration_s, progress=_say(progress), cache_dir=out / "conclusions")
    md.append("\n".join(conclusions_markdown(rep)))
    return replace(s, conclusions=rep)


def _full_report(
    out: Path, progress: bool, duration_s: float, executor: str, config: str | None, md: list[str], s
) -> StudySummary:
    from dataclasses import replace

    from baja_sim.maneuvers import handling
    from baja_sim.studies.figures import handling_figures, ride_figures
    from baja_sim.studies.report.checks import trend_checks
    from baja_sim.studies.report.render import render_markdown
    from baja_sim.studies.report.run import run_studies
    from baja_sim.studies.report.table import table_rows

    res = run_studies(out, progress=progress, duration_s=duration_s, executor=executor, config=config)
    car = f"car {Path(config).name}" if config is not None else "car vehicle.yaml"
    lane = handling("single_lane_change").course
    fig_dir = out / "figures" if config is None else out / f"figures-{Path(config).stem}"
    sweeps = out / "sweeps"
    figs = {
        "ride skyhook (Fig. 5-6, 5-7)": ride_figures(
            res["ride_skyhook"], fig_dir / "skyhook", f"ride, skyhook law, ideal forces, {car}"
        ),
        "ride groundhook (Fig. 5-8, 5-9)": ride_figures(
            res["ride_groundhook"], fig_dir / "groundhook", f"ride, groundhook law, ideal forces, {car}"
        ),
        "lane change skyhook (Fig. 5-18..5-22)": handling_figures(
            res["slc_skyhook"],
            sweeps / "slc_skyhook",
            fig_dir,
            f"single lane change, skyhook law, {car}",
            "slc_skyhook",
            course=lane,
        ),
        "lane change groundhook (Fig. 5-23..5-27)": handling_figures(
            res["slc_groundhook"],
            sweeps / "slc_groundhook",
            fig_dir,
            f"single lane change, groundhook law, {car}",
            "slc_groundhook",
            course=lane,
        ),
    }
    checks = trend_checks(res)
    md.append(render_markdown(res, checks, figs, out))
    return replace(
        s,
        checks_hold=sum(c.holds for c in checks),
        checks=len(checks),
        table=tuple(table_rows(res)),
        checks_detail=tuple(checks),
    )
