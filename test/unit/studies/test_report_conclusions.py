"""The conclusions a user acts on: each verdict is computed from the figures (it flips where the
figure crosses the threshold, the figure equals the ratio computed here independently), the
ensemble's status and spread follow the members, and the parameter that decides a conclusion is
the one the members' figures follow."""

import math

import numpy as np
import pytest

from baja_sim.studies.report import conclusions as C
from baja_sim.studies.report import ensemble as E
from baja_sim.studies.report import settle as S
from baja_sim.studies.report.records import Spread
from baja_sim.studies.report.render import conclusions_markdown

PASSIVE_CF = (0.0, 0.075, 0.2, 1.0)


def _ride_passive(opt_wb=0.9533):
    # the optimum at 7.5 %, worse on both sides
    return [{"c_fac": c, "gain_nspm": 0.0, "weighted_rms_wb": opt_wb + abs(c - 0.075)} for c in PASSIVE_CF]


def _ride_skyhook(best_wb=0.8827):
    return [
        {
            "c_fac": c,
            "gain_nspm": g,
            "weighted_rms_wb": best_wb + 0.1 * c + 1e-4 * abs(g - 1200.0),
            "wheel_rms_lp20hz": [39.0] * 4,
        }
        for c in (0.0, 0.075)
        for g in (400.0, 1200.0, 4000.0)
    ]


def _ride_groundhook(rise=None):
    """Wheel RMS falls 7 % with G 4000 at every level and wheel, except ``rise`` = (c_fac, wheel, factor)."""
    out = []
    for c in (0.0, 0.2, 1.0):
        base = [30.0 + i for i in range(4)]
        out.append({"c_fac": c, "gain_nspm": 0.0, "weighted_rms_wb": 1.0, "wheel_rms_lp20hz": base})
        w = [b * 0.93 for b in base]
        if rise and rise[0] == c:
            w[rise[1]] = base[rise[1]] * rise[2]
        out.append({"c_fac": c, "gain_nspm": 4000.0, "weighted_rms_wb": 1.2, "wheel_rms_lp20hz": w})
        out.append({"c_fac": c, "gain_nspm": 400.0, "weighted_rms_wb": 1.1, "wheel_rms_lp20hz": base})
    return out


def _slc(y100=62.0, y20=88.0, yaw20=50.0):
    recs = []
    for c in (0.2, 0.5, 1.0):
        for g in (0.0, 4000.0, 8000.0):
            y = {1.0: y100, 0.2: y20}.get(c, 70.0) if g == 0.0 else 60.0
            yaw = yaw20 if (c == 0.2 and g == 0.0) else 35.0
            recs.append(
                {
                    "c_fac": c,
                    "gain_nspm": g,
                    "yaw_rate_max_deg_s": y,
                    "yaw_max_deg": yaw,
                    "contact_loss_pct": [0, 0, 6, 0],
                }
            )
    return recs


def _results(passive=0.9533, sky=0.8827, rise=None, y100=62.0, y20=88.0, yaw20=50.0):
    return {
        "ride_passive": _ride_passive(passive),
        "ride_skyhook": _ride_skyhook(sky),
        "ride_groundhook": _ride_groundhook(rise),
        "slc_skyhook": _slc(y100, y20, yaw20),
    }


def test_skyhook_verdict_flips_where_skyhook_crosses_the_best_passive():
    v = C.skyhook_verdict(_results(), "m")
    assert v.holds and v.figure == pytest.approx(0.8827 / 0.9533)
    assert "1200" in v.detail and "7.5 %" in v.detail and "lowest gain" not in v.detail
    # the best at the grid's lowest gain says so (the optimum may lie below it)
    res = _results()
    res["ride_skyhook"] = [dict(r, weighted_rms_wb=0.9 + 1e-4 * r["gain_nspm"]) for r in res["ride_skyhook"]]
    assert "the grid's lowest gain" in C.skyhook_verdict(res, "m").detail
    close = C.skyhook_verdict(_results(sky=0.9533 * 0.999), "m")
    assert close.holds and "margin 0.1 %, inside the +-4 %" in close.detail
    assert "margin" not in v.detail  # 7.4 %: outside the speed scatter
    worse = C.skyhook_verdict(_results(sky=0.9533 * 1.001), "m")
    assert not worse.holds and worse.figure == pytest.approx(1.001)


