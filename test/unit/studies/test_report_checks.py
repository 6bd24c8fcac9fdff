"""The report's trend checks are computed from the results: synthetic results with a trend
reversed give the opposite verdict, and the Markdown says so."""

from baja_sim.studies.report import checks as K
from baja_sim.studies.report import render as M
from baja_sim.studies.report import run as R
from baja_sim.studies.report import table as T

CF = (0.0, 0.05, 0.075, 0.1, 0.2, 0.5, 1.0)
SKY_G = (0.0, 600.0, 1200.0, 2400.0, 4000.0)
GND_G = (0.0, 400.0, 4000.0)


def _passive_wb(c, reversed_=False):
    return 3.0 - 1.5 * c if reversed_ else 0.95 + 3.0 * (c - 0.075) ** 2 + (0.4 if c == 0.0 else 0.0)


def _ride(control, gains, reversed_=False):
    out = []
    for c in CF:
        for g in gains:
            wb = _passive_wb(c, reversed_)
            if control == "skyhook" and g > 0:
                x = g / 1200.0
                wb += (-0.07 - 0.1 * (1 - c)) * (2 * x - x * x) if x <= 1 else (-0.07 - 0.1 * (1 - c)) + 0.01 * (x - 1)
                wb = max(wb, 0.1)
            if control == "groundhook" and g > 0:
                wb += 0.15 + 0.0004 * g
            wheel = 40.0 - 9.0 * c - (0.002 * g if control == "groundhook" else 0.0)
            out.append({"c_fac": c, "gain_nspm": g, "weighted_rms_wb": wb, "wheel_rms_lp20hz": [wheel] * 4})
    return out


def _slc(control, reversed_=False, c_facs=R.SLC_C_FACS, gains=R.SLC_GAINS):
    out = []
    for c in c_facs:
        for g in gains:
            yaw = 60.0 + (30.0 * c if reversed_ else 30.0 * (1 - c)) - 0.0005 * g
            roll = 8.0 - 4.0 * c - (0.0004 * g if control == "skyhook" else 0.0)
            loss = max(0.0, 12.0 - 6.0 * c - (0.001 * g if control == "skyhook" else 0.0))
            out.append(
                {
                    "c_fac": c,
                    "gain_nspm": g,
                    "yaw_rate_max_deg_s": yaw,
                    "roll_max_deg": roll,
                    "yaw_max_deg": yaw / 2,
                    "lateral_accel_max_g": 0.8 + 0.3 * (1 - c),
                    "longitudinal_accel_max_g": 0.4,
                    "contact_loss_pct": [0.0, loss / 2, loss / 2, loss],
                }
            )
    return out


def _combined(decision_good=True):
    rows = [
        {"label": "passive 7.5 %", "law": "passive", "c_fac": 0.075, "weighted_rms_wb": 0.40, "roll_max_deg": 10.0},
        {
            "label": "skyhook 4000 @ 7.5 %",
            "law": "skyhook",
            "c_fac": 0.075,
            "weighted_rms_wb": 0.90,
            "roll_max_deg": 4.0,
        },
        {
            "label": "decision 0/4000 @ 7.5 %",
            "law": "decision",
            "c_fac": 0.075,
            "weighted_rms_wb": 0.40 if decision_good else 0.95,
            "roll_max_deg": 5.0 if decision_good else 11.0,
        },
    ]
    for r in rows:
        r.update(yaw_rate_max_deg_s=80.0, handling_contact_loss_total_pct=0.0, lateral_accel_max_g=1.0, mode_switches=2)
    return {"ride_then_lane_change": rows}


def _results(reversed_=False, decision_good=True):
    return {
        "ride_skyhook": _ride("skyhook", SKY_G, reversed_),
        "ride_groundhook": _ride("groundhook", GND_G, reversed_),
        "ride_model": [],
        "slc_skyhook": _slc("skyhook", reversed_),
        "slc_groundhook": _slc("groundhook", reversed_),
        "slc_passive": _slc("skyhook", reversed_, c_facs=R.SLC_PASSIVE_C_FACS, gains=(0.0,)),
        "combined": _combined(decision_good),
    }


