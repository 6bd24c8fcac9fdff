"""The trend statements of the dissertation's Ch. 5, each evaluated on our results.

Nothing is typed in: :func:`trend_checks` computes every verdict from the results it is given
(feed other results, get other verdicts). One function per group of statements: the passive
ride line, skyhook in ride, groundhook in ride, the damper model in the loop, the lane change,
and the combined scenarios of the open question.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from baja_control.names import Law
from baja_sim.studies.report.records import Record, Results, at, best, fmt, has, passive_line, spearman
from baja_sim.studies.report.run import SLC_C_FACS

#: Skyhook's effect on the wheels counts as negligible below this relative change (Ch. 5.2.2.1
#: calls 38.73 -> 39.06 m/s^2, +0.9 %, negligible).
NEGLIGIBLE_WHEEL_CHANGE = 0.10
#: "Wb rises slowly" above the optimal skyhook gain: less than this factor at the grid's top gain.
SLOW_RISE_FACTOR = 1.5
#: A rank correlation above this is "more gain, worse ride" (below -this: "falls with damping").
MONOTONE_RHO = 0.8
YAW_MONOTONE_RHO = 0.5
#: Groundhook "improves contact" if it cuts the total contact loss by at least this [%-points].
CONTACT_GAIN_PCT = 1.0
#: The lane change's highest gain [N s/m] (Ch. 5.3.2).
SLC_HIGH_GAIN = 8000.0


@dataclass(frozen=True)
class Check:
    """One trend statement: the dissertation's wording, what our results show, the verdict."""

    name: str
    dissertation: str  # the dissertation's statement
    ours: str  # what our results show (computed)
    holds: bool

    @property
    def seed(self) -> str:
        """The dissertation's statement (the name the calibration's validation reads)."""
        return self.dissertation

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def trend_checks(res: Results) -> list[Check]:
    """Every trend statement of the dissertation's Ch. 5, evaluated on ``res``."""
    return [
        *passive_ride_checks(res["ride_skyhook"]),
        *skyhook_ride_checks(res["ride_skyhook"]),
        *groundhook_ride_checks(res["ride_skyhook"], res["ride_groundhook"]),
        *ride_model_checks(res["ride_skyhook"], res.get("ride_model", [])),
        *lane_change_checks(res["slc_skyhook"], res["slc_passive"]),
        *lane_change_control_checks(res["slc_skyhook"], res["slc_groundhook"], res.get("slc_model", [])),
        *combined_checks(res.get("combined", {})),
    ]


def _wheel_rr(r: Record) -> float:
    return float(r["wheel_rms_lp20hz"][3])


def _contact_loss(r: Record) -> float:
    return float(sum(r["contact_loss_pct"]))


def passive_ride_checks(sky: Sequence[Record]) -> list[Check]:
    passive = passive_line(sky)
    cf = np.array([r["c_fac"] for r in passive])
    wb = np.array([r["weighted_rms_wb"] for r in passive])
    i = int(np.argmin(wb))
    base = at(sky, 1.0, 0.0)
    below = (
        f"Wb at c_fac = 0: {fmt(wb[0])} vs {fmt(wb[i])} at the optimum"
        if i > 0
        else f"no interior optimum: the lowest c_fac on the grid ({cf[0] * 100:g} %) is the best, Wb = {fmt(wb[0])}"
    )
    return [
        Check(
            "passive optimum at low damping",
            "Wb falls as passive damping is reduced, to an optimum at about 7.5 % (0.9533 vs 2.047 m/s^2)",
            f"optimum at c_fac = {cf[i] * 100:g} % with Wb = {fmt(wb[i])} m/s^2 "
            f"(baseline {fmt(base['weighted_rms_wb'])})",
            bool(cf[i] <= 0.2 and wb[i] < base["weighted_rms_wb"]),
        ),
        Check(
            "below the passive optimum ride deteriorates (wheel hop)",
            "lowering passive damping beyond the optimum makes ride worse",
            below,
            bool(i > 0 and wb[0] > wb[i]),
        ),
        Check(
            "more passive damping, less wheel acceleration",
            "RR wheel 31.25 (baseline) < 38.73 (7.5 %)",
            f"RR wheel {fmt(_wheel_rr(base))} (baseline) vs {fmt(_wheel_rr(passive[i]))} at the passive optimum",
            bool(_wheel_rr(base) < _wheel_rr(passive[i])),
        ),
    ]


