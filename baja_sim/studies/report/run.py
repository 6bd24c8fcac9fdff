"""The study grids of the dissertation's Ch. 5 and :func:`run_studies`, which runs (or resumes,
under ``out/sweeps``) every one of them:

- the ride grids (skyhook and groundhook over c_fac x G, ideal forces) and the ride optimum
  with the damper model in the loop (Ch. 5.2);
- the single lane change settings of Ch. 5.3.2 (20 / 50 / 100 % passive with 0 / 4000 /
  8000 N s/m, skyhook and groundhook; 50 % + 8000 with the damper model) and a passive-only
  lane change line over c_fac;
- the combined-scenario study of the open question (:mod:`baja_sim.studies.combined`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baja_sim.api import SweepSpec
from baja_sim.studies.report.records import Record, best, passive_line

#: c_fac axis of the ride grids: 2.5 % steps up to 20 % (the dissertation's optimum is 7.5 %), then 5 %.
RIDE_C_FACS = tuple(
    float(f"{v:.4g}") for v in list(np.arange(0.0, 0.2001, 0.025)) + list(np.arange(0.25, 1.0001, 0.05))
)
#: Ride gains [N s/m] (Fig. 5-6 to 5-9).
SKYHOOK_GAINS = tuple(float(g) for g in range(0, 4001, 200))
GROUNDHOOK_GAINS = tuple(float(g) for g in range(0, 4001, 400))
#: Lane change settings of Ch. 5.3.2: c_fac [1] x gain [N s/m].
SLC_C_FACS = (0.2, 0.5, 1.0)
SLC_GAINS = (0.0, 4000.0, 8000.0)
SLC_PASSIVE_C_FACS = tuple(float(f"{v:.3g}") for v in np.arange(0.1, 1.0001, 0.1))


def ride_spec(
    control: str,
    gains: Sequence[float],
    damper: str = "ideal",
    c_facs: Sequence[float] = RIDE_C_FACS,
    duration_s: float = 20.0,
    config: str | None = None,
) -> SweepSpec:
    return SweepSpec("ride", control, tuple(gains), tuple(c_facs), damper=damper, duration_s=duration_s, config=config)


def slc_spec(
    control: str,
    gains: Sequence[float] = SLC_GAINS,
    c_facs: Sequence[float] = SLC_C_FACS,
    damper: str = "ideal",
    config: str | None = None,
) -> SweepSpec:
    return SweepSpec("single_lane_change", control, tuple(gains), tuple(c_facs), damper=damper, config=config)


def run_studies(
    out: Path, progress: bool = True, duration_s: float = 20.0, executor: str = "local", config: str | None = None
) -> dict[str, Any]:
    """Run (or resume) every study; returns the results the checks and the report read.

    ``config``: the vehicle parameter file (default config/vehicle.yaml); the sweeps are
    keyed by it, the combined-scenario cache is one file per vehicle file.
    """
    sw = out / "sweeps"
    res: dict[str, Any] = {}
    res.update(_ride_studies(sw, progress, duration_s, executor, config))
    res.update(_handling_studies(sw, progress, config))
    res.update(_combined_studies(out, res["ride_skyhook"], config))
    return res


def _ride_studies(sw: Path, progress: bool, duration_s: float, executor: str, config: str | None) -> dict[str, Any]:
    from baja_sim.studies.runner import run_sweep

    res: dict[str, Any] = {}
    for law, gains in (("skyhook", SKYHOOK_GAINS), ("groundhook", GROUNDHOOK_GAINS)):
        res[f"ride_{law}"] = run_sweep(
            ride_spec(law, gains, duration_s=duration_s, config=config),
            sw / f"ride_{law}",
            executor=executor,
            progress=progress,
        )
    best_sky = best(res["ride_skyhook"])
    model_pts = sorted({(0.0, 1200.0), (0.0, 0.0), (best_sky["c_fac"], best_sky["gain_nspm"])})
    res["ride_model"] = []
    for cf, g in model_pts:  # one directory per point: a sweep directory holds one grid
        res["ride_model"] += run_sweep(
            ride_spec("skyhook", (g,), damper="model", c_facs=(cf,), duration_s=duration_s, config=config),
            sw / f"ride_model_c{cf:g}_g{g:g}",
            progress=progress,
        )
    return res


def _handling_studies(sw: Path, progress: bool, config: str | None) -> dict[str, Any]:
    from baja_sim.studies.runner import run_sweep

    specs = {
        "slc_skyhook": slc_spec("skyhook", config=config),
        "slc_groundhook": slc_spec("groundhook", config=config),
        "slc_passive": slc_spec("skyhook", gains=(0.0,), c_facs=SLC_PASSIVE_C_FACS, config=config),
        "slc_model": slc_spec("skyhook", gains=(8000.0,), c_facs=(0.5,), damper="model", config=config),
    }
    return {name: run_sweep(spec, sw / name, progress=progress) for name, spec in specs.items()}


def _combined_studies(out: Path, ride_skyhook: Sequence[Record], config: str | None) -> dict[str, Any]:
    """The open question's candidates on the combined scenarios, cached run by run in a JSON file."""
    from baja_sim.api import ControlChoice, control_settings, load_vehicle
    from baja_sim.studies import combined as C

    best_sky = best(ride_skyhook)
    best_passive = best(passive_line(ride_skyhook))["c_fac"]
    cands = C.default_candidates(best_passive, (best_sky["c_fac"], best_sky["gain_nspm"]))
    cache = out / ("combined.json" if config is None else f"combined-{Path(config).stem}.json")
    done = json.loads(cache.read_text()) if cache.exists() else {}
    vp = load_vehicle(config)
    settings = control_settings(ControlChoice("skyhook", damper="ideal", estimator="truth"))
    with_sensors = C.Candidate("decision 0/4000 @ 7.5 % (sensors + estimator)", 0.075, "decision", 4000.0, 0.0)
    for name in C.SCENARIOS:
        cs = C.combined_scenario(name)
        rows = done.get(name, [])
        have = {r["label"] for r in rows}
        todo = [(c, "truth") for c in cands if c.label not in have]
        if with_sensors.label not in have:
            todo.append((with_sensors, "sensors"))
        for cand, est in todo:
            rows.append(C.run_candidate(cs, cand, vp, settings, estimator=est))
            done[name] = rows
            cache.write_text(json.dumps(done, indent=1))  # each run kept as soon as it is done: resumable
        done[name] = rows
    # A setting whose car spun out of the lane change has no ride figures: listed apart.
    return {
        "combined": {k: [r for r in rows if not r.get("left_course")] for k, rows in done.items()},
        "combined_left_course": {k: [r for r in rows if r.get("left_course")] for k, rows in done.items()},
    }