def _verdicts(res):
    return {c.name: c for c in K.trend_checks(res)}


def test_seed_like_results_hold():
    v = _verdicts(_results())
    for name in (
        "passive optimum at low damping",
        "below the passive optimum ride deteriorates (wheel hop)",
        "skyhook beats the best passive, by a small margin",
        "less passive damping, more yaw rate (no differential)",
        "yaw rate falls monotonically with passive damping",
        "skyhook reduces body roll",
        "ride_then_lane_change: 'decision 0/4000 @ 7.5 %' not dominated by a fixed setting (ride vs roll)",
    ):
        assert v[name].holds, (name, v[name].ours)
    assert "7.5 %" in v["passive optimum at low damping"].ours


def test_reversed_trends_are_reported(tmp_path):
    res = _results(reversed_=True, decision_good=False)
    v = _verdicts(res)
    assert not v["passive optimum at low damping"].holds
    assert "100 %" in v["passive optimum at low damping"].ours  # the computed optimum, not the seed's
    assert not v["less passive damping, more yaw rate (no differential)"].holds
    assert not v["yaw rate falls monotonically with passive damping"].holds
    assert not v[
        "ride_then_lane_change: 'decision 0/4000 @ 7.5 %' not dominated by a fixed setting (ride vs roll)"
    ].holds
    md = M.render_markdown(res, list(v.values()), {}, tmp_path)
    line = next(l for l in md.splitlines() if l.startswith("| less passive damping, more yaw rate"))
    assert line.endswith("| **NO** |")
    assert "do NOT hold" in md


def test_table_shows_computed_values_beside_seed(tmp_path):
    res = _results()
    rows = {q: (s, o) for q, s, o, _ in T.table_rows(res)}
    seed, ours = rows["optimal passive: c_fac / Wb"]
    assert seed == "7.5 % / 0.9533"
    best = min((r for r in res["ride_skyhook"] if r["gain_nspm"] == 0.0), key=lambda r: r["weighted_rms_wb"])
    assert ours == f"{best['c_fac'] * 100:g} % / {best['weighted_rms_wb']:.4g}"
    res["ride_skyhook"] = [dict(r, weighted_rms_wb=r["weighted_rms_wb"] + 1.0) for r in res["ride_skyhook"]]
    assert {q: o for q, _, o, _ in T.table_rows(res)}["optimal passive: c_fac / Wb"] != ours


def test_answer_reflects_dominance():
    good = M.answer(_combined(True))
    bad = M.answer(_combined(False))
    assert "in 1 of 1" in good and "no fixed setting is at least as good" in good
    assert "in 0 of 1" in bad and "dominated on ride vs roll by passive 7.5 %" in bad


def test_skyhook_check_flips_where_the_best_skyhook_crosses_the_best_passive():
    res = _results()
    wb_passive = min(r["weighted_rms_wb"] for r in res["ride_skyhook"] if r["gain_nspm"] == 0.0)

    def with_best_skyhook(wb):
        # every controlled point moved so that the best of them has Wb = wb
        ctrl = [r for r in res["ride_skyhook"] if r["gain_nspm"] > 0.0]
        shift = wb - min(r["weighted_rms_wb"] for r in ctrl)
        sky = [
            dict(r, weighted_rms_wb=r["weighted_rms_wb"] + shift) if r["gain_nspm"] > 0.0 else r
            for r in res["ride_skyhook"]
        ]
        return {c.name: c for c in K.trend_checks({**res, "ride_skyhook": sky})}[
            "skyhook beats the best passive, by a small margin"
        ]

    assert with_best_skyhook(wb_passive * 0.999).holds
    worse = with_best_skyhook(wb_passive * 1.01)
    assert not worse.holds and "1.0 % worse" in worse.ours