def skyhook_ride_checks(sky: Sequence[Record]) -> list[Check]:
    wb_passive = best(passive_line(sky))["weighted_rms_wb"]
    best_sky = best(sky, where=lambda r: r["gain_nspm"] > 0.0)
    gain_pct = 100.0 * (1.0 - best_sky["weighted_rms_wb"] / wb_passive)
    line = sorted([r for r in sky if r["c_fac"] == best_sky["c_fac"]], key=lambda r: r["gain_nspm"])
    g_arr = np.array([r["gain_nspm"] for r in line])
    w_arr = np.array([r["weighted_rms_wb"] for r in line])
    j = int(np.argmin(w_arr))
    rr0, rr_opt = _wheel_rr(at(sky, best_sky["c_fac"], 0.0)), _wheel_rr(best_sky)
    rel = rr_opt / rr0 - 1.0
    return [
        Check(
            "skyhook beats the best passive, by a small margin",
            "best skyhook (G 1200, c_fac 0) 0.8827 vs best passive 0.9533: 7.4 % better",
            f"best skyhook G = {best_sky['gain_nspm']:g} N s/m at c_fac = {best_sky['c_fac'] * 100:g} %: "
            f"Wb = {fmt(best_sky['weighted_rms_wb'])}, {abs(gain_pct):.1f} % "
            f"{'better' if gain_pct >= 0 else 'worse'} than the best passive",
            bool(best_sky["weighted_rms_wb"] < wb_passive),
        ),
        Check(
            "skyhook optimum with passive damping removed",
            "the best controlled setting has c_fac = 0",
            f"best skyhook at c_fac = {best_sky['c_fac'] * 100:g} %",
            bool(best_sky["c_fac"] == min(r["c_fac"] for r in sky)),
        ),
        Check(
            "above the optimal skyhook gain Wb rises slowly",
            "above about 1400 N s/m the Wb slowly increases",
            f"at c_fac = {best_sky['c_fac'] * 100:g} %: optimum G = {g_arr[j]:g}, Wb at G = {g_arr[-1]:g} is "
            f"{fmt(w_arr[-1])} ({100 * (w_arr[-1] / w_arr[j] - 1):+.1f} %)",
            bool(j < len(g_arr) - 1 and w_arr[j] < w_arr[-1] < SLOW_RISE_FACTOR * w_arr[j]),
        ),
        Check(
            "skyhook barely changes wheel acceleration",
            "RR wheel 38.73 (7.5 % passive) vs 39.06 (skyhook 1200): skyhook's effect on the wheels is negligible",
            f"RR wheel {fmt(rr0)} at G = 0 vs {fmt(rr_opt)} at the skyhook optimum ({100 * rel:+.1f} %)",
            bool(abs(rel) < NEGLIGIBLE_WHEEL_CHANGE),
        ),
    ]


def groundhook_ride_checks(sky: Sequence[Record], gnd: Sequence[Record]) -> list[Check]:
    wb_passive = best(passive_line(sky))["weighted_rms_wb"]
    c_min = min(x["c_fac"] for x in gnd)
    best_gnd = best(gnd, where=lambda r: r["gain_nspm"] > 0.0 and r["c_fac"] == c_min)
    g0 = sorted([r for r in gnd if r["c_fac"] == c_min], key=lambda r: r["gain_nspm"])
    gw = [r["weighted_rms_wb"] for r in g0]
    k = int(np.argmin(gw))
    beyond = g0[k:]
    rho_g = (
        spearman([r["gain_nspm"] for r in beyond], [r["weighted_rms_wb"] for r in beyond]) if len(beyond) > 2 else 0.0
    )
    cfs = sorted({r["c_fac"] for r in gnd})
    gmax = max(r["gain_nspm"] for r in gnd)
    fewer = [_wheel_rr(at(gnd, c, gmax)) < _wheel_rr(at(gnd, c, 0.0)) for c in cfs]
    full = at(gnd, 1.0, gmax)
    return [
        Check(
            "groundhook does not beat the passive optimum on ride",
            "best pure groundhook 1.094 (G 400, c_fac 0) > best passive 0.9533",
            f"best groundhook at c_fac = 0: G = {best_gnd['gain_nspm']:g}, Wb = {fmt(best_gnd['weighted_rms_wb'])} "
            f"vs passive {fmt(wb_passive)}",
            bool(best_gnd["weighted_rms_wb"] > wb_passive),
        ),
        Check(
            "pure groundhook: more gain, worse ride (beyond its optimum)",
            "pure groundhook deteriorates ride with increased gains",
            f"c_fac = 0: Wb {fmt(gw[k])} at G = {g0[k]['gain_nspm']:g} -> {fmt(gw[-1])} "
            f"at G = {g0[-1]['gain_nspm']:g}; "
            f"rank correlation of Wb with G from there: {rho_g:+.2f}",
            bool(gw[-1] > gw[k] and rho_g > MONOTONE_RHO),
        ),
        Check(
            "groundhook reduces wheel acceleration at every passive level",
            "for all passive levels, adding groundhook gives less wheel motion; lowest RR wheel (29) at full passive "
            "+ 4000",
            f"RR wheel lower at G = {gmax:g} than at G = 0 for {sum(fewer)} of {len(cfs)} passive levels",
            bool(all(fewer)),
        ),
        Check(
            "full passive + maximum groundhook: worst body acceleration",
            "full passive + G 4000: body Wb 2.575, the highest of the groundhook grid",
            f"Wb {fmt(full['weighted_rms_wb'])} there; grid maximum {fmt(max(r['weighted_rms_wb'] for r in gnd))}",
            bool(full["weighted_rms_wb"] >= max(r["weighted_rms_wb"] for r in gnd) - 1e-12),
        ),
    ]


