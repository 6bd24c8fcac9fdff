"""The seed's simulated Ch. 5 results as the validation of an identified vehicle.

The full study grids of ``baja report seed`` take minutes per vehicle; here a coarser
grid of the same studies (:data:`QUICK_GRID`, ideal forces on true states, the batch
kernel of :mod:`baja_sim.studies.batch_control`, records exactly as
:func:`baja_sim.studies.sweep.evaluate_points` gives them) runs many vehicles in one
kernel call, so that

- :func:`table51_figures` puts the Table 5-1 figures of the base ("before"), the
  identified ("after") and every ensemble member beside the seed's;
- :func:`sensitivity` says which fitted parameter moves which figure by how much (forward
  differences of +10 % of each parameter's plausible range around the identified set,
  also scaled to the parameter's posterior 1-sigma);
- :func:`ensemble_checks` evaluates every trend check of
  :func:`baja_sim.studies.seed_report.trend_checks` on every member: which of the seed's
  conclusions hold across the whole ensemble.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from baja_sim.api import SweepSpec

#: The coarse study grid: name -> list of (test, law, gains, c_facs) sub-grids.
QUICK_GRID: dict[str, list[tuple[str, str, tuple[float, ...], tuple[float, ...]]]] = {
    "ride_skyhook": [
        ("ride", "skyhook", (0.0,), (0.0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0)),
        ("ride", "skyhook", (400.0, 800.0, 1200.0, 1600.0, 2400.0, 4000.0), (0.0, 0.075)),
    ],
    "ride_groundhook": [("ride", "groundhook", (0.0, 400.0, 800.0, 2000.0, 4000.0), (0.0, 1.0))],
    "slc_skyhook": [("single_lane_change", "skyhook", (0.0, 4000.0, 8000.0), (0.2, 0.5, 1.0))],
    "slc_groundhook": [("single_lane_change", "groundhook", (0.0, 4000.0, 8000.0), (0.2, 0.5, 1.0))],
    "slc_passive": [("single_lane_change", "skyhook", (0.0,), tuple(round(0.1 * k, 3) for k in range(1, 11)))],
}


#: Table 5-1 figures: name -> (seed value, extractor of our value from a results dict).
def _fig_defs() -> dict[str, tuple[float, Callable[[dict], float]]]:
    from baja_sim.studies.seed_report import SEED, SEED_PER_WHEEL, _at, _best

    S = {k: v[0] for k, v in SEED.items()}
    W = {k: v[0] for k, v in SEED_PER_WHEEL.items()}

    def passive(r):
        return [x for x in r["ride_skyhook"] if x["gain_nspm"] == 0.0]

    def sky(r):
        return _best(r["ride_skyhook"], where=lambda x: x["gain_nspm"] > 0.0)

    def gnd0(r):
        return _best(r["ride_groundhook"], where=lambda x: x["gain_nspm"] > 0.0 and x["c_fac"] == 0.0)

    def slc(r, c, g):
        return _at(r["slc_skyhook"], c, g)

    return {
        "ride baseline Wb [m/s^2]": (
            S["ride_baseline_sim"],
            lambda r: _at(r["ride_skyhook"], 1.0, 0.0)["weighted_rms_wb"],
        ),
        "passive optimum c_fac [%]": (100 * S["passive_opt_c_fac"], lambda r: 100 * _best(passive(r))["c_fac"]),
        "passive optimum Wb [m/s^2]": (S["passive_opt_wb"], lambda r: _best(passive(r))["weighted_rms_wb"]),
        "passive 7.5 % Wb [m/s^2]": (
            S["passive_opt_wb"],
            lambda r: _at(r["ride_skyhook"], 0.075, 0.0)["weighted_rms_wb"],
        ),
        "passive 20 % Wb [m/s^2]": (S["passive_20_wb"], lambda r: _at(r["ride_skyhook"], 0.2, 0.0)["weighted_rms_wb"]),
        "skyhook optimum G [N s/m]": (S["skyhook_opt_gain"], lambda r: sky(r)["gain_nspm"]),
        "skyhook optimum c_fac [%]": (100 * S["skyhook_opt_c_fac"], lambda r: 100 * sky(r)["c_fac"]),
        "skyhook optimum Wb [m/s^2]": (S["skyhook_opt_wb"], lambda r: sky(r)["weighted_rms_wb"]),
        "skyhook 1200 @ 0 % Wb [m/s^2]": (
            S["skyhook_opt_wb"],
            lambda r: _at(r["ride_skyhook"], 0.0, 1200.0)["weighted_rms_wb"],
        ),
        "groundhook optimum @ 0 % G [N s/m]": (S["groundhook_opt_gain"], lambda r: gnd0(r)["gain_nspm"]),
        "groundhook optimum @ 0 % Wb [m/s^2]": (S["groundhook_opt_wb"], lambda r: gnd0(r)["weighted_rms_wb"]),
        "full passive + groundhook 4000 Wb [m/s^2]": (
            S["groundhook_full_4000_wb"],
            lambda r: _at(r["ride_groundhook"], 1.0, 4000.0)["weighted_rms_wb"],
        ),
        "RR wheel RMS baseline [m/s^2]": (
            S["wheel_rr_baseline"],
            lambda r: _at(r["ride_skyhook"], 1.0, 0.0)["wheel_rms_lp20hz"][3],
        ),
        "RR wheel RMS 7.5 % [m/s^2]": (
            S["wheel_rr_passive_opt"],
            lambda r: _at(r["ride_skyhook"], 0.075, 0.0)["wheel_rms_lp20hz"][3],
        ),
        "SLC baseline yaw rate [deg/s]": (S["slc_baseline_yaw_rate"], lambda r: slc(r, 1.0, 0.0)["yaw_rate_max_deg_s"]),
        "SLC baseline a_y [g]": (S["slc_baseline_ay_g"], lambda r: slc(r, 1.0, 0.0)["lateral_accel_max_g"]),
        "SLC baseline contact loss, sum of 4 [%]": (
            float(sum(W["slc_baseline_contact_loss"])),
            lambda r: float(sum(slc(r, 1.0, 0.0)["contact_loss_pct"])),
        ),
        "SLC baseline separation, sum of 4 [%]": (
            float(sum(W["slc_baseline_contact_loss"])),
            lambda r: float(sum(slc(r, 1.0, 0.0).get("separation_pct", [np.nan]))),
        ),
        "SLC 20 % yaw rate [deg/s]": (S["slc_20_yaw_rate"], lambda r: slc(r, 0.2, 0.0)["yaw_rate_max_deg_s"]),
        "SLC 50 % + 8000 contact loss, sum of 4 [%]": (
            float(sum(W["slc_50_8000_contact_loss"])),
            lambda r: float(sum(slc(r, 0.5, 8000.0)["contact_loss_pct"])),
        ),
    }


def figure_names() -> list[str]:
    return list(_fig_defs())


def table51_figures(res: dict) -> dict[str, float]:
    return {k: float(f(res)) for k, (_, f) in _fig_defs().items()}


def seed_figures() -> dict[str, float]:
    return {k: float(s) for k, (s, _) in _fig_defs().items()}


def quick_studies(
    vehicles: Sequence, duration_s: float = 20.0, chunk: int = 16, progress: Callable[[str], None] | None = None
) -> list[dict[str, list[dict]]]:
    """The :data:`QUICK_GRID` studies for each VehicleParams in ``vehicles``: one results
    dict per vehicle, keyed as :func:`baja_sim.studies.seed_report.run_studies` keys them."""
    from baja_sim.calibrate.experiments import fixed_road_scenario, with_c_fac
    from baja_sim.studies.batch_control import BatchControl, simulate_controlled_batch
    from baja_sim.studies.sweep import KernelChunk, KernelContext, kernel_fields, kernel_records, point_settings

    out: list[dict[str, list[dict]]] = [{name: [] for name in QUICK_GRID} for _ in vehicles]
    cfac_cache: dict[tuple[int, float], Any] = {}

    def vp(m: int, c: float):
        if (m, c) not in cfac_cache:
            cfac_cache[(m, c)] = with_c_fac(vehicles[m], c)
        return cfac_cache[(m, c)]

    for name, grids in QUICK_GRID.items():
        for test, law, gains, c_facs in grids:
            spec = SweepSpec(test, law, gains, c_facs, duration_s=duration_s)
            ctx = KernelContext(spec)
            # every vehicle on the first one's effective road, whatever chunk it runs in
            ctx.scenario = fixed_road_scenario(ctx.scenario, vehicles[0])
            pts = spec.points()
            pairs = [(m, p) for m in range(len(vehicles)) for p in pts]
            for j in range(0, len(pairs), chunk):
                part = pairs[j : j + chunk]
                points = [p for _, p in part]
                settings = point_settings(spec, points, base=ctx.base)
                params = [vp(m, p.c_fac) for m, p in part]
                controls = [BatchControl.from_settings(st) for st in settings]
                traces = simulate_controlled_batch(
                    ctx.scenario,
                    params,
                    controls,
                    control_period_s=settings[0].control.period_s,
                    latency_s=settings[0].latency_s,
                    fields=kernel_fields(spec, keep=False),
                )
                recs = kernel_records(spec, KernelChunk(points, params, controls, traces, ctx.scenario), keep=False)
                for (m, _), r in zip(part, recs):
                    out[m][name].append(r)
                del traces
            if progress:
                progress(f"validation: {name} ({test}, {law}) done for {len(vehicles)} vehicles")
    return out


@dataclass
class Validation:
    labels: list[str]  # one per vehicle: 'before', 'after', 'member 1', ...
    figures: list[dict[str, float]]
    checks: list[list[Any]]  # per vehicle: list of seed_report.Check
    sensitivity: list[dict[str, Any]]
    step_fraction: float

    def table_rows(self) -> list[dict[str, Any]]:
        seed = seed_figures()
        ens = [f for lab, f in zip(self.labels, self.figures) if lab == "after" or lab.startswith("member")]
        rows = []
        for k in figure_names():
            vals = [f[k] for f in ens]
            rows.append(
                {
                    "figure": k,
                    "seed": seed[k],
                    "before": self._get("before", k),
                    "after": self._get("after", k),
                    "ensemble_min": min(vals) if vals else None,
                    "ensemble_max": max(vals) if vals else None,
                }
            )
        return rows

    def _get(self, label: str, k: str) -> float | None:
        for lab, f in zip(self.labels, self.figures):
            if lab == label:
                return f[k]
        return None

    def conclusions(self) -> list[dict[str, Any]]:
        """Per trend check: holds for before / after / how many ensemble members."""
        names = [c.name for c in self.checks[0]]
        idx_ens = [i for i, lab in enumerate(self.labels) if lab == "after" or lab.startswith("member")]
        out = []
        for j, n in enumerate(names):
            holds = [vehicle_checks[j].holds for vehicle_checks in self.checks]  # per vehicle
            row = {"trend": n, "seed": self.checks[0][j].seed}
            for lab in ("before", "after"):
                if lab in self.labels:
                    row[lab] = holds[self.labels.index(lab)]
                    row[f"{lab}_ours"] = self.checks[self.labels.index(lab)][j].ours
            row["ensemble_holds"] = sum(holds[i] for i in idx_ens)
            row["ensemble_size"] = len(idx_ens)
            out.append(row)
        return out


def sensitivity(
    space,
    u_best: np.ndarray,
    sd_unit: np.ndarray,
    base_fig: dict[str, float],
    perturbed: list[dict[str, float]],
    steps: np.ndarray,
) -> list[dict[str, Any]]:
    """Per figure and parameter: change for a step of ``steps[j]`` of the range, and per 1-sigma."""
    rows = []
    for k in figure_names():
        effects = []
        for j, p in enumerate(space.parameters):
            d = perturbed[j][k] - base_fig[k]
            per_step = d / steps[j] * 0.1  # per +10 % of the range
            effects.append(
                {"parameter": p.key, "per_10pct_range": float(per_step), "per_sigma": float(d / steps[j] * sd_unit[j])}
            )
        effects.sort(key=lambda e: -abs(e["per_sigma"]))
        rows.append({"figure": k, "value": base_fig[k], "effects": effects})
    return rows


def validate(
    space,
    best_u: np.ndarray,
    sd_unit: np.ndarray,
    members_u: Sequence[np.ndarray],
    base_params,
    duration_s: float = 20.0,
    step_fraction: float = 0.1,
    do_sensitivity: bool = True,
    progress: Callable[[str], None] | None = None,
) -> Validation:
    """Quick studies for before / after / members (/ +step of each parameter), and the checks."""
    from baja_sim.studies.seed_report import trend_checks

    labels = ["before", "after"] + [f"member {i + 1}" for i in range(len(members_u))]
    vehicles = [base_params, space.params_unit(best_u)] + [space.params_unit(u) for u in members_u]
    steps = np.zeros(len(space))
    if do_sensitivity:
        for j in range(len(space)):
            u = np.array(best_u, float).copy()
            h = step_fraction if u[j] + step_fraction <= 1.0 else -step_fraction
            u[j] += h
            steps[j] = h
            vehicles.append(space.params_unit(u))
    res = quick_studies(vehicles, duration_s=duration_s, progress=progress)
    figs = [table51_figures(r) for r in res]
    n_main = len(labels)
    checks = [trend_checks(r) for r in res[:n_main]]
    sens = sensitivity(space, best_u, sd_unit, figs[1], figs[n_main:], steps) if do_sensitivity else []
    return Validation(labels, figs[:n_main], checks, sens, step_fraction)


def markdown(v: Validation, duration_s: float) -> list[str]:
    """Report sections: Table 5-1 seed / before / after / ensemble, sensitivity, conclusions."""

    def fmt(x):
        return "-" if x is None else (f"{x:.4g}" if abs(x) < 1000 else f"{x:.0f}")

    n_ens = sum(1 for lab in v.labels if lab == "after" or lab.startswith("member"))
    L = [
        "## Validation against the seed's simulated results (identified vehicle)",
        "",
        (
            f"Coarse grid of the same studies on the batch kernel (ride {duration_s:g} s, ideal forces, true states; "
            "grid in baja_sim/calibrate/validation.py QUICK_GRID; every vehicle on the effective "
            "road of the 'before' car's mean corner load). 'before' = config/vehicle.yaml, "
            "'after' = the identified "
            f"set, ensemble = the identified set and {n_ens - 1} other good fits of the calibration."
        ),
        "",
        "| Table 5-1 figure | seed (ADAMS) | before | after | ensemble range |",
        "|---|---|---|---|---|",
    ]
    for r in v.table_rows():
        L.append(
            f"| {r['figure']} | {fmt(r['seed'])} | {fmt(r['before'])} | {fmt(r['after'])} | "
            f"{fmt(r['ensemble_min'])} .. {fmt(r['ensemble_max'])} |"
        )
    if v.sensitivity:
        L += [
            "",
            "### Sensitivity: which assumed parameter moves which result",
            "",
            (
                f"Forward differences of +{100 * v.step_fraction:g} % of each parameter's plausible range around the "
                "identified set; shown per posterior 1-sigma of the parameter (what its remaining "
                "uncertainty can move), "
                "the three largest per figure (all in the JSON summary). Optimum locations move in grid steps."
            ),
            "",
            "| figure | identified | largest effects (per 1-sigma of the parameter) |",
            "|---|---|---|",
        ]
        for r in v.sensitivity:
            top = "; ".join(f"{e['parameter']} {e['per_sigma']:+.3g}" for e in r["effects"][:3])
            L.append(f"| {r['figure']} | {fmt(r['value'])} | {top} |")
    L += [
        "",
        "### Which of the seed's conclusions hold across the ensemble",
        "",
        "| trend | seed | before | after | holds in ensemble |",
        "|---|---|---|---|---|",
    ]
    for c in v.conclusions():

        def yn(b):
            return "-" if b is None else ("yes" if b else "**no**")

        L.append(
            f"| {c['trend']} | {c['seed']} | {yn(c.get('before'))} | {yn(c.get('after'))} | "
            f"{c['ensemble_holds']} of {c['ensemble_size']} |"
        )
    return L
