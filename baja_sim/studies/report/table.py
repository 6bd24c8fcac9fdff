"""The Table 5-1 reproduction: each quantity with the dissertation's figure, ours, and why they differ."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import asdict, dataclass
from typing import Any

from baja_sim.studies.report.dissertation import FIGURES
from baja_sim.studies.report.records import Record, Results, at, best, fmt, has, passive_line

ROAD = (
    "road: 10 m measured CRG mirror-repeated vs the dissertation's full profilometer track, "
    "constant 25 km/h vs its filtered 23-26 km/h"
)
CURVE = (
    "passive damper curves (Fig. 4-19 not in the text) are assumed and scaled to the 2.1 m/s^2 baseline; "
    "at low c_fac our model keeps only the tyre damping, while the dissertation's ADAMS model keeps joint friction "
    "and bush hysteresis (Ch. 5.1 says such passive damping is always present) and the gas-spring seal friction, "
    "so its ride at 0-20 % cannot fall as far as ours"
)
GEOM = (
    "geometry: prismatic wheel guidance, constant installation ratios, assumed wheelbase/unsprung masses; "
    "PAC89 point-contact tyre"
)


@dataclass(frozen=True)
class TableRow:
    """One quantity: the dissertation's figure and ours as text, and why they differ."""

    quantity: str
    dissertation: str
    ours: str
    why: str

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    def __iter__(self) -> Iterator[str]:
        """(quantity, dissertation, ours, why), for unpacking."""
        return iter((self.quantity, self.dissertation, self.ours, self.why))


def _s(name: str) -> float:
    return FIGURES[name][0]


def _wrr(r: Record) -> float:
    return float(r["wheel_rms_lp20hz"][3])


def _loss(r: Record) -> str:
    return "/".join(f"{c:.0f}" for c in r["contact_loss_pct"])


def table_rows(res: Results) -> list[TableRow]:
    """The rows of the Table 5-1 reproduction, ride then lane change."""
    return ride_rows(res["ride_skyhook"], res["ride_groundhook"], res.get("ride_model", [])) + lane_change_rows(
        res["slc_skyhook"], res.get("slc_model", [])
    )


def ride_rows(sky: Sequence[Record], gnd: Sequence[Record], model: Sequence[Record]) -> list[TableRow]:
    p_opt = best(passive_line(sky))
    s_opt = best(sky, where=lambda r: r["gain_nspm"] > 0.0)
    g_opt = best(gnd, where=lambda r: r["gain_nspm"] > 0.0 and r["c_fac"] == 0.0)
    base, r75 = at(sky, 1.0, 0.0), at(sky, 0.075, 0.0)
    rows = [
        TableRow(
            "ride baseline Wb (c_fac 1, G 0) [m/s^2]",
            f"{_s('ride_baseline_sim')} (measured {_s('ride_baseline_measured')})",
            fmt(base["weighted_rms_wb"], 4),
            "calibrated to the measured 2.1 (config/vehicle.yaml)",
        ),
        TableRow(
            "optimal passive: c_fac / Wb",
            f"7.5 % / {_s('passive_opt_wb')}",
            f"{p_opt['c_fac'] * 100:g} % / {fmt(p_opt['weighted_rms_wb'], 4)}",
            f"{CURVE}; {ROAD}",
        ),
        TableRow(
            "passive 7.5 % / 20 % Wb",
            f"{_s('passive_opt_wb')} / {_s('passive_20_wb')}",
            f"{fmt(r75['weighted_rms_wb'], 4)} / {fmt(at(sky, 0.2, 0.0)['weighted_rms_wb'], 4)}",
            CURVE,
        ),
        TableRow(
            "optimal skyhook (ideal forces): c_fac / G / Wb",
            f"0 % / 1200 / {_s('skyhook_opt_wb')}",
            f"{s_opt['c_fac'] * 100:g} % / {s_opt['gain_nspm']:g} / {fmt(s_opt['weighted_rms_wb'], 4)}",
            "same causes: with less residual damping our optimum needs less gain; skyhook on true states at 100 Hz "
            f"with one period latency (the dissertation's co-simulation step is not given); {GEOM}",
        ),
    ]
    if has(model, 0.0, 1200.0) and has(sky, 0.0, 1200.0):
        rows.append(
            TableRow(
                "skyhook 1200 @ 0 %: ideal / damper model Wb",
                f"{_s('skyhook_opt_wb')} / {_s('skyhook_model_wb')}",
                f"{fmt(at(sky, 0.0, 1200.0)['weighted_rms_wb'], 4)} / "
                f"{fmt(at(model, 0.0, 1200.0)['weighted_rms_wb'], 4)}",
                "our plant is the current-interpolated Bouc-Wen with a coil lag, inverted by the Table 3-14 "
                "polynomial; the dissertation's plant was the polynomial itself with the 0 A Kwok model",
            )
        )
    rows.append(
        TableRow(
            "optimal groundhook @ 0 %: G / Wb",
            f"400 / {_s('groundhook_opt_wb')}",
            f"{g_opt['gain_nspm']:g} / {fmt(g_opt['weighted_rms_wb'], 4)}",
            f"{CURVE}; {GEOM}",
        )
    )
    if has(gnd, 1.0, 4000.0):
        f4 = at(gnd, 1.0, 4000.0)
        rows.append(
            TableRow(
                "full passive + groundhook 4000: body Wb / RR wheel",
                f"{_s('groundhook_full_4000_wb')} / {_s('groundhook_full_4000_wheel_rr')}",
                f"{fmt(f4['weighted_rms_wb'], 4)} / {fmt(_wrr(f4), 4)}",
                "ideal forces clipped at -2.6/+2.3 kN (Ch. 5.3.3.2 limits); wheel RMS after the dissertation's "
                "20 Hz low-pass",
            )
        )
    rows.append(
        TableRow(
            "RR wheel RMS: 7.5 % / skyhook opt / baseline [m/s^2]",
            f"{_s('wheel_rr_passive_opt')} / {_s('wheel_rr_skyhook_opt')} / {_s('wheel_rr_baseline')}",
            f"{fmt(_wrr(r75), 4)} / {fmt(_wrr(s_opt), 4)} / {fmt(_wrr(base), 4)}",
            f"unsprung masses and tyre damping are assumptions; {ROAD}",
        )
    )
    return rows