def ride_model_checks(sky: Sequence[Record], model: Sequence[Record]) -> list[Check]:
    """The damper model in the loop (only when the grid ran skyhook 1200 at c_fac 0 with it)."""
    if not has(model, 0.0, 1200.0) or not has(sky, 0.0, 1200.0):
        return []
    mi, ii = at(model, 0.0, 1200.0), at(sky, 0.0, 1200.0)
    return [
        Check(
            "damper model in the loop costs ride comfort",
            "skyhook 1200 at c_fac 0: 0.8827 ideal -> 1.02 with the damper models (0 A force when the demand is 0)",
            f"{fmt(ii['weighted_rms_wb'])} ideal -> {fmt(mi['weighted_rms_wb'])} with the Bouc-Wen plant and the "
            "polynomial inverse",
            bool(mi["weighted_rms_wb"] > ii["weighted_rms_wb"]),
        )
    ]


def lane_change_checks(ss: Sequence[Record], sp: Sequence[Record]) -> list[Check]:
    """The passive lane change: less damping, more yaw rate and lateral acceleration."""
    yb, y20 = at(ss, 1.0, 0.0), at(ss, 0.2, 0.0)
    spc = sorted(sp, key=lambda r: r["c_fac"])
    rho = spearman([r["c_fac"] for r in spc], [r["yaw_rate_max_deg_s"] for r in spc])
    return [
        Check(
            "less passive damping, more yaw rate (no differential)",
            "yaw rate 88 deg/s at 20 % vs 62 deg/s baseline",
            f"{fmt(y20['yaw_rate_max_deg_s'])} deg/s at 20 % vs {fmt(yb['yaw_rate_max_deg_s'])} deg/s baseline",
            bool(y20["yaw_rate_max_deg_s"] > yb["yaw_rate_max_deg_s"]),
        ),
        Check(
            "yaw rate falls monotonically with passive damping",
            "(implied by Ch. 5.3.2: lower damping, more roll, rear contact loss, more oversteer)",
            f"Spearman rank correlation of peak yaw rate with c_fac over {len(spc)} passive levels: {rho:+.2f}",
            bool(rho < -YAW_MONOTONE_RHO),
        ),
        Check(
            "less passive damping, more lateral acceleration",
            "a_y > 1 g at 20 % vs 0.91 g baseline",
            f"{fmt(y20['lateral_accel_max_g'])} g at 20 % vs {fmt(yb['lateral_accel_max_g'])} g baseline",
            bool(y20["lateral_accel_max_g"] > yb["lateral_accel_max_g"]),
        ),
    ]


def _lower_with_gain(ss: Sequence[Record], metric: str) -> tuple[list[float], list[bool]]:
    """Passive levels of the lane change grid, and whether G 8000 lowers ``metric`` at each."""
    levels = [c for c in SLC_C_FACS if any(r["c_fac"] == c for r in ss)]
    return levels, [at(ss, c, SLC_HIGH_GAIN)[metric] < at(ss, c, 0.0)[metric] for c in levels]


