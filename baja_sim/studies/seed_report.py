"""``baja report seed``: reproduce the seed's Ch. 5 (Table 5-1) and answer its open question.

:func:`run_studies` runs (resumably, under ``out/sweeps``) the ride grids (skyhook and
groundhook over c_fac x G, ideal forces), the ride optimum with the damper model in the
loop, the single lane change settings of Ch. 5.3.2 (20 % / 50 % / 100 % passive with
0 / 4000 / 8000 N s/m, skyhook and groundhook, and 50 % + 8000 with the damper model), a
passive-only lane change line over c_fac, and the combined-scenario study
(:mod:`baja_sim.studies.combined`). :func:`trend_checks` COMPUTES every trend statement
from those results (nothing is typed in: feed other results, get other verdicts);
:func:`render_markdown` writes the report with the seed's numbers beside ours.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.names import Law
from baja_sim.api import SweepSpec

#: c_fac axis of the ride grids: 2.5 % steps up to 20 % (the seed's optimum is 7.5 %), then 5 %.
RIDE_C_FACS = tuple(
    float(f"{v:.4g}") for v in list(np.arange(0.0, 0.2001, 0.025)) + list(np.arange(0.25, 1.0001, 0.05))
)
SKYHOOK_GAINS = tuple(float(g) for g in range(0, 4001, 200))
GROUNDHOOK_GAINS = tuple(float(g) for g in range(0, 4001, 400))
SLC_C_FACS = (0.2, 0.5, 1.0)
SLC_GAINS = (0.0, 4000.0, 8000.0)
SLC_PASSIVE_C_FACS = tuple(float(f"{v:.3g}") for v in np.arange(0.1, 1.0001, 0.1))

#: The seed's numbers (Ch. 5.2-5.4, Table 5-1): name -> (value, where it stands).
SEED: dict[str, tuple[float, str]] = {
    "ride_baseline_measured": (2.1, "Ch. 5.2.1 measured Wb"),
    "ride_baseline_sim": (2.047, "Ch. 5.2.2.1 simulated baseline Wb"),
    "passive_opt_c_fac": (0.075, "Ch. 5.2.2.1"),
    "passive_opt_wb": (0.9533, "Ch. 5.2.2.1"),
    "passive_20_wb": (1.028, "Ch. 5.4"),
    "skyhook_opt_gain": (1200.0, "Ch. 5.2.2.1"),
    "skyhook_opt_c_fac": (0.0, "Ch. 5.2.2.1"),
    "skyhook_opt_wb": (0.8827, "Ch. 5.2.2.1"),
    "skyhook_model_wb": (1.02, "Ch. 5.2.3 polynomial + Kwok in the loop"),
    "groundhook_opt_wb": (1.094, "Ch. 5.2.2.2 at G = 400, c_fac = 0"),
    "groundhook_opt_gain": (400.0, "Ch. 5.2.2.2"),
    "groundhook_full_4000_wb": (2.575, "Ch. 5.2.2.2 full passive + G 4000"),
    "groundhook_full_4000_wheel_rr": (29.0, "Ch. 5.2.2.2"),
    "wheel_rr_passive_opt": (38.73, "Ch. 5.2.2.1"),
    "wheel_rr_skyhook_opt": (39.06, "Ch. 5.2.2.1"),
    "wheel_rr_baseline": (31.25, "Ch. 5.2.2.1"),
    "slc_baseline_yaw_rate": (62.0, "Ch. 5.3.2.1"),
    "slc_baseline_yaw": (35.0, "Ch. 5.3.2.1"),
    "slc_baseline_ax_g": (0.60, "Ch. 5.3.2.1"),
    "slc_baseline_ay_g": (0.91, "Ch. 5.3.2.1"),
    "slc_20_yaw_rate": (88.0, "Ch. 5.3.2.1"),
    "slc_20_yaw": (50.0, "Ch. 5.3.2.1"),
    "slc_20_ay_g": (1.0, "Ch. 5.3.2.1 (> 1 g)"),
    "slc_model_roll": (30.0, "Ch. 5.3.3.2 (second roll almost -30 deg)"),
}

#: The seed's per-wheel numbers: name -> ((FL, FR, RL, RR), where it stands).
SEED_PER_WHEEL: dict[str, tuple[tuple[float, float, float, float], str]] = {
    "slc_baseline_contact_loss": ((0.0, 6.0, 6.0, 12.0), "Ch. 5.3.3.1 (FL, FR, RL, RR)"),
    "slc_50_8000_contact_loss": ((0.0, 0.0, 6.0, 0.0), "Ch. 5.3.3.1"),
}


def ride_spec(
    control: str, gains, damper: str = "ideal", c_facs=RIDE_C_FACS, duration_s: float = 20.0, config: str | None = None
) -> SweepSpec:
    return SweepSpec("ride", control, tuple(gains), tuple(c_facs), damper=damper, duration_s=duration_s, config=config)


def slc_spec(
    control: str, gains=SLC_GAINS, c_facs=SLC_C_FACS, damper: str = "ideal", config: str | None = None
) -> SweepSpec:
    return SweepSpec("single_lane_change", control, tuple(gains), tuple(c_facs), damper=damper, config=config)


def _best(recs, metric="weighted_rms_wb", where: Callable[[dict], bool] = lambda r: True) -> dict:
    sel = [r for r in recs if where(r)]
    return min(sel, key=lambda r: r[metric])


def _at(recs, c_fac: float, gain: float) -> dict:
    for r in recs:
        if abs(r["c_fac"] - c_fac) < 1e-9 and abs(r["gain"] - gain) < 1e-9:
            return r
    raise KeyError(f"no record at c_fac={c_fac}, gain={gain}")


def run_studies(
    out: Path, progress: bool = True, duration_s: float = 20.0, executor: str = "local", config: str | None = None
) -> dict:
    """Run (or resume) every study; returns the results dict the checks and report read.

    ``config``: the vehicle parameter file (default config/vehicle.yaml); the sweeps are
    keyed by it, the combined-scenario cache is one file per vehicle file.
    """
    from baja_sim.api import ControlChoice, control_settings, load_vehicle
    from baja_sim.studies import combined as C
    from baja_sim.studies.runner import run_sweep

    sw = out / "sweeps"
    res: dict[str, Any] = {}
    res["ride_skyhook"] = run_sweep(
        ride_spec("skyhook", SKYHOOK_GAINS, duration_s=duration_s, config=config),
        sw / "ride_skyhook",
        executor=executor,
        progress=progress,
    )
    res["ride_groundhook"] = run_sweep(
        ride_spec("groundhook", GROUNDHOOK_GAINS, duration_s=duration_s, config=config),
        sw / "ride_groundhook",
        executor=executor,
        progress=progress,
    )
    best_sky = _best(res["ride_skyhook"])
    model_pts = sorted({(0.0, 1200.0), (0.0, 0.0), (best_sky["c_fac"], best_sky["gain"])})
    res["ride_model"] = []
    for cf, g in model_pts:  # one directory per point: a sweep directory holds one grid
        res["ride_model"] += run_sweep(
            ride_spec("skyhook", (g,), damper="model", c_facs=(cf,), duration_s=duration_s, config=config),
            sw / f"ride_model_c{cf:g}_g{g:g}",
            progress=progress,
        )
    res["slc_skyhook"] = run_sweep(slc_spec("skyhook", config=config), sw / "slc_skyhook", progress=progress)
    res["slc_groundhook"] = run_sweep(slc_spec("groundhook", config=config), sw / "slc_groundhook", progress=progress)
    res["slc_passive"] = run_sweep(
        slc_spec("skyhook", gains=(0.0,), c_facs=SLC_PASSIVE_C_FACS, config=config),
        sw / "slc_passive",
        progress=progress,
    )
    res["slc_model"] = run_sweep(
        slc_spec("skyhook", gains=(8000.0,), c_facs=(0.5,), damper="model", config=config),
        sw / "slc_model",
        progress=progress,
    )
    # combined scenarios (the open question)
    passive_line = [r for r in res["ride_skyhook"] if r["gain"] == 0.0]
    best_passive = _best(passive_line)["c_fac"]
    cands = C.default_candidates(best_passive, (best_sky["c_fac"], best_sky["gain"]))
    cache = out / ("combined.json" if config is None else f"combined-{Path(config).stem}.json")
    done = json.loads(cache.read_text()) if cache.exists() else {}
    vp = load_vehicle(config)
    settings = control_settings(ControlChoice("skyhook", damper="ideal", estimator="truth"))
    for name in C.SCENARIOS:
        cs = C.combined_scenario(name)
        rows = done.get(name, [])
        have = {r["label"] for r in rows}
        todo = [(c, "truth") for c in cands if c.label not in have]
        dec_s = C.Candidate("decision 0/4000 @ 7.5 % (sensors + estimator)", 0.075, "decision", 4000.0, 0.0)
        if dec_s.label not in have:
            todo.append((dec_s, "sensors"))
        for cand, est in todo:
            rows.append(C.run_candidate(cs, cand, vp, settings, estimator=est))
            done[name] = rows
            cache.write_text(json.dumps(done, indent=1))
        done[name] = rows
    # A setting whose car spun out of the lane change has no ride figures: listed apart.
    res["combined"] = {k: [r for r in rows if not r.get("left_course")] for k, rows in done.items()}
    res["combined_left_course"] = {k: [r for r in rows if r.get("left_course")] for k, rows in done.items()}
    return res


# ----------------------------------------------------------------------------- checks


@dataclass(frozen=True)
class Check:
    name: str
    seed: str  # the seed's statement
    ours: str  # what our results show (computed)
    holds: bool


def _fmt(v: float, nd: int = 3) -> str:
    return f"{v:.{nd}g}" if abs(v) < 1000 else f"{v:.0f}"


def trend_checks(res: dict) -> list[Check]:
    """Every trend statement of the seed's Ch. 5, evaluated on ``res``."""
    checks: list[Check] = []
    sky, gnd = res["ride_skyhook"], res["ride_groundhook"]
    passive = sorted([r for r in sky if r["gain"] == 0.0], key=lambda r: r["c_fac"])
    cf = np.array([r["c_fac"] for r in passive])
    wb = np.array([r["weighted_rms_wb"] for r in passive])
    i = int(np.argmin(wb))
    base = _at(sky, 1.0, 0.0)
    checks.append(
        Check(
            "passive optimum at low damping",
            "Wb falls as passive damping is reduced, to an optimum at about 7.5 % (0.9533 vs 2.047 m/s^2)",
            (
                f"optimum at c_fac = {cf[i] * 100:g} % with Wb = {_fmt(wb[i])} m/s^2 "
                f"(baseline {_fmt(base['weighted_rms_wb'])})"
            ),
            bool(cf[i] <= 0.2 and wb[i] < base["weighted_rms_wb"]),
        )
    )
    interior = 0 < i
    checks.append(
        Check(
            "below the passive optimum ride deteriorates (wheel hop)",
            "lowering passive damping beyond the optimum makes ride worse",
            (
                f"Wb at c_fac = 0: {_fmt(wb[0])} vs {_fmt(wb[i])} at the optimum"
                if interior
                else f"no interior optimum: the lowest c_fac on the grid ({cf[0] * 100:g} %) is the best, "
                f"Wb = {_fmt(wb[0])}"
            ),
            bool(interior and wb[0] > wb[i]),
        )
    )
    best_sky = _best(sky, where=lambda r: r["gain"] > 0.0)
    gain_pct = 100.0 * (1.0 - best_sky["weighted_rms_wb"] / wb[i])
    checks.append(
        Check(
            "skyhook beats the best passive, by a small margin",
            "best skyhook (G 1200, c_fac 0) 0.8827 vs best passive 0.9533: 7.4 % better",
            f"best skyhook G = {best_sky['gain']:g} N s/m at c_fac = {best_sky['c_fac'] * 100:g} %: "
            f"Wb = {_fmt(best_sky['weighted_rms_wb'])}, {abs(gain_pct):.1f} % "
            f"{'better' if gain_pct >= 0 else 'worse'} than the best passive",
            bool(best_sky["weighted_rms_wb"] < wb[i]),
        )
    )
    checks.append(
        Check(
            "skyhook optimum with passive damping removed",
            "the best controlled setting has c_fac = 0",
            f"best skyhook at c_fac = {best_sky['c_fac'] * 100:g} %",
            bool(best_sky["c_fac"] == min(r["c_fac"] for r in sky)),
        )
    )
    c0 = sorted([r for r in sky if r["c_fac"] == best_sky["c_fac"]], key=lambda r: r["gain"])
    g_arr = np.array([r["gain"] for r in c0])
    w_arr = np.array([r["weighted_rms_wb"] for r in c0])
    j = int(np.argmin(w_arr))
    checks.append(
        Check(
            "above the optimal skyhook gain Wb rises slowly",
            "above about 1400 N s/m the Wb slowly increases",
            f"at c_fac = {best_sky['c_fac'] * 100:g} %: optimum G = {g_arr[j]:g}, Wb at G = {g_arr[-1]:g} is "
            f"{_fmt(w_arr[-1])} ({100 * (w_arr[-1] / w_arr[j] - 1):+.1f} %)",
            bool(j < len(g_arr) - 1 and w_arr[-1] > w_arr[j] and w_arr[-1] < 1.5 * w_arr[j]),
        )
    )

    def w_rr(r):
        return r["wheel_rms_lp20hz"][3]

    p_opt = passive[i]
    rel = w_rr(best_sky) / w_rr(_at(sky, best_sky["c_fac"], 0.0)) - 1.0
    checks.append(
        Check(
            "skyhook barely changes wheel acceleration",
            "RR wheel 38.73 (7.5 % passive) vs 39.06 (skyhook 1200): skyhook's effect on the wheels is negligible",
            f"RR wheel {_fmt(w_rr(_at(sky, best_sky['c_fac'], 0.0)))} at G = 0 vs "
            f"{_fmt(w_rr(best_sky))} at the skyhook optimum "
            f"({100 * rel:+.1f} %)",
            bool(abs(rel) < 0.10),
        )
    )
    checks.append(
        Check(
            "more passive damping, less wheel acceleration",
            "RR wheel 31.25 (baseline) < 38.73 (7.5 %)",
            f"RR wheel {_fmt(w_rr(base))} (baseline) vs {_fmt(w_rr(p_opt))} at the passive optimum",
            bool(w_rr(base) < w_rr(p_opt)),
        )
    )
    best_gnd = _best(gnd, where=lambda r: r["gain"] > 0.0 and r["c_fac"] == min(x["c_fac"] for x in gnd))
    checks.append(
        Check(
            "groundhook does not beat the passive optimum on ride",
            "best pure groundhook 1.094 (G 400, c_fac 0) > best passive 0.9533",
            f"best groundhook at c_fac = 0: G = {best_gnd['gain']:g}, Wb = "
            f"{_fmt(best_gnd['weighted_rms_wb'])} vs passive "
            f"{_fmt(wb[i])}",
            bool(best_gnd["weighted_rms_wb"] > wb[i]),
        )
    )
    g0 = sorted([r for r in gnd if r["c_fac"] == min(x["c_fac"] for x in gnd)], key=lambda r: r["gain"])
    gw = [r["weighted_rms_wb"] for r in g0]
    k = int(np.argmin(gw))
    g_opt_pos = g0[k:]
    rho_g = (
        _spearman([r["gain"] for r in g_opt_pos], [r["weighted_rms_wb"] for r in g_opt_pos])
        if len(g_opt_pos) > 2
        else 0.0
    )
    checks.append(
        Check(
            "pure groundhook: more gain, worse ride (beyond its optimum)",
            "pure groundhook deteriorates ride with increased gains",
            f"c_fac = 0: Wb {_fmt(gw[k])} at G = {g0[k]['gain']:g} -> {_fmt(gw[-1])} at G = {g0[-1]['gain']:g}; "
            f"rank correlation of Wb with G from there: {rho_g:+.2f}",
            bool(gw[-1] > gw[k] and rho_g > 0.8),
        )
    )
    cfs = sorted({r["c_fac"] for r in gnd})
    gmax = max(r["gain"] for r in gnd)
    fewer = [w_rr(_at(gnd, c, gmax)) < w_rr(_at(gnd, c, 0.0)) for c in cfs]
    checks.append(
        Check(
            "groundhook reduces wheel acceleration at every passive level",
            (
                "for all passive levels, adding groundhook gives less wheel motion; lowest RR wheel "
                "(29) at full passive + 4000"
            ),
            f"RR wheel lower at G = {gmax:g} than at G = 0 for {sum(fewer)} of {len(cfs)} passive levels",
            bool(all(fewer)),
        )
    )
    full = _at(gnd, 1.0, gmax)
    checks.append(
        Check(
            "full passive + maximum groundhook: worst body acceleration",
            "full passive + G 4000: body Wb 2.575, the highest of the groundhook grid",
            f"Wb {_fmt(full['weighted_rms_wb'])} there; grid maximum {_fmt(max(r['weighted_rms_wb'] for r in gnd))}",
            bool(full["weighted_rms_wb"] >= max(r["weighted_rms_wb"] for r in gnd) - 1e-12),
        )
    )
    # ride with the damper model in the loop
    try:
        mi, ii = _at(res["ride_model"], 0.0, 1200.0), _at(sky, 0.0, 1200.0)
        checks.append(
            Check(
                "damper model in the loop costs ride comfort",
                "skyhook 1200 at c_fac 0: 0.8827 ideal -> 1.02 with the damper models (0 A force when the demand is 0)",
                (
                    f"{_fmt(ii['weighted_rms_wb'])} ideal -> {_fmt(mi['weighted_rms_wb'])} with the "
                    "Bouc-Wen plant and the polynomial inverse"
                ),
                bool(mi["weighted_rms_wb"] > ii["weighted_rms_wb"]),
            )
        )
    except KeyError:
        pass
    # handling
    ss, sg, sp = res["slc_skyhook"], res["slc_groundhook"], res["slc_passive"]
    yb, y20 = _at(ss, 1.0, 0.0), _at(ss, 0.2, 0.0)
    checks.append(
        Check(
            "less passive damping, more yaw rate (no differential)",
            "yaw rate 88 deg/s at 20 % vs 62 deg/s baseline",
            f"{_fmt(y20['yaw_rate_max_deg_s'])} deg/s at 20 % vs {_fmt(yb['yaw_rate_max_deg_s'])} deg/s baseline",
            bool(y20["yaw_rate_max_deg_s"] > yb["yaw_rate_max_deg_s"]),
        )
    )
    spc = sorted(sp, key=lambda r: r["c_fac"])
    rho = _spearman([r["c_fac"] for r in spc], [r["yaw_rate_max_deg_s"] for r in spc])
    checks.append(
        Check(
            "yaw rate falls monotonically with passive damping",
            "(implied by Ch. 5.3.2: lower damping, more roll, rear contact loss, more oversteer)",
            f"Spearman rank correlation of peak yaw rate with c_fac over {len(spc)} passive levels: {rho:+.2f}",
            bool(rho < -0.5),
        )
    )
    checks.append(
        Check(
            "less passive damping, more lateral acceleration",
            "a_y > 1 g at 20 % vs 0.91 g baseline",
            f"{_fmt(y20['lateral_accel_max_g'])} g at 20 % vs {_fmt(yb['lateral_accel_max_g'])} g baseline",
            bool(y20["lateral_accel_max_g"] > yb["lateral_accel_max_g"]),
        )
    )
    h8 = _at(ss, 0.5, 8000.0)

    def cl(r):
        return r["contact_loss_pct"]

    nwb, nw8 = sum(c > 0 for c in cl(yb)), sum(c > 0 for c in cl(h8))
    checks.append(
        Check(
            "50 % + skyhook 8000 keeps the wheels on the ground",
            "contact loss: 3 wheels (baseline) -> 1 wheel (6 % RL)",
            f"wheels losing contact: {nwb} (baseline, total {sum(cl(yb)):.1f} %) -> {nw8} (total {sum(cl(h8)):.1f} %)",
            bool(sum(cl(h8)) < sum(cl(yb)) or (sum(cl(yb)) == 0 and sum(cl(h8)) == 0)),
        )
    )
    roll_red = [
        (_at(ss, c, 8000.0)["roll_max_deg"] < _at(ss, c, 0.0)["roll_max_deg"])
        for c in SLC_C_FACS
        if any(r["c_fac"] == c for r in ss)
    ]
    checks.append(
        Check(
            "skyhook reduces body roll",
            "skyhook with sufficient gain significantly reduces pitch and roll",
            f"peak roll lower with G = 8000 than passive at {sum(roll_red)} of {len(roll_red)} passive levels",
            bool(roll_red and all(roll_red)),
        )
    )
    levels = [c for c in SLC_C_FACS if any(r["c_fac"] == c for r in ss)]
    ay_red = [_at(ss, c, 8000.0)["lateral_accel_max_g"] < _at(ss, c, 0.0)["lateral_accel_max_g"] for c in levels]
    checks.append(
        Check(
            "skyhook lowers the lateral acceleration",
            "skyhook reduces the lateral and longitudinal acceleration (less roll, more contact)",
            f"peak a_y lower with G = 8000 than passive at {sum(ay_red)} of {len(ay_red)} passive levels",
            bool(ay_red and all(ay_red)),
        )
    )
    yaw_red = [_at(ss, c, 8000.0)["yaw_rate_max_deg_s"] < _at(ss, c, 0.0)["yaw_rate_max_deg_s"] for c in levels]
    checks.append(
        Check(
            "skyhook lowers the yaw response (bad for a car without differential)",
            "the controlled component keeps the wheels on the ground, which reduces the directional response",
            f"peak yaw rate lower with G = 8000 than passive at {sum(yaw_red)} of {len(yaw_red)} passive levels ("
            + ", ".join(
                f"{c * 100:g} %: {_at(ss, c, 0.0)['yaw_rate_max_deg_s']:.1f} -> "
                f"{_at(ss, c, 8000.0)['yaw_rate_max_deg_s']:.1f}"
                for c in levels
            )
            + " deg/s)",
            bool(yaw_red and all(yaw_red)),
        )
    )
    gl = [
        sum(cl(_at(sg, c, 8000.0))) <= sum(cl(_at(sg, c, 0.0))) - 1.0
        for c in SLC_C_FACS
        if any(r["c_fac"] == c for r in sg)
    ]
    checks.append(
        Check(
            "groundhook does not improve road contact in the lane change",
            "groundhook cannot increase the duration of road-tyre contact over the same passive level",
            f"groundhook 8000 cuts total contact loss by >= 1 %-point at {sum(gl)} of {len(gl)} passive levels",
            bool(not any(gl)),
        )
    )
    if res.get("slc_model"):
        m = res["slc_model"][0]
        checks.append(
            Check(
                "damper model in the loop spoils the handling optimum",
                "50 % + 8000 with the damper models: oscillatory, roll near -30 deg, wheel hop",
                f"peak roll {_fmt(m['roll_max_deg'])} deg with the model vs {_fmt(h8['roll_max_deg'])} deg ideal; "
                f"contact loss {sum(cl(m)):.1f} % vs {sum(cl(h8)):.1f} %",
                bool(m["roll_max_deg"] > h8["roll_max_deg"] or sum(cl(m)) > sum(cl(h8))),
            )
        )
    checks += combined_checks(res.get("combined", {}))
    return checks


