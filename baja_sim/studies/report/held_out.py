"""The dissertation's controlled results (held out of the calibration) beside the identified car's
and the ensemble's spread, with the passive figures the conclusions compare against."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from baja_sim.studies.report.dissertation import value
from baja_sim.studies.report.records import Record, Results, Spread, at, best


@dataclass(frozen=True)
class HeldOutRow:
    """One figure of the dissertation beside the identified car's and the ensemble's spread."""

    quantity: str
    controlled: bool  # a controlled result (held out of the fit); False: a passive reference
    dissertation: float
    identified: float
    spread: Spread


def _held_out_defs() -> list[tuple[str, bool, float, Callable[[Results], float]]]:
    def sky(r: Results) -> Record:
        return best(r["ride_skyhook"], where=lambda x: x["gain_nspm"] > 0.0)

    def gnd0(r: Results) -> Record:
        return best(r["ride_groundhook"], where=lambda x: x["gain_nspm"] > 0.0 and x["c_fac"] == 0.0)

    return [
        ("best skyhook Wb [m/s^2]", True, value("skyhook_opt_wb"), lambda r: sky(r)["weighted_rms_wb"]),
        ("best skyhook gain [N s/m]", True, value("skyhook_opt_gain"), lambda r: sky(r)["gain_nspm"]),
        ("best skyhook c_fac [%]", True, 100 * value("skyhook_opt_c_fac"), lambda r: 100 * sky(r)["c_fac"]),
        (
            "skyhook 1200 @ 0 % Wb [m/s^2]",
            True,
            value("skyhook_opt_wb"),
            lambda r: at(r["ride_skyhook"], 0.0, 1200.0)["weighted_rms_wb"],
        ),
        (
            "RR wheel RMS at the best skyhook [m/s^2]",
            True,
            value("wheel_rr_skyhook_opt"),
            lambda r: sky(r)["wheel_rms_lp20hz"][3],
        ),
        ("groundhook optimum @ 0 % Wb [m/s^2]", True, value("groundhook_opt_wb"), lambda r: gnd0(r)["weighted_rms_wb"]),
        ("groundhook optimum @ 0 % G [N s/m]", True, value("groundhook_opt_gain"), lambda r: gnd0(r)["gain_nspm"]),
        (
            "full passive + groundhook 4000: body Wb [m/s^2]",
            True,
            value("groundhook_full_4000_wb"),
            lambda r: at(r["ride_groundhook"], 1.0, 4000.0)["weighted_rms_wb"],
        ),
        (
            "full passive + groundhook 4000: RR wheel RMS [m/s^2]",
            True,
            value("groundhook_full_4000_wheel_rr"),
            lambda r: at(r["ride_groundhook"], 1.0, 4000.0)["wheel_rms_lp20hz"][3],
        ),
        (
            "lane change 50 % + skyhook 8000: contact loss, sum of 4 [%]",
            True,
            6.0,
            lambda r: float(sum(at(r["slc_skyhook"], 0.5, 8000.0)["contact_loss_pct"])),
        ),
        (
            "best passive Wb [m/s^2]",
            False,
            value("passive_opt_wb"),
            lambda r: best(r["ride_passive"])["weighted_rms_wb"],
        ),
        (
            "best passive c_fac [%]",
            False,
            100 * value("passive_opt_c_fac"),
            lambda r: 100 * best(r["ride_passive"])["c_fac"],
        ),
        (
            "lane change 100 %: peak yaw rate [deg/s]",
            False,
            value("slc_baseline_yaw_rate"),
            lambda r: at(r["slc_skyhook"], 1.0, 0.0)["yaw_rate_max_deg_s"],
        ),
        (
            "lane change 20 %: peak yaw rate [deg/s]",
            False,
            value("slc_20_yaw_rate"),
            lambda r: at(r["slc_skyhook"], 0.2, 0.0)["yaw_rate_max_deg_s"],
        ),
    ]


def held_out_rows(results: Sequence[Results]) -> tuple[HeldOutRow, ...]:
    rows = []
    for quantity, controlled, diss, f in _held_out_defs():
        vals = [float(f(r)) for r in results]
        rows.append(HeldOutRow(quantity, controlled, float(diss), vals[0], Spread.of(vals)))
    return tuple(rows)