def merged_vehicle_file(files: Sequence[Path], out: Path) -> Path:
    """The car of ``files`` (config/vehicle.yaml, then the overlays in order, later files
    winning) as one complete vehicle file in ``out`` named by its content hash (so the
    resumable sweeps are keyed by the car); ConfigError for a file name with a newline or
    control character (it would end the header comment)."""
    import hashlib

    from baja_control.errors import ConfigError, brief
    from baja_control.params import dump_params, load_params_files
    from baja_sim.calibrate.fragment import atomic_write
    from baja_sim.vehicle_params import VehicleParams

    for f in files:
        if any(ord(c) < 0x20 or ord(c) == 0x7F for c in str(f)):
            raise ConfigError(f"--vehicle: {brief(str(f))} holds a newline or control character; expected a file name")
    vp = load_params_files(list(files), VehicleParams, "vehicle_simulator")
    over = ", then ".join(str(f) for f in files[1:]) + (", later files winning" if len(files) > 2 else "")
    text = f"# {files[0]} with {over} over it (written by baja report study --vehicle)\n" + dump_params(
        vp, "vehicle_simulator"
    )
    path = out / f"vehicle-{hashlib.sha1(text.encode()).hexdigest()[:12]}.yaml"
    if not path.exists():
        atomic_write(path, text, force=False)
    return path