def _spearman(x, y) -> float:
    rx = np.argsort(np.argsort(x)).astype(float)
    ry = np.argsort(np.argsort(y)).astype(float)
    if np.std(rx) == 0 or np.std(ry) == 0:
        return 0.0
    return float(np.corrcoef(rx, ry)[0, 1])


def combined_checks(comb: dict) -> list[Check]:
    from baja_sim.studies.combined import fronts

    out = []
    for name, rows in comb.items():
        if not rows:
            continue
        fr = fronts(rows)
        dec = [
            r
            for r in rows
            if r["law"] == Law.DECISION
            and abs(r["c_fac"] - 0.075) < 1e-9
            and r.get("ride_gain_nspm", 0.0) == 0.0
            and "sensors" not in r["label"]
        ]
        if not dec:
            continue
        others = [r for r in rows if r["law"] != Law.DECISION]
        for d in dec:
            dom = [
                o["label"]
                for o in others
                if o["weighted_rms_wb"] <= d["weighted_rms_wb"]
                and o["roll_max_deg"] <= d["roll_max_deg"]
                and (o["weighted_rms_wb"] < d["weighted_rms_wb"] or o["roll_max_deg"] < d["roll_max_deg"])
            ]
            on = [k for k, labels in fr.items() if d["label"] in labels]
            best_ride = min(others, key=lambda r: r["weighted_rms_wb"])
            best_roll = min(others, key=lambda r: r["roll_max_deg"])
            out.append(
                Check(
                    f"{name}: '{d['label']}' not dominated by a fixed setting (ride vs roll)",
                    "Table 5-1 last row: 'to be investigated'",
                    f"dominated by: {', '.join(dom) or 'none'}; on fronts: {', '.join(on) or 'none'}; Wb "
                    f"{_fmt(d['weighted_rms_wb'])} "
                    f"vs best fixed ride {_fmt(best_ride['weighted_rms_wb'])} ({best_ride['label']}); peak roll "
                    f"{_fmt(d['roll_max_deg'])} deg vs least roll {_fmt(best_roll['roll_max_deg'])} deg "
                    f"({best_roll['label']})",
                    bool(not dom),
                )
            )
    return out