def test_groundhook_verdict_needs_every_wheel_at_every_level():
    v = C.groundhook_verdict(_results(), "m")
    assert v.holds and v.figure == pytest.approx(0.93)
    assert "12 of 12" in v.detail
    # one wheel at one level rising by 2 % turns it, and the verdict names that wheel and level
    bad = C.groundhook_verdict(_results(rise=(0.2, 2, 1.02)), "m")
    assert not bad.holds and bad.figure == pytest.approx(1.02)
    assert "11 of 12" in bad.detail and "RL at 20 %" in bad.detail
    # exactly unchanged is not "less motion"
    assert not C.groundhook_verdict(_results(rise=(1.0, 0, 1.0)), "m").holds


def test_yaw_verdict_flips_where_the_20_percent_peak_crosses_the_baseline():
    v = C.yaw_verdict(_results(), "m")
    assert v.holds and v.figure == pytest.approx(88.0 / 62.0)
    assert C.yaw_verdict(_results(y20=62.1), "m").holds
    assert not C.yaw_verdict(_results(y20=61.9), "m").holds
    # a spin at 20 % is not directional response: no figure, does not hold
    spun = C.yaw_verdict(_results(y20=277.0, yaw20=267.7), "m")
    assert not spun.holds and math.isnan(spun.figure) and "spins at 20 %" in spun.detail


def test_status_and_spread_follow_the_members():
    yes, no = C.MemberVerdict("a", True, 0.9, ""), C.MemberVerdict("b", False, 1.1, "")
    assert C.status([yes, yes]) == "holds"
    assert C.status([no, no]) == "does not hold"
    assert C.status([yes, no]) == "undecided"
    sp = Spread.of([1.2, math.nan, 0.8, 1.0])
    assert (sp.low, sp.median, sp.high, sp.n) == (0.8, 1.0, 1.2, 3)


def test_deciding_parameter_is_the_one_the_figure_follows():
    rng = np.random.default_rng(1)
    mass = np.linspace(8.0, 17.0, 8)
    figures = 1.0 + 0.02 * (mass - 12.0)  # crosses 1 at 12 kg, above 1 for heavier corners
    values = [
        {"mass.unsprung_mass_front_kg": m, "steering.steering_arm_m": a}
        for m, a in zip(mass, rng.uniform(0.05, 0.1, 8))
    ]
    units = {"mass.unsprung_mass_front_kg": "kg", "steering.steering_arm_m": "m"}
    ranges = {"mass.unsprung_mass_front_kg": (7.0, 18.0), "steering.steering_arm_m": (0.045, 0.1)}
    p = S.deciding_parameter(list(figures), values, units, ranges, threshold=1.0, holds_below=True)
    assert p.key == "mass.unsprung_mass_front_kg" and p.rank_correlation == pytest.approx(1.0)
    assert p.flips_at == pytest.approx(12.0) and p.holds_when == "below" and "scale" in p.how_to_measure
    # holds above the threshold (the yaw conclusion): the same line then holds for heavier corners
    assert S.deciding_parameter(list(figures), values, units, ranges, 1.0, holds_below=False).holds_when == "above"
    # a crossing outside the plausible range is not a value to measure against
    far = S.deciding_parameter(list(figures + 0.5), values, units, ranges, 1.0, holds_below=True)
    assert far.flips_at is None and far.line_holds_in_range is False
    assert S.deciding_parameter(list(figures - 0.5), values, units, ranges, 1.0, True).line_holds_in_range is True
    # too few members with a figure: no parameter named
    assert S.deciding_parameter([1.0, 1.1, math.nan], values[:3], units, ranges, 1.0, True) is None


