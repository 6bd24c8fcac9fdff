"""The experiments a calibration candidate is put through, on the batch kernel.

- ``ride``: the passive baseline (c_fac as configured, no MR force: the seed's baseline
  car had no MR damper) straight over the Belgian block at 25 km/h (seed Ch. 5.2.1:
  23-26 km/h), steering fixed, summarised as the seed processed its measurements (20 Hz
  low-pass, :func:`baja_sim.evaluation.summaries.seed_lowpass`) and unfiltered as its
  simulations report; ``ride@C``: the same run at passive damping factor c_fac = C (the
  seed's passive ride study, Ch. 5.2.2.1);
- ``passive_optimum``: the c_fac of the lowest Wb of the passive study, the vertex of a
  parabola in log c_fac through the lowest of the rides at :attr:`ExperimentSettings.
  optimum_c_facs` and its neighbours (``c_fac``, ``weighted_rms_wb``);
- ``slalom``: 5 cones 7.5 m apart with the path-following driver at the seed's 27 rad/s
  rear wheel speed (Ch. 4.5.2, Simulation 2), :func:`baja_sim.evaluation.handling_summary`
  with ``rebound_stop_pct`` (the units at their rebound stops: the seed's measured
  "contact loss");
- ``static``: figures of the static equilibrium (no simulation): the MR damper droop from
  rest to the rebound stop per corner, the total mass.

Constraints (:meth:`Experiments.evaluate_checked`): a candidate is first checked without
simulating (:func:`baja_sim.vehicle.buildable.limit_violations`: static sag, roll centres,
instant centres inside the track, the MR stroke, the steering arm, a wheel that reaches the
ground); only a buildable one is run, and then rejected if it cannot be driven: the
straight ride with fixed steering ends further sideways than
:attr:`ExperimentSettings.drift_limit_m` from its start line, a wheel lifts on the flat road before the lane
change's steer, or the lane change at c_fac :attr:`ExperimentSettings.lane_change_c_fac`
(the lowest the seed ran it at) spins (yaw beyond :attr:`ExperimentSettings.spin_yaw_deg`).
Each rejection is one line naming the figure and the limit, with an excess that ranks the
unbuildable candidates for the optimiser.

:func:`Experiments.evaluate` runs many candidates in chunks of ``chunk`` runs per kernel call
(numba ``prange`` over runs: both cores busy).
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from baja_control.errors import BajaError
from baja_sim.vehicle_params import VehicleParams

#: Experiment kinds; a ride may carry its passive damping factor: ``ride@0.075``.
EXPERIMENTS = ("ride", "passive_optimum", "slalom", "static")

#: Ride-summary keys computed by the lean summary (the same functions as ride_summary);
#: any other ride key makes the evaluation use the full :func:`ride_summary`.
LEAN_RIDE_KEYS = (
    "weighted_rms_wb",
    "weighted_rms_wb_lp20hz",
    "wheel_rms_lp20hz",
    "wheel_rms_lp20hz_axle",
    "contact_loss_pct",
    "separation_pct",
    "lateral_drift_m",
    "lateral_wander_m",
)


@dataclass(frozen=True)
class ExperimentSettings:
    """Run lengths, conditions and the driveability limits (``quick()`` for tests)."""

    ride_road: str = "belgian_block"
    ride_speed_kmh: float = 25.0
    #: 20 s as ``baja ride`` and ``baja report seed``: on the continued Belgian block a
    #: 12 s run is not representative (a 12 s and a 20 s Wb differed by 20 %).
    ride_duration_s: float = 20.0
    ride_skip_s: float = 1.0
    slalom_speed_kmh: float | None = None
    chunk: int = 8
    #: c_fac of the rides the passive optimum is read from (the seed's optimum 7.5 %, its
    #: neighbours on both sides)
    optimum_c_facs: tuple[float, ...] = (0.025, 0.075, 0.2)
    constraints: bool = True
    drift_limit_m: float = 0.5  # straight ride, fixed steering: sideways offset at its end [m]
    lane_change_c_fac: float = 0.2  # the lowest c_fac of the seed's lane changes (Ch. 5.3.2)
    spin_yaw_deg: float = 90.0  # |yaw| beyond this in the lane change: the car spun [deg]

    @classmethod
    def quick(cls) -> ExperimentSettings:
        return cls(ride_duration_s=3.0, ride_skip_s=0.5)

    def describe(self) -> dict[str, Any]:
        return {
            "ride": f"{self.ride_road}, {self.ride_speed_kmh:g} km/h, {self.ride_duration_s:g} s "
            f"(first {self.ride_skip_s:g} s skipped), passive baseline, 20 Hz low-pass as measured",
            "passive_optimum": "vertex in log c_fac of the passive rides at c_fac "
            + ", ".join(f"{c:g}" for c in self.optimum_c_facs),
            "slalom": "5 cones x 7.5 m, path-following driver, "
            + (f"{self.slalom_speed_kmh:g} km/h" if self.slalom_speed_kmh else "27 rad/s rear wheels (seed)"),
            "road": _road_name(self.ride_road),
            "static": "static equilibrium (MR droop to the rebound stop, total mass)",
            "constraints": (
                "buildable (baja_sim.vehicle.buildable limits), straight ride drift < "
                f"{self.drift_limit_m:g} m, no wheel lift on the flat road, "
                f"no spin (|yaw| < {self.spin_yaw_deg:g} deg) "
                f"in the lane change at c_fac {self.lane_change_c_fac:g}"
                if self.constraints
                else "none"
            ),
        }


def split_experiment(name: str) -> tuple[str, float | None]:
    """(kind, c_fac) of an experiment name: ``ride@0.2`` -> ('ride', 0.2); ValueError if
    the c_fac is not a number in [0, 1]."""
    kind, at, rest = name.partition("@")
    if not at:
        return kind, None
    c = float(rest)
    if not 0.0 <= c <= 1.0:
        raise ValueError(name)
    return kind, c


def _road_name(spec: str) -> str:
    try:
        from baja_sim.road.spec import canonical_road_spec

        return (
            canonical_road_spec(spec)
            + " (effective road of the base car's mean corner load, the same for every candidate)"
        )
    except ImportError:  # pragma: no cover - older road package
        return spec


def lean_ride_summary(trace, skip_s: float) -> dict[str, Any]:
    """The ride figures the measured targets need, computed as :func:`ride_summary` does."""
    from baja_sim.evaluation.summaries import _rate, axle_means, contact_figures, seed_lowpass
    from baja_sim.metrics.comfort import rms, weighted_rms
    from baja_sim.metrics.weighting import apply_weighting

    fs = _rate(trace)
    sel = trace.time_s >= trace.time_s[0] + skip_s
    az = trace.accel_body_mps2[sel, 2]
    wb, _ = apply_weighting(az, "Wb", fs_hz=fs)
    wheels = [float(np.std(w)) for w in seed_lowpass(trace.wheel_vertical_accel_mps2[sel], fs).T]
    return {
        "weighted_rms_wb": float(rms(wb)),
        "weighted_rms_wb_lp20hz": float(weighted_rms(seed_lowpass(az, fs), "Wb", fs_hz=fs)),
        "wheel_rms_lp20hz": wheels,
        "wheel_rms_lp20hz_axle": axle_means(wheels),
        **contact_figures(trace, sel),
        "lateral_drift_m": lateral_drift_m(trace),
        "lateral_wander_m": lateral_wander_m(trace),
    }


def lateral_drift_m(trace) -> float:
    """Sideways distance from the start line at the end of the run [m] (how far the car
    has drifted in the run's time; ``lateral_wander_m`` is the largest on the way)."""
    y = trace.position_m[:, 1]
    return float(abs(y[-1] - y[0]))


def lateral_wander_m(trace) -> float:
    """Largest sideways distance from the start line over the whole run [m]."""
    y = trace.position_m[:, 1]
    return float(np.max(np.abs(y - y[0])))


def fixed_road_scenario(scenario, params: VehicleParams):
    """``scenario`` with its effective road (the tyre contact preprocessing) computed once
    for ``params`` and handed to the kernel as the road itself.

    The batch runner computes one effective road per batch from its first parameter set
    (the tandem-cam contact length depends on the mean static corner load); fixing it to
    the base car makes every candidate see the same road whatever batch it runs in, so
    results do not depend on the batching and finite differences stay clean. The mean
    corner load is the total weight / 4, which the total-mass target keeps near 300 kg.
    """
    if scenario.road is None or not scenario.envelope_road:
        return scenario
    from baja_sim.road.contact import effective_profile
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle.runner import _cam_overrides

    m = build_model(params)
    road = effective_profile(
        scenario.road,
        float(m.P[K.P_R0]),
        float(m.P[K.P_KT]),
        float(m.static_corner_load_n.mean()),
        cam_overrides=_cam_overrides(scenario, params),
    )
    return replace(scenario, road=road, envelope_road=False)


def static_summary(params: VehicleParams) -> dict[str, Any]:
    """Static figures: MR damper droop rest -> rebound stop per corner [m], masses [kg]."""
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import build_model

    m = build_model(params)
    # MR stroke (extension positive) from rest to full droop (wheel travel 0), with the
    # ratio's travel gradient where the model has one
    droop = (
        np.array([K.installation(i, 0.0, m.P)[3] for i in range(4)])
        if hasattr(K, "installation")
        else m.static_travel_m * m.P[K.P_RM : K.P_RM + 4]
    )
    return {
        "mr_droop_m": [float(d) for d in droop],
        "rear_mr_droop_m": float(np.mean(droop[2:])),
        "front_mr_droop_m": float(np.mean(droop[:2])),
        "total_mass_kg": float(params.total_mass_kg),
        "front_static_load_fraction": float(np.sum(m.static_corner_load_n[:2]) / np.sum(m.static_corner_load_n)),
    }


@dataclass
class Outcome:
    """One candidate: its summaries per experiment (None: rejected or failed), the
    rejection lines and their summed excess (0 for an accepted candidate)."""

    summaries: dict[str, dict] | None
    problems: list[str]
    excess: float = 0.0


def optimum_summary(wb_by_c_fac: dict[float, float]) -> dict[str, float]:
    """The passive optimum from Wb at a few c_fac: vertex of the parabola in log c_fac
    through the lowest point and its neighbours (the end point where the lowest is an end)."""
    cs = sorted(c for c in wb_by_c_fac if c > 0.0)
    wb = np.array([wb_by_c_fac[c] for c in cs])
    k = int(np.argmin(wb))
    if k == 0 or k == len(cs) - 1:
        return {"c_fac": float(cs[k]), "weighted_rms_wb": float(wb[k])}
    x = np.log(np.array(cs[k - 1 : k + 2]))
    a, b, c = np.polyfit(x, wb[k - 1 : k + 2], 2)
    xv = float(np.clip(-b / (2.0 * a), x[0], x[2])) if a > 0 else float(x[1])
    return {"c_fac": float(np.exp(xv)), "weighted_rms_wb": float(np.polyval([a, b, c], xv))}


class Experiments:
    """Builds the scenarios once; :meth:`evaluate` runs candidates through them."""

    def __init__(
        self,
        needed: Collection[str],
        settings: ExperimentSettings,
        ride_keys: Sequence[str] = (),
        base: VehicleParams | None = None,
    ) -> None:
        from baja_sim.maneuvers import ride, single_lane_change, slalom

        self.settings = s = settings
        kinds = {split_experiment(e)[0] for e in needed}
        #: the ride runs: experiment name -> c_fac (None: as configured)
        self.rides: dict[str, float | None] = {e: split_experiment(e)[1] for e in needed if e.startswith("ride")}
        if "passive_optimum" in kinds:
            for c in s.optimum_c_facs:
                self.rides.setdefault(f"ride@{c:g}", c)
        if s.constraints:
            self.rides.setdefault("ride", None)
        self.needed = tuple(sorted(set(needed) | set(self.rides)))
        self.full_ride = any(k not in LEAN_RIDE_KEYS for k in ride_keys)
        self.scenarios = {}
        if self.rides:
            self.scenarios["ride"] = fixed_road_scenario(
                ride(s.ride_road, s.ride_speed_kmh, s.ride_duration_s), base or VehicleParams()
            )
        if "slalom" in kinds:
            self.scenarios["slalom"] = slalom(s.slalom_speed_kmh)
        if s.constraints:
            self.lane_change = single_lane_change(25.0, output_rate_hz=200.0)
            self.scenarios["lane_change"] = self.lane_change

    def _summaries(self, name: str, traces, params) -> list[dict]:
        if name == "ride":
            if self.full_ride:
                from baja_sim.evaluation import ride_summary

                return [
                    {
                        **ride_summary(
                            t, skip_s=self.settings.ride_skip_s, bump_stop_onset_m=p.spring.bump_stop_onset_m
                        ),
                        "lateral_drift_m": lateral_drift_m(t),
                        "lateral_wander_m": lateral_wander_m(t),
                    }
                    for t, p in zip(traces, params)
                ]
            return [lean_ride_summary(t, self.settings.ride_skip_s) for t in traces]
        from baja_sim.evaluation import handling_summary
        from baja_sim.vehicle.model import build_model

        out = []
        for t, p in zip(traces, params):
            # the static travel per corner tells when a unit rests on its rebound stop
            h = handling_summary(t, build_model(p).static_travel_m)
            if name == "lane_change":
                before = (t.time_s >= 0.2) & (t.time_s < 1.0)  # flat road, straight, before the steer
                h["flat_road_min_tyre_force_n"] = float(np.min(t.tyre_vertical_force_n[before]))
            out.append(h)
        return out

    def _run(self, scenario_key: str, jobs: list[tuple[int, str, VehicleParams]], out: list[Outcome]) -> None:
        """Run ``jobs`` (candidate index, experiment name, params) through one scenario."""
        from baja_sim.vehicle import simulate_batch

        sc = self.scenarios[scenario_key]
        n = self.settings.chunk
        for j in range(0, len(jobs), n):
            part = jobs[j : j + n]
            ps = [p for _, _, p in part]
            try:
                traces = simulate_batch(sc, ps)
            except BajaError:
                traces = None
            if traces is None:  # run them one by one to isolate the failing candidate
                for i, name, p in part:
                    try:
                        tr = simulate_batch(sc, [p])[0]
                        if out[i].summaries is not None:
                            out[i].summaries[name] = self._summaries(scenario_key, [tr], [p])[0]  # type: ignore[index]
                    except BajaError as exc:
                        out[i] = Outcome(None, [f"{name}: {exc}"], 100.0)
                continue
            for (i, name, _), sm in zip(part, self._summaries(scenario_key, traces, ps)):
                if out[i].summaries is not None:
                    out[i].summaries[name] = sm  # type: ignore[index]
            del traces

    def evaluate_checked(self, params_list: Sequence[VehicleParams | None]) -> list[Outcome]:
        """Per candidate: its :class:`Outcome` (constraints as in the module doc)."""
        from baja_sim.vehicle.buildable import limit_violations

        s = self.settings
        out: list[Outcome] = []
        ok: list[int] = []
        for i, p in enumerate(params_list):
            if p is None:
                out.append(Outcome(None, ["a fitted value leaves its parameter's limits"], 100.0))
                continue
            viol = limit_violations(p) if s.constraints else []
            if viol:  # cheap rejection: nothing is simulated
                out.append(Outcome(None, [v.line for v in viol], float(sum(v.excess for v in viol))))
                continue
            try:
                out.append(Outcome({"static": static_summary(p)}, []))
                ok.append(i)
            except BajaError as exc:  # no static position for this candidate
                out.append(Outcome(None, [str(exc)], 100.0))
        if s.constraints and ok:  # the cheapest run that can reject: the lane change
            self._run(
                "lane_change",
                [(i, "lane_change", with_c_fac(params_list[i], s.lane_change_c_fac)) for i in ok],  # type: ignore[arg-type]
                out,
            )
            for i in ok:
                self._check_lane_change(out, i)
            ok = [i for i in ok if out[i].summaries is not None]
        jobs: list[tuple[int, str, VehicleParams]] = []
        for name, c in self.rides.items():
            for i in ok:
                p = params_list[i]
                jobs.append((i, name, p if c is None else with_c_fac(p, c)))  # type: ignore[arg-type]
        if jobs:
            self._run("ride", jobs, out)
        if "slalom" in self.scenarios and ok:
            self._run("slalom", [(i, "slalom", params_list[i]) for i in ok if out[i].summaries is not None], out)  # type: ignore[misc]
        for i in ok:
            sm = out[i].summaries
            if sm is None:
                continue
            if s.constraints and sm["ride"]["lateral_drift_m"] > s.drift_limit_m:
                d = sm["ride"]["lateral_drift_m"]
                out[i] = Outcome(
                    None,
                    [
                        (
                            f"ride: the straight run with fixed steering drifts {d:.2f} m sideways in "
                            f"{s.ride_duration_s:g} s; expected less than {s.drift_limit_m:g} m"
                        )
                    ],
                    (d - s.drift_limit_m) / 0.25,
                )
                continue
            if "passive_optimum" in {split_experiment(e)[0] for e in self.needed}:
                wb = {c: sm[f"ride@{c:g}"]["weighted_rms_wb"] for c in s.optimum_c_facs}
                sm["passive_optimum"] = optimum_summary(wb)
        return out

    def _check_lane_change(self, out: list[Outcome], i: int) -> None:
        s = self.settings
        sm = out[i].summaries
        if sm is None:
            return
        h = sm.pop("lane_change")
        problems, excess = [], 0.0
        if h["flat_road_min_tyre_force_n"] <= 0.0:
            problems.append(
                f"lane change: a wheel lifts on the flat road before the steer (least tyre load "
                f"{h['flat_road_min_tyre_force_n']:.0f} N); expected every wheel on the ground"
            )
            excess += 1.0
        if h["yaw_max_deg"] >= s.spin_yaw_deg:
            problems.append(
                f"lane change at c_fac {s.lane_change_c_fac:g}: the car spins (yaw {h['yaw_max_deg']:.0f} deg, "
                f"{h['yaw_rate_max_deg_s']:.0f} deg/s); expected |yaw| below {s.spin_yaw_deg:g} deg"
            )
            excess += 1.0 + (h["yaw_max_deg"] - s.spin_yaw_deg) / 30.0
        if problems:
            out[i] = Outcome(None, problems, excess)
        else:
            sm["lane_change_checked"] = {
                "yaw_max_deg": h["yaw_max_deg"],
                "yaw_rate_max_deg_s": h["yaw_rate_max_deg_s"],
                "flat_road_min_tyre_force_n": h["flat_road_min_tyre_force_n"],
            }

    def evaluate(self, params_list: Sequence[VehicleParams | None]) -> list[dict[str, dict] | None]:
        """Per candidate: {experiment: summary}, or None where rejected or not runnable."""
        return [o.summaries for o in self.evaluate_checked(params_list)]


def with_c_fac(params: VehicleParams, c_fac: float) -> VehicleParams:
    return replace(params, passive_damper=replace(params.passive_damper, c_fac=float(c_fac)))