# ----------------------------------------------------------------------------- report


def table_rows(res: dict) -> list[tuple[str, str, str, str]]:
    """(quantity, seed, ours, why they differ) rows of the Table 5-1 reproduction."""
    sky, gnd, ss = res["ride_skyhook"], res["ride_groundhook"], res["slc_skyhook"]
    S = {k: v[0] for k, v in SEED.items()}
    passive = [r for r in sky if r["gain"] == 0.0]
    p_opt = _best(passive)
    s_opt = _best(sky, where=lambda r: r["gain"] > 0.0)
    g_opt = _best(gnd, where=lambda r: r["gain"] > 0.0 and r["c_fac"] == 0.0)
    base = _at(sky, 1.0, 0.0)

    def wrr(r):
        return r["wheel_rms_lp20hz"][3]

    rows = []
    ROAD = (
        "road: 10 m measured CRG mirror-repeated vs the seed's full profilometer track, "
        "constant 25 km/h vs its filtered 23-26 km/h"
    )
    CURVE = (
        "passive damper curves (Fig. 4-19 not in the text) are assumed and scaled to the 2.1 m/s^2 baseline; "
        "at low c_fac our model keeps only the tyre damping, while the seed's ADAMS model keeps joint friction and "
        "bush hysteresis (Ch. 5.1 says such passive damping is always present) and the gas-spring seal friction, "
        "so its ride at 0-20 % cannot fall as far as ours"
    )
    GEOM = (
        "geometry: prismatic wheel guidance, constant installation ratios, assumed "
        "wheelbase/unsprung masses; PAC89 point-contact tyre"
    )
    rows.append(
        (
            "ride baseline Wb (c_fac 1, G 0) [m/s^2]",
            f"{S['ride_baseline_sim']} (measured {S['ride_baseline_measured']})",
            _fmt(base["weighted_rms_wb"], 4),
            "calibrated to the measured 2.1 (config/vehicle.yaml)",
        )
    )
    rows.append(
        (
            "optimal passive: c_fac / Wb",
            f"7.5 % / {S['passive_opt_wb']}",
            f"{p_opt['c_fac'] * 100:g} % / {_fmt(p_opt['weighted_rms_wb'], 4)}",
            f"{CURVE}; {ROAD}",
        )
    )
    r75 = _at(sky, 0.075, 0.0)
    rows.append(
        (
            "passive 7.5 % / 20 % Wb",
            f"{S['passive_opt_wb']} / {S['passive_20_wb']}",
            f"{_fmt(r75['weighted_rms_wb'], 4)} / {_fmt(_at(sky, 0.2, 0.0)['weighted_rms_wb'], 4)}",
            CURVE,
        )
    )
    rows.append(
        (
            "optimal skyhook (ideal forces): c_fac / G / Wb",
            f"0 % / 1200 / {S['skyhook_opt_wb']}",
            f"{s_opt['c_fac'] * 100:g} % / {s_opt['gain']:g} / {_fmt(s_opt['weighted_rms_wb'], 4)}",
            (
                "same causes: with less residual damping our optimum needs less gain; skyhook on "
                "true states at 100 Hz with one period latency (the seed's co-simulation step is not "
                f"given); {GEOM}"
            ),
        )
    )
    try:
        rows.append(
            (
                "skyhook 1200 @ 0 %: ideal / damper model Wb",
                f"{S['skyhook_opt_wb']} / {S['skyhook_model_wb']}",
                (
                    f"{_fmt(_at(sky, 0.0, 1200.0)['weighted_rms_wb'], 4)} / "
                    f"{_fmt(_at(res['ride_model'], 0.0, 1200.0)['weighted_rms_wb'], 4)}"
                ),
                (
                    "our plant is the current-interpolated Bouc-Wen with a coil lag, inverted by the "
                    "Table 3-14 polynomial; "
                    "the seed's plant was the polynomial itself with the 0 A Kwok model"
                ),
            )
        )
    except KeyError:
        pass
    rows.append(
        (
            "optimal groundhook @ 0 %: G / Wb",
            f"400 / {S['groundhook_opt_wb']}",
            f"{g_opt['gain']:g} / {_fmt(g_opt['weighted_rms_wb'], 4)}",
            f"{CURVE}; {GEOM}",
        )
    )
    f4 = _at(gnd, 1.0, 4000.0) if any(r["c_fac"] == 1.0 and r["gain"] == 4000.0 for r in gnd) else None
    if f4:
        rows.append(
            (
                "full passive + groundhook 4000: body Wb / RR wheel",
                f"{S['groundhook_full_4000_wb']} / {S['groundhook_full_4000_wheel_rr']}",
                f"{_fmt(f4['weighted_rms_wb'], 4)} / {_fmt(wrr(f4), 4)}",
                "ideal forces clipped at -2.6/+2.3 kN (Ch. 5.3.3.2 limits); wheel RMS after the seed's 20 Hz low-pass",
            )
        )
    rows.append(
        (
            "RR wheel RMS: 7.5 % / skyhook opt / baseline [m/s^2]",
            f"{S['wheel_rr_passive_opt']} / {S['wheel_rr_skyhook_opt']} / {S['wheel_rr_baseline']}",
            f"{_fmt(wrr(r75), 4)} / {_fmt(wrr(s_opt), 4)} / {_fmt(wrr(base), 4)}",
            f"unsprung masses and tyre damping are assumptions; {ROAD}",
        )
    )
    yb, y20, h8 = _at(ss, 1.0, 0.0), _at(ss, 0.2, 0.0), _at(ss, 0.5, 8000.0)

    def cl(r):
        return "/".join(f"{c:.0f}" for c in r["contact_loss_pct"])

    rows.append(
        (
            "SLC baseline: yaw rate [deg/s] / yaw [deg] / a_x / a_y [g]",
            (
                f"{S['slc_baseline_yaw_rate']} / {S['slc_baseline_yaw']} / {S['slc_baseline_ax_g']} / "
                f"{S['slc_baseline_ay_g']}"
            ),
            (
                f"{_fmt(yb['yaw_rate_max_deg_s'])} / {_fmt(yb['yaw_max_deg'])} / "
                f"{_fmt(yb['longitudinal_accel_max_g'])} / {_fmt(yb['lateral_accel_max_g'])}"
            ),
            (
                "steering ratio (rack mm to road-wheel angle) is an assumption; Ackermann kinematic "
                "steering, no compliance; "
                "open-loop rack sine as the seed"
            ),
        )
    )
    rows.append(
        (
            "SLC baseline contact loss (Fz < 10 N) FL/FR/RL/RR [%]",
            "0/6/6/12",
            cl(yb),
            (
                "our stiff baseline rolls less (prismatic wheel guidance puts the roll centre at the "
                "ground, the anti-roll "
                "geometry and roll stiffness are assumptions), so no wheel unloads fully; Fz = 0 "
                "samples over the 6 s run"
            ),
        )
    )
    rows.append(
        (
            "SLC 20 % passive: yaw rate / yaw / a_y",
            f"{S['slc_20_yaw_rate']} / {S['slc_20_yaw']} / > 1 g",
            f"{_fmt(y20['yaw_rate_max_deg_s'])} / {_fmt(y20['yaw_max_deg'])} / {_fmt(y20['lateral_accel_max_g'])}",
            "locked rear axle modelled (no differential); roll stiffness and CoM height drive the rear lift-off",
        )
    )
    rows.append(("SLC 50 % + skyhook 8000: contact loss (Fz < 10 N) FL/FR/RL/RR [%]", "0/0/6/0", cl(h8), GEOM))
    if res.get("slc_model"):
        m = res["slc_model"][0]
        rows.append(
            (
                "SLC 50 % + 8000 with damper model: peak roll [deg]",
                "about 30 (oscillatory, wheel hop)",
                f"{_fmt(m['roll_max_deg'])} (ideal {_fmt(h8['roll_max_deg'])})",
                "Bouc-Wen plant saturates near 2.3-2.6 kN like the seed's; our inverse is the same polynomial",
            )
        )
    return rows


