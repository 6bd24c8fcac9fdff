"""Benchmark: one 4-corner control step (estimator + law + MR share + damper controller).

Target: <= 200 us in Python, i.e. <= 2 % of the 10 ms period. Prints the
per-step time of each stage, the total, and ratios against a baseline measured in
the same run (one small numpy call per step).
"""

from __future__ import annotations

import time

import numpy as np

from baja_control.control.params import EstimatorParams, LawParams, SystemControllerParams
from baja_control.control.system import SystemController
from baja_control.damper import seed_polynomial_model
from baja_control.damper_controller import DamperController, DamperControllerParams, DamperDemand
from baja_control.estimation import StateEstimator
from baja_sim.sensors import SensorModel, SensorParams, default_geometry

N = 5000


def _frames(n: int):
    geo = default_geometry()
    sens = SensorModel(SensorParams(), geo)
    rng = np.random.default_rng(0)
    frames = []
    for k in range(n):
        s = dict(
            time_s=np.array(k * 0.01),
            accel_body_mps2=rng.normal(0, 2, 3),
            angular_velocity_body_radps=rng.normal(0, 0.3, 3),
            angular_accel_body_radps2=rng.normal(0, 3, 3),
            euler_rad=rng.normal(0, 0.03, 3),
            wheel_vertical_accel_mps2=rng.normal(0, 30, 4),
            damper_stroke_m=rng.normal(0, 0.01, 4),
            steering_rack_m=np.array(0.0),
        )
        frames.append(sens.step(s))
    return geo, frames


def _time(fn, items, repeats: int = 7) -> float:
    """Best per-item time over ``repeats`` chunks [us] (the minimum is the least disturbed
    by other processes on a shared machine)."""
    for it in items[:50]:  # warm-up: numba compilation / caches outside the timing
        fn(it)
    chunk = max(1, len(items) // repeats)
    best = float("inf")
    for r in range(repeats):
        part = items[r * chunk : (r + 1) * chunk]
        t0 = time.perf_counter()
        for it in part:
            fn(it)
        best = min(best, (time.perf_counter() - t0) / len(part))
    return best * 1e6


def main() -> None:
    geo, frames = _frames(N)
    est = StateEstimator(EstimatorParams(), geo, 0.01)
    sysc = SystemController(
        SystemControllerParams(law=LawParams(law="skyhook", gain_nspm=1200.0)),
        geo.damper_ratio,
        passive_vertical_force=lambda z: 300.0 * z,
    )
    dc = DamperController(DamperControllerParams(), seed_polynomial_model())
    a = np.ones(4)
    base_us = _time(lambda f: np.dot(a, a), frames)
    estimates = [est.step(f) for f in frames]
    est.reset()
    est_us = _time(est.step, frames)
    cmds = [sysc.step(e) for e in estimates]
    law_us = _time(sysc.step, estimates)
    pairs = list(zip(estimates, cmds))
    dc_us = _time(
        lambda p: dc.step(
            DamperDemand(
                p[0].time_s, p[0].time_s, p[1].mr_force_axial_n, p[0].damper_velocity_mps, p[0].damper_accel_mps2
            )
        ),
        pairs,
    )
    est2 = StateEstimator(EstimatorParams(), geo, 0.01)
    sysc.reset()
    dc.reset()

    def full(f):
        e = est2.step(f)
        c = sysc.step(e)
        return dc.step(DamperDemand(e.time_s, e.time_s, c.mr_force_axial_n, e.damper_velocity_mps, e.damper_accel_mps2))

    total_us = _time(full, frames[50:])
    print(f"baseline (np.dot of 4)   : {base_us:8.2f} us/step")
    print(f"estimator                : {est_us:8.2f} us/step  ({est_us / base_us:6.1f} x baseline)")
    print(f"system controller (law)  : {law_us:8.2f} us/step  ({law_us / base_us:6.1f} x baseline)")
    print(f"damper controller        : {dc_us:8.2f} us/step  ({dc_us / base_us:6.1f} x baseline)")
    print(f"full step                : {total_us:8.2f} us/step  ({total_us / base_us:6.1f} x baseline)")
    print(f"share of the 10 ms period: {total_us / 1e4 * 100:8.2f} %   (target <= 2 %, i.e. <= 200 us)")


if __name__ == "__main__":
    main()
