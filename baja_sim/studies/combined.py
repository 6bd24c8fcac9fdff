"""The open question of the seed (Table 5-1, last row): a 7.5 % passive suspension with the
skyhook gain switched by a decision-making strategy, on COMBINED scenarios, against the
best passive and the best fixed-gain settings, on ride and handling metrics at once.

Scenarios (both at the ride speed, 25 km/h):

- ``ride_then_lane_change``: the measured Belgian block for ``rough_s`` seconds, faded out
  to a flat road over 2 m, then the seed's single lane change (rack sine 20 mm, 1.80 s);
- ``lane_change_then_ride``: the lane change on the flat first, then the Belgian block
  (faded in over 1 m) for ``rough_s`` seconds.

Metrics per run: ride = BS 6841 Wb of the CoM vertical acceleration while on the rough
section (the first second on it left out); handling = the handling summary over the
manoeuvre window (rack start - 0.2 s to rack end + 2.5 s): peak yaw rate, peak roll,
contact loss. The Pareto fronts are taken over (Wb, peak roll) (conventional car: less
roll is better), (Wb, -peak yaw rate) (the test car without differential: more yaw is
better, seed Ch. 5.3.4) and (Wb, total contact loss).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace

import numpy as np

from baja_control.errors import ModelInputError
from baja_control.names import Law
from baja_sim.maneuvers.scenario import Scenario, constant

SCENARIOS = ("ride_then_lane_change", "lane_change_then_ride")


@dataclass(frozen=True)
class CombinedScenario:
    scenario: Scenario
    rough_x_m: tuple[float, float]  # X range of the rough road [m]
    rack_window_s: tuple[float, float]  # rack sine start, end [s]


def combined_scenario(
    name: str,
    speed_kmh: float = 25.0,
    rough_s: float = 10.0,
    amplitude_m: float = 0.020,
    period_s: float = 1.80,
    output_rate_hz: float = 1000.0,
) -> CombinedScenario:
    """Build one of :data:`SCENARIOS` (see module doc)."""
    from baja_sim.road.crg import belgian_block
    from baja_sim.road.profile import RoadProfile

    if name not in SCENARIOS:
        raise ModelInputError(f"combined scenario {name!r}; expected one of {list(SCENARIOS)}")
    v = speed_kmh / 3.6
    rough_m = v * rough_s
    handling_s = period_s + 3.5
    if name == "ride_then_lane_change":
        x0, x1 = 0.0, rough_m
        t_rack = rough_s + 1.0
        duration = t_rack + handling_s
    else:
        t_rack = 1.0
        x0 = v * (t_rack + period_s + 2.5)
        x1 = x0 + rough_m
        duration = x1 / v
    length = v * duration + 20.0
    block = belgian_block(length, lead_in_m=x0, fade_in_m=1.0)
    s = block.s_m
    fade_out = np.where(s <= x1, 1.0, np.where(s >= x1 + 2.0, 0.0, 0.5 + 0.5 * np.cos(np.pi * (s - x1) / 2.0)))
    road = RoadProfile(
        block.ds_m,
        block.z_left_m * fade_out,
        block.z_right_m * fade_out,
        f"belgian_block[{x0:g}..{x1:g} m]",
        block.provenance + f"; flat beyond {x1:g} m (2 m raised-cosine fade)",
        block.s0_m,
        block.track_width_m,
        block.contact,
    )

    def rack(t: np.ndarray) -> np.ndarray:
        tau = (np.asarray(t) - t_rack) / period_s
        return np.where((tau >= 0.0) & (tau <= 1.0), amplitude_m * np.sin(2.0 * np.pi * tau), 0.0)

    sc = Scenario(
        name=name,
        duration_s=duration,
        speed_mps=constant(v),
        rack_m=rack,
        road=road,
        output_rate_hz=output_rate_hz,
        description=f"{name}: Belgian block X {x0:g}..{x1:g} m, lane change at {t_rack:g} s, {speed_kmh:g} km/h",
    )
    return CombinedScenario(sc, (x0, x1), (t_rack, t_rack + period_s))


def slice_trace(trace, sel: np.ndarray):
    from baja_sim.state import VehicleTrace

    return VehicleTrace(**{f.name: getattr(trace, f.name)[sel] for f in fields(trace)})


def combined_metrics(cs: CombinedScenario, trace, bump_stop_onset_m: float = 0.16) -> dict:
    """Ride metrics on the rough section, handling metrics over the manoeuvre window; a car
    that spins out of the lane change and never covers 2 s of the rough section is reported
    as ``left_course`` (how far it got, its peak yaw angle and lateral offset) instead."""
    from baja_sim.evaluation import handling_summary, ride_summary

    x = trace.position_m[:, 0]
    t = trace.time_s
    on_rough = (x >= cs.rough_x_m[0]) & (x <= cs.rough_x_m[1])
    t0, t1 = cs.rack_window_s
    hsel = (t >= t0 - 0.2) & (t <= t1 + 2.5)
    hand = handling_summary(slice_trace(trace, hsel))
    fs = 1.0 / float(np.median(np.diff(t)))
    if np.count_nonzero(on_rough) < 2.0 * fs:  # under 2 s on the rough section: the car left the course
        return {
            "left_course": True,
            "x_max_m": float(np.max(x)),
            "lateral_offset_m": float(np.max(np.abs(trace.position_m[:, 1]))),
            "yaw_max_deg": float(np.degrees(np.max(np.abs(trace.euler_rad[:, 2])))),
            "yaw_rate_max_deg_s": hand["yaw_rate_max_deg_s"],
            "roll_max_deg": hand["roll_max_deg"],
            "lateral_accel_max_g": hand["lateral_accel_max_g"],
        }
    ride = ride_summary(slice_trace(trace, on_rough), skip_s=1.0, bump_stop_onset_m=bump_stop_onset_m)
    return {
        "left_course": False,
        "weighted_rms_wb": ride["weighted_rms_wb"],
        "wheel_rms_rr": ride["wheel_rms_lp20hz"][3],
        "ride_contact_loss_pct": ride["contact_loss_pct"],
        "ride_separation_pct": ride["separation_pct"],
        "yaw_rate_max_deg_s": hand["yaw_rate_max_deg_s"],
        "roll_max_deg": hand["roll_max_deg"],
        "lateral_accel_max_g": hand["lateral_accel_max_g"],
        "handling_contact_loss_pct": hand["contact_loss_pct"],
        "handling_contact_loss_total_pct": float(np.sum(hand["contact_loss_pct"])),
        "handling_separation_pct": hand["separation_pct"],
        "lateral_offset_max_m": hand["lateral_offset_max_m"],
    }


@dataclass(frozen=True)
class Candidate:
    """A suspension setting: ``law`` passive / skyhook (fixed gain) / decision."""

    label: str
    c_fac: float
    law: str
    gain_nspm: float = 0.0  # fixed skyhook gain; decision: the handling gain
    ride_gain_nspm: float = 0.0  # decision: ride-mode gain


def default_candidates(best_passive_ride: float, best_fixed_ride: tuple[float, float]) -> list[Candidate]:
    """Passive levels, the ride and handling optima of the sweeps and the seed, fixed gains at
    the proposed 7.5 %, and the decision strategy (7.5 %, ride gain 0, handling 4000/8000)."""
    cands = [
        Candidate(f"passive {c * 100:g} %", c, "passive") for c in sorted({0.075, 0.2, 0.5, 1.0, best_passive_ride})
    ]
    cf, g = best_fixed_ride
    cands.append(Candidate(f"skyhook {g:g} @ {cf * 100:g} % (ride optimum)", cf, "skyhook", g))
    cands += [Candidate(f"skyhook {g:g} @ 7.5 %", 0.075, "skyhook", g) for g in (1200.0, 4000.0, 8000.0)]
    cands.append(Candidate("skyhook 8000 @ 50 % (seed handling optimum)", 0.5, "skyhook", 8000.0))
    cands += [Candidate(f"decision 0/{g:g} @ 7.5 %", 0.075, "decision", g, 0.0) for g in (4000.0, 8000.0)]
    # the same strategy with our own ride optimum as its ride mode (not the seed's proposal)
    cands.append(
        Candidate(f"decision {g:g}/8000 @ {cf * 100:g} % (ride mode = our ride optimum)", cf, "decision", 8000.0, g)
    )
    return cands


def run_candidate(
    cs: CombinedScenario, cand: Candidate, vehicle_params, control_settings, estimator: str = "truth"
) -> dict:
    """One closed-loop run (ideal forces; true states unless ``estimator='sensors'``)."""
    from baja_sim.closed_loop import run_closed_loop
    from baja_sim.vehicle import simulate

    vp = replace(vehicle_params, passive_damper=replace(vehicle_params.passive_damper, c_fac=float(cand.c_fac)))
    switches = 0
    if cand.law == Law.PASSIVE:
        trace = simulate(cs.scenario, vp)
    else:
        ctl = control_settings.control
        if cand.law == Law.DECISION:
            ctl = ctl.replace(
                law=ctl.law.replace(law="decision"),
                decision=ctl.decision.replace(handling_gain_nspm=cand.gain_nspm, ride_gain_nspm=cand.ride_gain_nspm),
            )
        else:  # fixed gain; eq. 60 conditions (always deliverable) as the seed's handling runs
            ctl = ctl.replace(law=ctl.law.replace(law="skyhook", gain_nspm=cand.gain_nspm, use_damper_velocity=True))
        settings = replace(control_settings, control=ctl, damper_mode="ideal", estimator=estimator)
        res = run_closed_loop(cs.scenario, vp, settings)
        trace, switches = res.trace, res.mode_switches
    m = combined_metrics(cs, trace, vp.spring.bump_stop_onset_m)
    return {
        "label": cand.label,
        "c_fac": cand.c_fac,
        "law": cand.law,
        "gain_nspm": cand.gain_nspm,
        "ride_gain_nspm": cand.ride_gain_nspm,
        "mode_switches": switches,
        **m,
    }


def pareto_front(points: Sequence[Sequence[float]]) -> list[int]:
    """Indices of the non-dominated points (all objectives minimised)."""
    P = np.asarray(points, dtype=float)
    front = []
    for i in range(P.shape[0]):
        dominated = np.any(np.all(P <= P[i], axis=1) & np.any(P < P[i], axis=1))
        if not dominated:
            front.append(i)
    return front


OBJECTIVES = {
    "ride_vs_roll": (("weighted_rms_wb", 1.0), ("roll_max_deg", 1.0)),
    "ride_vs_yaw_rate": (("weighted_rms_wb", 1.0), ("yaw_rate_max_deg_s", -1.0)),
    "ride_vs_contact_loss": (("weighted_rms_wb", 1.0), ("handling_contact_loss_total_pct", 1.0)),
}


def fronts(results: Sequence[dict]) -> dict[str, list[str]]:
    """Labels on each Pareto front of :data:`OBJECTIVES`."""
    out = {}
    for name, objs in OBJECTIVES.items():
        pts = [[s * r[k] for k, s in objs] for r in results]
        out[name] = [results[i]["label"] for i in pareto_front(pts)]
    return out