def render_markdown(res: dict, checks: list[Check], figures: dict[str, list[str]], out_dir: Path) -> str:
    from baja_sim.studies.combined import fronts

    L = ["# Seed Ch. 5 reproduction: passive factor x gain sweeps, Table 5-1, and the open question", ""]
    L += [
        (
            "All results computed by `baja report seed` (this file is generated; the trend "
            "verdicts below are evaluated "
            "from the results, not written by hand)."
        ),
        "",
    ]
    L += [
        "## Table 5-1, the seed's numbers beside ours",
        "",
        "| quantity | seed | ours | why they differ |",
        "|---|---|---|---|",
    ]
    for q, s, o, why in table_rows(res):
        L.append(f"| {q} | {s} | {o} | {why} |")
    L += ["", "## Trend checks (computed)", "", "| trend | seed | ours | holds |", "|---|---|---|---|"]
    for c in checks:
        L.append(f"| {c.name} | {c.seed} | {c.ours} | {'yes' if c.holds else '**NO**'} |")
    n_ok = sum(c.holds for c in checks)
    L += ["", f"{n_ok} of {len(checks)} trends hold in our model."]
    failed = [c.name for c in checks if not c.holds]
    if failed:
        L += ["", "Trends that do NOT hold here: " + "; ".join(failed) + "."]
    comb = res.get("combined", {})
    if comb:
        L += ["", "## The open question: decision strategy on combined scenarios", ""]
        L += [
            (
                "Candidates: passive levels, the ride optimum of our skyhook grid, fixed skyhook "
                "gains at the proposed 7.5 %, "
                "the seed's handling optimum (50 % + 8000), and the decision strategy (7.5 % "
                "passive, MR off in ride mode, "
                "skyhook with eq. 60 in handling mode, switched on lateral acceleration / yaw rate / rack rate; "
                "config/control.yaml). Ideal forces; true states unless marked 'sensors + estimator'."
            ),
            "",
        ]
        for name, rows in comb.items():
            fr = fronts(rows)
            L += [
                f"### {name}",
                "",
                (
                    "| setting | Wb on rough [m/s^2] | peak roll [deg] | peak yaw rate [deg/s] | "
                    "contact loss sum [%] | a_y max [g] | mode switches | Pareto (roll / yaw / contact) |"
                ),
                "|---|---|---|---|---|---|---|---|",
            ]
            for r in rows:
                tags = "/".join(
                    "x" if r["label"] in fr[k] else "-"
                    for k in ("ride_vs_roll", "ride_vs_yaw_rate", "ride_vs_contact_loss")
                )
                L.append(
                    f"| {r['label']} | {r['weighted_rms_wb']:.3f} | {r['roll_max_deg']:.2f} | "
                    f"{r['yaw_rate_max_deg_s']:.1f} | "
                    f"{r['handling_contact_loss_total_pct']:.1f} | {r['lateral_accel_max_g']:.2f} | "
                    f"{r['mode_switches']} | {tags} |"
                )
            for r in res.get("combined_left_course", {}).get(name, []):
                L.append(
                    f"| {r['label']} | left the course: spun out of the lane change (peak yaw "
                    f"{r['yaw_max_deg']:.0f} deg, {r['lateral_offset_m']:.1f} m off the line, stopped short of "
                    f"the rough section at x = {r['x_max_m']:.1f} m) | {r['roll_max_deg']:.2f} | "
                    f"{r['yaw_rate_max_deg_s']:.1f} | - | {r['lateral_accel_max_g']:.2f} | - | - |"
                )
            L.append("")
        L += ["### Answer", "", answer(comb), ""]
    L += ["## Figures", ""]
    for k, files in figures.items():
        for f in files:
            L.append(f"![{k}]({Path(f).relative_to(out_dir)})")
    L += [
        "",
        "## Method notes",
        "",
        "- Ride grids: c_fac " + ", ".join(f"{c * 100:g}" for c in RIDE_C_FACS) + " %; skyhook G 0..4000 step 200, "
        "groundhook 0..4000 step 400 N s/m; 20 s on the Belgian block at 25 km/h (defaults of `baja ride`), "
        "Wb after 1 s settling; ideal MR forces on true states clipped to -2.6/+2.3 kN, 100 Hz, one period latency, "
        "in the batched kernel (baja_sim/studies/batch_control.py, proven equal to the "
        "Python closed loop in test/unit/studies).",
        (
            "- Lane change: the seed's rack sine (20 mm, 1.80 s) at 25 km/h on a flat road; "
            "handling runs use the eq. 60 conditions."
        ),
        "- Damper model runs: the Python closed loop with the Bouc-Wen plant and the Table 3-14 polynomial inverse.",
        "",
    ]
    return "\n".join(L)