def lane_change_rows(ss: Sequence[Record], model: Sequence[Record]) -> list[TableRow]:
    yb, y20, h8 = at(ss, 1.0, 0.0), at(ss, 0.2, 0.0), at(ss, 0.5, 8000.0)
    rows = [
        TableRow(
            "SLC baseline: yaw rate [deg/s] / yaw [deg] / a_x / a_y [g]",
            f"{_s('slc_baseline_yaw_rate')} / {_s('slc_baseline_yaw')} / {_s('slc_baseline_ax_g')} / "
            f"{_s('slc_baseline_ay_g')}",
            f"{fmt(yb['yaw_rate_max_deg_s'])} / {fmt(yb['yaw_max_deg'])} / {fmt(yb['longitudinal_accel_max_g'])} / "
            f"{fmt(yb['lateral_accel_max_g'])}",
            "steering ratio (rack mm to road-wheel angle) is an assumption; Ackermann kinematic steering, no "
            "compliance; open-loop rack sine as the dissertation",
        ),
        TableRow(
            "SLC baseline contact loss (Fz < 10 N) FL/FR/RL/RR [%]",
            "0/6/6/12",
            _loss(yb),
            "our stiff baseline rolls less (prismatic wheel guidance puts the roll centre at the ground, the "
            "anti-roll geometry and roll stiffness are assumptions), so no wheel unloads fully; Fz = 0 samples "
            "over the 6 s run",
        ),
        TableRow(
            "SLC 20 % passive: yaw rate / yaw / a_y",
            f"{_s('slc_20_yaw_rate')} / {_s('slc_20_yaw')} / > 1 g",
            f"{fmt(y20['yaw_rate_max_deg_s'])} / {fmt(y20['yaw_max_deg'])} / {fmt(y20['lateral_accel_max_g'])}",
            "locked rear axle modelled (no differential); roll stiffness and CoM height drive the rear lift-off",
        ),
        TableRow("SLC 50 % + skyhook 8000: contact loss (Fz < 10 N) FL/FR/RL/RR [%]", "0/0/6/0", _loss(h8), GEOM),
    ]
    if model:
        m = model[0]
        rows.append(
            TableRow(
                "SLC 50 % + 8000 with damper model: peak roll [deg]",
                "about 30 (oscillatory, wheel hop)",
                f"{fmt(m['roll_max_deg'])} (ideal {fmt(h8['roll_max_deg'])})",
                "Bouc-Wen plant saturates near 2.3-2.6 kN like the dissertation's; our inverse is the same polynomial",
            )
        )
    return rows