def lane_change_control_checks(ss: Sequence[Record], sg: Sequence[Record], model: Sequence[Record]) -> list[Check]:
    """Skyhook and groundhook in the lane change (Ch. 5.3.2-5.3.3)."""
    yb, h8 = at(ss, 1.0, 0.0), at(ss, 0.5, SLC_HIGH_GAIN)
    nwb, nw8 = sum(c > 0 for c in yb["contact_loss_pct"]), sum(c > 0 for c in h8["contact_loss_pct"])
    _, roll_red = _lower_with_gain(ss, "roll_max_deg")
    _, ay_red = _lower_with_gain(ss, "lateral_accel_max_g")
    levels, yaw_red = _lower_with_gain(ss, "yaw_rate_max_deg_s")
    yaw_pairs = ", ".join(
        f"{c * 100:g} %: {at(ss, c, 0.0)['yaw_rate_max_deg_s']:.1f} -> "
        f"{at(ss, c, SLC_HIGH_GAIN)['yaw_rate_max_deg_s']:.1f}"
        for c in levels
    )
    gl = [
        _contact_loss(at(sg, c, SLC_HIGH_GAIN)) <= _contact_loss(at(sg, c, 0.0)) - CONTACT_GAIN_PCT
        for c in SLC_C_FACS
        if any(r["c_fac"] == c for r in sg)
    ]
    out = [
        Check(
            "50 % + skyhook 8000 keeps the wheels on the ground",
            "contact loss: 3 wheels (baseline) -> 1 wheel (6 % RL)",
            f"wheels losing contact: {nwb} (baseline, total {_contact_loss(yb):.1f} %) -> {nw8} "
            f"(total {_contact_loss(h8):.1f} %)",
            bool(_contact_loss(h8) < _contact_loss(yb) or (_contact_loss(yb) == 0 and _contact_loss(h8) == 0)),
        ),
        Check(
            "skyhook reduces body roll",
            "skyhook with sufficient gain significantly reduces pitch and roll",
            f"peak roll lower with G = 8000 than passive at {sum(roll_red)} of {len(roll_red)} passive levels",
            bool(roll_red and all(roll_red)),
        ),
        Check(
            "skyhook lowers the lateral acceleration",
            "skyhook reduces the lateral and longitudinal acceleration (less roll, more contact)",
            f"peak a_y lower with G = 8000 than passive at {sum(ay_red)} of {len(ay_red)} passive levels",
            bool(ay_red and all(ay_red)),
        ),
        Check(
            "skyhook lowers the yaw response (bad for a car without differential)",
            "the controlled component keeps the wheels on the ground, which reduces the directional response",
            f"peak yaw rate lower with G = 8000 than passive at {sum(yaw_red)} of {len(yaw_red)} passive levels "
            f"({yaw_pairs} deg/s)",
            bool(yaw_red and all(yaw_red)),
        ),
        Check(
            "groundhook does not improve road contact in the lane change",
            "groundhook cannot increase the duration of road-tyre contact over the same passive level",
            f"groundhook 8000 cuts total contact loss by >= 1 %-point at {sum(gl)} of {len(gl)} passive levels",
            bool(not any(gl)),
        ),
    ]
    if model:
        m = model[0]
        out.append(
            Check(
                "damper model in the loop spoils the handling optimum",
                "50 % + 8000 with the damper models: oscillatory, roll near -30 deg, wheel hop",
                f"peak roll {fmt(m['roll_max_deg'])} deg with the model vs {fmt(h8['roll_max_deg'])} deg ideal; "
                f"contact loss {_contact_loss(m):.1f} % vs {_contact_loss(h8):.1f} %",
                bool(m["roll_max_deg"] > h8["roll_max_deg"] or _contact_loss(m) > _contact_loss(h8)),
            )
        )
    return out


def proposals(rows: Sequence[Record]) -> list[Record]:
    """The decision strategy as the dissertation proposes it (7.5 % passive, MR off in ride mode),
    true states."""
    return [
        r
        for r in rows
        if r["law"] == Law.DECISION
        and abs(r["c_fac"] - 0.075) < 1e-9
        and r.get("ride_gain_nspm", 0.0) == 0.0
        and "sensors" not in r["label"]
    ]


def dominated_by(d: Record, others: Sequence[Record]) -> list[str]:
    """Labels of the settings at least as good as ``d`` on ride (Wb) and roll, better on one."""
    return [
        o["label"]
        for o in others
        if o["weighted_rms_wb"] <= d["weighted_rms_wb"]
        and o["roll_max_deg"] <= d["roll_max_deg"]
        and (o["weighted_rms_wb"] < d["weighted_rms_wb"] or o["roll_max_deg"] < d["roll_max_deg"])
    ]


def combined_checks(comb: Mapping[str, Sequence[Record]]) -> list[Check]:
    from baja_sim.studies.combined import fronts

    out = []
    for name, rows in comb.items():
        if not rows:
            continue
        fr = fronts([dict(r) for r in rows])
        others = [r for r in rows if r["law"] != Law.DECISION]
        for d in proposals(rows):
            dom = dominated_by(d, others)
            on = [k for k, labels in fr.items() if d["label"] in labels]
            best_ride = min(others, key=lambda r: r["weighted_rms_wb"])
            best_roll = min(others, key=lambda r: r["roll_max_deg"])
            out.append(
                Check(
                    f"{name}: '{d['label']}' not dominated by a fixed setting (ride vs roll)",
                    "Table 5-1 last row: 'to be investigated'",
                    f"dominated by: {', '.join(dom) or 'none'}; on fronts: {', '.join(on) or 'none'}; Wb "
                    f"{fmt(d['weighted_rms_wb'])} vs best fixed ride {fmt(best_ride['weighted_rms_wb'])} "
                    f"({best_ride['label']}); peak roll {fmt(d['roll_max_deg'])} deg vs least roll "
                    f"{fmt(best_roll['roll_max_deg'])} deg ({best_roll['label']})",
                    bool(not dom),
                )
            )
    return out