def answer(comb: dict) -> str:
    """The stated answer, every clause computed from the combined results."""
    from baja_sim.studies.combined import fronts

    parts = []
    n_front = n_total = n_undominated = 0
    for name, rows in comb.items():
        dec = [r for r in rows if r["law"] == Law.DECISION and "sensors" not in r["label"]]
        if not dec:
            continue
        fr = fronts(rows)
        others = [r for r in rows if r["law"] != Law.DECISION]
        p75 = next((o for o in others if o["law"] == Law.PASSIVE and abs(o["c_fac"] - 0.075) < 1e-9), None)
        passives = [o for o in others if o["law"] == Law.PASSIVE]
        for d in dec:
            proposal = abs(d["c_fac"] - 0.075) < 1e-9 and d.get("ride_gain_nspm", 0.0) == 0.0
            n_total += proposal
            n_front += proposal and d["label"] in fr["ride_vs_roll"]
            dominated_by = [
                o["label"]
                for o in others
                if o["weighted_rms_wb"] <= d["weighted_rms_wb"]
                and o["roll_max_deg"] <= d["roll_max_deg"]
                and (o["weighted_rms_wb"] < d["weighted_rms_wb"] or o["roll_max_deg"] < d["roll_max_deg"])
            ]
            n_undominated += proposal and not dominated_by
            txt = (
                f"{name}, {d['label']}: Wb {d['weighted_rms_wb']:.3f} m/s^2, peak roll {d['roll_max_deg']:.2f} deg, "
                f"contact loss {d['handling_contact_loss_total_pct']:.1f} %, yaw rate "
                f"{d['yaw_rate_max_deg_s']:.1f} deg/s, "
                f"{d.get('mode_switches', 0)} mode switches"
            )
            if p75:
                dwb = 100.0 * (d["weighted_rms_wb"] / p75["weighted_rms_wb"] - 1.0)
                droll = 100.0 * (1.0 - d["roll_max_deg"] / p75["roll_max_deg"])
                txt += (
                    f"; against 7.5 % passive alone: ride {abs(dwb):.1f} % {'worse' if dwb > 0 else 'better'}, "
                    f"peak roll {abs(droll):.0f} % {'lower' if droll > 0 else 'higher'}, contact loss "
                    f"{p75['handling_contact_loss_total_pct']:.1f} -> {d['handling_contact_loss_total_pct']:.1f} %"
                )
            if passives:
                yp = max(passives, key=lambda o: o["yaw_rate_max_deg_s"])
                txt += (
                    f"; yaw rate {d['yaw_rate_max_deg_s'] - yp['yaw_rate_max_deg_s']:+.1f} deg/s against the most "
                    f"yaw-responsive passive setting ({yp['label']})"
                )
            txt += (
                (
                    "; dominated on ride vs roll by " + ", ".join(dominated_by)
                    if dominated_by
                    else "; no fixed setting is at least as good on both ride and roll"
                )
                + "; on the fronts: "
                + (", ".join(k for k, v in fr.items() if d["label"] in v) or "none")
                + "."
            )
            parts.append("- " + txt)
    variant = [
        (name, r)
        for name, rows in comb.items()
        for r in rows
        if r["law"] == Law.DECISION and "ride mode = our ride optimum" in r["label"]
    ]
    v_front = sum(r["label"] in fronts(comb[name])["ride_vs_roll"] for name, r in variant)
    head = (
        f"**Answer:** the decision strategy (7.5 % passive, gain switched) is on the ride-vs-roll Pareto front in "
        f"{n_front} of {n_total} (scenario, handling gain) cases and undominated by every fixed setting in "
        f"{n_undominated} of {n_total}. "
        + (
            "So the seed's proposal works in this model: one suspension gives the soft-passive "
            "ride on the rough road and "
            "the high-gain roll control in the manoeuvre, which no fixed setting does. "
            if n_total and n_undominated == n_total
            else "So the seed's proposal does not beat every fixed setting in this model. "
        )
        + (
            f"The same strategy with our own ride optimum as its ride mode "
            f"({variant[0][1]['c_fac'] * 100:g} % passive, "
            f"ride gain {variant[0][1]['ride_gain_nspm']:g} N s/m) is on the ride-vs-roll front "
            f"in {v_front} of {len(variant)} "
            "scenarios: in this model the strategy is right, the 7.5 % is not its best passive level. "
            if variant
            else ""
        )
        + "Whether it is the right choice for the test car without a differential depends on the handling goal: the "
        "yaw-rate figures below show what it gives up against the softest passive settings."
    )
    return head + "\n\n" + "\n".join(parts)


