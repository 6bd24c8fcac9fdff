"""The experiments a calibration candidate is put through, on the batch kernel.

- ``ride``: the passive baseline (c_fac as configured, no MR force: the seed's baseline
  car had no MR damper) straight over the measured Belgian block at 25 km/h (seed
  Ch. 5.2.1: 23-26 km/h), summarised as the seed processed its measurements (20 Hz
  low-pass, :func:`baja_sim.evaluation.summaries.seed_lowpass`);
- ``slalom``: 5 cones 7.5 m apart with the path-following driver at the seed's 27 rad/s
  rear wheel speed (Ch. 4.5.2, Simulation 2), :func:`baja_sim.evaluation.handling_summary`
  with ``rebound_stop_pct`` (the units at their rebound stops: the seed's measured
  "contact loss");
- ``static``: figures of the static equilibrium (no simulation): the MR damper droop from
  rest to the rebound stop per corner, the total mass.

:func:`evaluate` runs many candidates in chunks of ``chunk`` runs per kernel call (numba
``prange`` over runs: both cores busy) and returns one summary dict per experiment per
candidate, or None for a candidate the model cannot build (no static position, ...).
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from baja_control.errors import BajaError
from baja_sim.vehicle_params import VehicleParams

EXPERIMENTS = ("ride", "slalom", "static")

#: Ride-summary keys computed by the lean summary (the same functions as ride_summary);
#: any other ride key makes the evaluation use the full :func:`ride_summary`.
LEAN_RIDE_KEYS = (
    "weighted_rms_wb",
    "weighted_rms_wb_lp20hz",
    "wheel_rms_lp20hz",
    "wheel_rms_lp20hz_axle",
    "contact_loss_pct",
    "separation_pct",
)


@dataclass(frozen=True)
class ExperimentSettings:
    """Run lengths and conditions (``quick()`` for tests)."""

    ride_road: str = "belgian_block"
    ride_speed_kmh: float = 25.0
    #: 20 s as ``baja ride`` and ``baja report seed``: on the PSD-continued Belgian block a
    #: 12 s run is not representative (identified set: Wb 2.08 over 12 s, 2.53 over 20 s).
    ride_duration_s: float = 20.0
    ride_skip_s: float = 1.0
    slalom_speed_kmh: float | None = None
    chunk: int = 8

    @classmethod
    def quick(cls) -> ExperimentSettings:
        return cls(ride_duration_s=3.0, ride_skip_s=0.5)

    def describe(self) -> dict[str, Any]:
        return {
            "ride": f"{self.ride_road}, {self.ride_speed_kmh:g} km/h, {self.ride_duration_s:g} s "
            f"(first {self.ride_skip_s:g} s skipped), passive baseline, 20 Hz low-pass as measured",
            "slalom": "5 cones x 7.5 m, path-following driver, "
            + (f"{self.slalom_speed_kmh:g} km/h" if self.slalom_speed_kmh else "27 rad/s rear wheels (seed)"),
            "road": _road_name(self.ride_road),
            "static": "static equilibrium (MR droop to the rebound stop, total mass)",
        }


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
    }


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


class Experiments:
    """Builds the scenarios once; :meth:`evaluate` runs candidates through them."""

    def __init__(
        self,
        needed: Collection[str],
        settings: ExperimentSettings,
        ride_keys: Sequence[str] = (),
        base: VehicleParams | None = None,
    ) -> None:
        from baja_sim.maneuvers import ride, slalom

        self.needed = tuple(e for e in EXPERIMENTS if e in needed)
        self.settings = s = settings
        self.full_ride = any(k not in LEAN_RIDE_KEYS for k in ride_keys)
        self.scenarios = {}
        if "ride" in self.needed:
            self.scenarios["ride"] = fixed_road_scenario(
                ride(s.ride_road, s.ride_speed_kmh, s.ride_duration_s), base or VehicleParams()
            )
        if "slalom" in self.needed:
            self.scenarios["slalom"] = slalom(s.slalom_speed_kmh)

    def _summaries(self, name: str, traces, params) -> list[dict]:
        if name == "ride":
            if self.full_ride:
                from baja_sim.evaluation import ride_summary

                return [
                    ride_summary(t, skip_s=self.settings.ride_skip_s, bump_stop_onset_m=p.spring.bump_stop_onset_m)
                    for t, p in zip(traces, params)
                ]
            return [lean_ride_summary(t, self.settings.ride_skip_s) for t in traces]
        from baja_sim.evaluation import handling_summary
        from baja_sim.vehicle.model import build_model

        # the static travel per corner tells when a unit rests on its rebound stop
        return [handling_summary(t, build_model(p).static_travel_m) for t, p in zip(traces, params)]

    def evaluate(self, params_list: Sequence[VehicleParams | None]) -> list[dict[str, dict] | None]:
        """Per candidate: {experiment: summary}, or None where the model cannot be built/run."""
        from baja_sim.vehicle import simulate_batch

        out: list[dict[str, dict] | None] = []
        ok: list[int] = []
        for i, p in enumerate(params_list):
            if p is None:
                out.append(None)
                continue
            try:
                out.append({"static": static_summary(p)} if "static" in self.needed else {})
                ok.append(i)
            except BajaError:  # no static position for this candidate
                out.append(None)
        for name in ("ride", "slalom"):
            if name not in self.needed:
                continue
            sc = self.scenarios[name]
            n = self.settings.chunk
            for j in range(0, len(ok), n):
                idx = ok[j : j + n]
                ps = [params_list[i] for i in idx]
                try:
                    traces = simulate_batch(sc, ps)
                except BajaError:
                    traces = None
                if traces is None:  # run them one by one to isolate the failing candidate
                    for i in idx:
                        try:
                            tr = simulate_batch(sc, [params_list[i]])[0]
                            out[i][name] = self._summaries(name, [tr], [params_list[i]])[0]  # type: ignore[index]
                        except BajaError:
                            out[i] = None
                    continue
                for i, s in zip(idx, self._summaries(name, traces, ps)):
                    if out[i] is not None:
                        out[i][name] = s  # type: ignore[index]
                del traces
        return out


def with_c_fac(params: VehicleParams, c_fac: float) -> VehicleParams:
    return replace(params, passive_damper=replace(params.passive_damper, c_fac=float(c_fac)))