def test_evaluate_reports_members_spread_measurements_and_held_out_rows():
    results = [_results(sky=0.8827), _results(sky=1.0), _results(sky=1.05), _results(sky=0.9, rise=(0.0, 3, 1.1))]
    values = [{"passive_damper.curve_scale": v} for v in (1.0, 1.5, 2.0, 1.2)]
    rep = C.evaluate(
        ["identified", "member 1", "member 2", "member 3"],
        results,
        values,
        {"passive_damper.curve_scale": "1"},
        {"passive_damper.curve_scale": (0.5, 3.0)},
        8,
        20.0,
    )
    sky, gnd, yaw = rep.conclusions
    assert sky.status == "undecided" and sky.n_holds == 2
    assert sky.spread.low == pytest.approx(0.8827 / 0.9533) and sky.spread.high == pytest.approx(1.05 / 0.9533)
    assert sky.measurement is not None and "Belgian paving" in sky.measurement.test
    assert sky.measurement.parameter.key == "passive_damper.curve_scale"
    assert "dynamometer" in sky.measurement.parameter.how_to_measure
    assert gnd.status == "undecided" and [m.holds for m in gnd.members] == [True, True, True, False]
    assert yaw.status == "holds" and yaw.measurement is None
    rows = {r.quantity: r for r in rep.held_out}
    r = rows["best skyhook Wb [m/s^2]"]
    assert r.controlled and r.dissertation == 0.8827 and r.identified == pytest.approx(0.8827)
    assert (r.spread.low, r.spread.high) == (pytest.approx(0.8827), pytest.approx(1.05))
    assert not rows["best passive Wb [m/s^2]"].controlled
    md = "\n".join(conclusions_markdown(rep))
    assert "### skyhook beats the best passive setting: **undecided** (2 of 4 members)" in md
    assert "What settles it on the car" in md and "Controllable suspension design" in md
    j = rep.to_json()
    assert j["conclusions"][0]["n_holds"] == 2 and j["members_in_file"] == 8


def test_members_are_spread_over_the_file_and_bounded():
    assert E.chosen_indices(7, 3) == [0, 3, 6]
    assert E.chosen_indices(3, 8) == [0, 1, 2]
    assert E.chosen_indices(5, 0) == []


ENSEMBLE = """{"parameters": [{"key": "steering.steering_arm_m", "lo": 0.045, "hi": 0.1, "unit": "m", "source": "t"}],
 "best": {"steering.steering_arm_m": 0.06},
 "members": [%s],
 "summary": {}}"""


def _ensemble_file(tmp_path, n):
    arms = [0.06] + [0.05 + 0.005 * i for i in range(n - 1)]
    members = ", ".join(
        f'{{"chi2": {10 + i}, "values": {{"steering.steering_arm_m": {a}}}}}' for i, a in enumerate(arms)
    )
    path = tmp_path / "e.ensemble.json"
    path.write_text(ENSEMBLE % members)
    return path


def test_load_ensemble_bounds_the_members(tmp_path):
    path = _ensemble_file(tmp_path, 6)
    ens = E.load_ensemble(path, 3)
    assert [m.label for m in ens.members] == ["identified", "member 1", "member 5"]
    assert ens.size_in_file == 6 and len(ens.params) == 3
    assert ens.params[0].steering.steering_arm_m == pytest.approx(0.06)
    assert ens.params[2].steering.steering_arm_m == pytest.approx(0.05 + 0.005 * 4)
    assert ens.units == {"steering.steering_arm_m": "m"}


@pytest.mark.parametrize(
    "text, needle",
    [("{", "not JSON"), ('{"parameters": []}', "no 'best' entry"), (ENSEMBLE % '{"values": {}}', "malformed")],
)
def test_load_ensemble_refuses_a_bad_file_in_one_line(tmp_path, text, needle):
    from baja_control.errors import BajaError

    path = tmp_path / "bad.ensemble.json"
    path.write_text(
        text.replace('"best": {"steering.steering_arm_m": 0.06}', '"best": {}') if needle == "malformed" else text
    )
    with pytest.raises(BajaError) as e:
        E.load_ensemble(path, 4)
    assert needle in str(e.value) and str(path) in str(e.value) and "\n" not in str(e.value)


def test_how_to_measure_names_the_instrument_and_a_point_coordinates_axis():
    assert "scale" in S.how_to_measure("mass.unsprung_mass_rear_kg")
    assert "dynamometer" in S.how_to_measure("passive_damper.rebound_ratio")
    text = S.how_to_measure("hard_points_front.upper_inner_m[2]")
    assert "chassis datum" in text and "z, up" in text
    assert "inner pivot" in S.how_to_measure("hard_points_rear.mr_arm_m[1]")
    assert "drop test" in S.how_to_measure("tyre.vertical_damping_ratio")
    assert S.how_to_measure("new.thing") == "measure new.thing on the car"