def merged_vehicle_file(fragment: Path, out: Path, base: Path | None = None) -> Path:
    """``base`` (config/vehicle.yaml) with ``fragment`` over it, as one complete vehicle file in
    ``out`` named by its content hash (so the resumable sweeps are keyed by the vehicle)."""
    import hashlib

    from baja_control.params import dump_params, load_params_files
    from baja_sim.calibrate import DEFAULT_VEHICLE
    from baja_sim.calibrate.fragment import atomic_write
    from baja_sim.vehicle_params import VehicleParams

    vp = load_params_files([base or DEFAULT_VEHICLE, fragment], VehicleParams, "vehicle_simulator")
    text = (
        f"# {base or DEFAULT_VEHICLE} with {fragment} over it (written by baja report seed --vehicle)\n"
        + dump_params(vp, "vehicle_simulator")
    )
    path = out / f"vehicle-{hashlib.sha1(text.encode()).hexdigest()[:12]}.yaml"
    if not path.exists():
        atomic_write(path, text, force=False)
    return path


def run_validation(
    vehicle: Path, ensemble: Path | None, duration_s: float = 20.0, sensitivity: bool = True, progress: bool = True
):
    """Quick-grid validation of the identified ``vehicle`` fragment (and its ensemble file)."""
    import sys

    import numpy as np

    from baja_control.params import load_params, load_params_files
    from baja_sim.calibrate import DEFAULT_VEHICLE
    from baja_sim.calibrate.space import ParameterSpace, parse_parameters
    from baja_sim.calibrate.validation import Validation, quick_studies, table51_figures, validate
    from baja_sim.vehicle_params import VehicleParams

    say = (lambda m: print(m, file=sys.stderr, flush=True)) if progress else None
    if ensemble is None:
        base = load_params(DEFAULT_VEHICLE, VehicleParams, "vehicle_simulator")
        after = load_params_files([DEFAULT_VEHICLE, vehicle], VehicleParams, "vehicle_simulator")
        res = quick_studies([base, after], duration_s=duration_s, progress=say)
        return Validation(
            ["before", "after"], [table51_figures(r) for r in res], [trend_checks(r) for r in res], [], 0.1
        )
    doc = _read_ensemble(ensemble)
    base_path = Path(doc.get("base_config") or DEFAULT_VEHICLE)
    base = load_params(base_path, VehicleParams, "vehicle_simulator")
    table = parse_parameters(
        {
            "parameters": [
                {k: r[k] for k in ("key", "lo", "hi", "source") if k in r}
                for r in doc["parameters"]
                if isinstance(r, dict)
            ]
        },
        str(ensemble),
    )
    space = ParameterSpace(table, base)
    from baja_control.errors import FileFormatError
    from baja_sim.calibrate.fit import PRIOR_PRECISION

    try:

        def unit(vals):
            return np.array([p.unit_coordinate(float(vals[p.key])) for p in table])

        best = unit(doc["best"])
        members = [unit(m["values"]) for m in doc["members"][1:]]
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
        space, best, sd_unit, members, base, duration_s=duration_s, do_sensitivity=sensitivity, progress=say
    )


