"""Benchmark of the road preprocessing of a ride: building the Belgian block for a 20 s run at
25 km/h with each extension (psd, stones, mirror) and its per-wheel tandem-cam tracks, beside
the 20 s run itself (the 12-DOF kernel on the prepared road), all in the same process, as
ratios to that run.

Run: .venv/bin/python bench/bench_road.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3, help="repetitions; the fastest is reported")
    args = ap.parse_args()

    from dataclasses import replace

    import numba

    from baja_sim import maneuvers as M
    from baja_sim.road import belgian_block
    from baja_sim.road.contact import wheel_roads
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import VehicleParams

    numba.set_num_threads(1)
    params = VehicleParams()
    model = build_model(params)
    length = 25.0 / 3.6 * 20.0 + 10.0  # as baja_sim.api.run_ride builds it
    load = model.static_corner_load_n
    axles = (float(load[:2].mean()), float(load[2:].mean()))
    belgian_block(10.0)  # imports, the CRG reader
    scenario = M.ride("belgian_block", 25.0, 20.0)
    simulate(M.ride("flat", 25.0, 0.05), params)  # compile / load the kernel cache
    fixed = replace(scenario, road=belgian_block(length), envelope_road=False)
    t_run = _best(lambda: simulate(fixed, params), args.repeat)
    print(f"20 s ride at 25 km/h on a prepared road (kernel only): {t_run:.3f} s")
    for ext in ("psd", "stones", "mirror"):
        t_road = _best(lambda ext=ext: belgian_block(length, extension=ext), args.repeat)
        road = belgian_block(length, extension=ext)
        t_cam = _best(lambda road=road: wheel_roads(road, float(model.P[K.P_R0]), float(model.P[K.P_KT]), axles), 1)
        print(
            f"belgian_block:{ext:6s} {length:.0f} m: build {t_road:.3f} s, per-wheel tandem cams {t_cam:.3f} s; "
            f"together {(t_road + t_cam) / t_run:.2f} x the run"
        )


if __name__ == "__main__":
    main()