def _read_ensemble(path: Path) -> dict:
    from baja_control.errors import FileFormatError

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


def run_report(
    out: Path,
    progress: bool = True,
    duration_s: float = 20.0,
    executor: str = "local",
    vehicle: Path | None = None,
    ensemble: Path | None = None,
    studies: str = "full",
    validation_duration_s: float = 20.0,
    sensitivity: bool = True,
) -> dict:
    """Run the studies, write figures and ``report.md``; returns a summary dict.

    ``vehicle``: an identified fragment (``baja calibrate``) over config/vehicle.yaml for
    every study; with it the report adds the validation sections (Table 5-1 seed / before /
    after / ensemble, sensitivities, conclusions across the ensemble) from ``ensemble``
    (default: the fragment's ``.ensemble.json`` beside it, if present). ``studies='quick'``
    runs only those validation sections.
    """
    from baja_control.errors import ConfigError
    from baja_sim.calibrate.run import ensemble_path_for

    if studies not in ("full", "quick"):
        raise ConfigError(f"report: studies = {studies!r}; expected 'full' or 'quick'")
    if studies == "quick" and vehicle is None:
        raise ConfigError("report: --studies quick needs --vehicle FILE (it validates an identified vehicle)")
    out.mkdir(parents=True, exist_ok=True)
    config = None
    if vehicle is not None:
        vehicle = Path(vehicle)
        config = str(merged_vehicle_file(vehicle, out))
        if ensemble is None and ensemble_path_for(vehicle).exists():
            ensemble = ensemble_path_for(vehicle)
    summary: dict[str, Any] = {"report": str(out / "report.md"), "vehicle": config}
    md_parts: list[str] = []
    if studies == "full":
        summary.update(_full_report(out, progress, duration_s, executor, config, md_parts))
    else:
        md_parts.append("# Seed Ch. 5 validation of an identified vehicle (quick grid)\n")
    if vehicle is not None:
        from baja_sim.calibrate.validation import markdown

        v = run_validation(vehicle, Path(ensemble) if ensemble else None, validation_duration_s, sensitivity, progress)
        md_parts.append(
            "\n".join(
                [
                    "",
                    (
                        f"Vehicle: {vehicle} over config/vehicle.yaml (merged: {config}); ensemble: "
                        f"{ensemble or 'none'}."
                    ),
                    "",
                ]
                + markdown(v, validation_duration_s)
            )
            + "\n"
        )
        summary["validation"] = {
            "table": v.table_rows(),
            "conclusions": v.conclusions(),
            "sensitivity": v.sensitivity,
            "labels": v.labels,
        }
    from baja_sim.calibrate.fragment import atomic_write

    atomic_write(out / "report.md", "\n".join(md_parts), force=True)  # the report is this tool's own output
    return summary


def _full_report(
    out: Path, progress: bool, duration_s: float, executor: str, config: str | None, md_parts: list[str]
) -> dict:
    from baja_sim.studies.figures import handling_figures, ride_figures

    out.mkdir(parents=True, exist_ok=True)
    res = run_studies(out, progress=progress, duration_s=duration_s, executor=executor, config=config)
    fig_dir = out / "figures" if config is None else out / f"figures-{Path(config).stem}"
    figs = {
        "ride skyhook (Fig. 5-6, 5-7)": [
            str(Path(p)) for p in ride_figures(res["ride_skyhook"], fig_dir / "skyhook", "ride, skyhook, ideal forces")
        ],
        "ride groundhook (Fig. 5-8, 5-9)": ride_figures(
            res["ride_groundhook"], fig_dir / "groundhook", "ride, groundhook, ideal forces"
        ),
        "lane change skyhook (Fig. 5-18..5-22)": handling_figures(
            res["slc_skyhook"], out / "sweeps" / "slc_skyhook", fig_dir, "single lane change, skyhook", "slc_skyhook"
        ),
        "lane change groundhook (Fig. 5-23..5-27)": handling_figures(
            res["slc_groundhook"],
            out / "sweeps" / "slc_groundhook",
            fig_dir,
            "single lane change, groundhook",
            "slc_groundhook",
        ),
    }
    checks = trend_checks(res)
    md_parts.append(render_markdown(res, checks, figs, out))
    return {
        "checks_hold": sum(c.holds for c in checks),
        "checks": len(checks),
        "table": [dict(zip(("quantity", "seed", "ours", "why"), r)) for r in table_rows(res)],
        "checks_detail": [c.__dict__ for c in checks],
    }
