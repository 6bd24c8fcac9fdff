"""Benchmark of the car model's options: real-time factor of one 20 s Belgian-block ride
(one thread, 100 Hz output) with the swing-arm kinematics and the prescribed axle speed,
with the hard-point tables, and with every new option on (hard points, torque drive, slip
relaxation, tyre damping from its ratio), as ratios to the first measured in the same run.
Times are the process's CPU time (the fastest of ``--repeat`` runs), so other work on a
shared machine stretches them less than the wall clock; the variants and the previous
kernel alternate over ``--rounds`` rounds, the fastest of each counts.

``--baseline-src DIR``: also time the same ride with the source tree in DIR (e.g. a
``git archive`` of the commit before a change) in a subprocess, so the ratio against the
previous kernel comes from the same machine at the same time.

Run: .venv/bin/python bench/bench_car_model.py [--repeat N] [--rounds N] [--baseline-src DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

_RIDE = """
import json, time, numba
numba.set_num_threads(1)
from baja_sim import maneuvers as M
from baja_sim.vehicle import simulate
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams
p = VehicleParams()
sc = M.ride("belgian_block", 25.0, 20.0, output_rate_hz=100.0)
simulate(M.ride("flat", 25.0, 0.05), p)
m = build_model(p)
best = 1e9
for _ in range({repeat}):
    t0 = time.process_time(); simulate(sc, p, model=m); best = min(best, time.process_time() - t0)
print(json.dumps({{"elapsed_s": best}}))
"""


def _time(params, repeat: int) -> float:
    from baja_sim import maneuvers as M
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model

    sc = M.ride("belgian_block", 25.0, 20.0, output_rate_hz=100.0)
    m = build_model(params)
    simulate(M.ride("flat", 25.0, 0.05), params, model=m)
    best = 1e9
    for _ in range(repeat):
        t0 = time.process_time()
        simulate(sc, params, model=m)
        best = min(best, time.process_time() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3, help="runs per variant (the fastest counts)")
    ap.add_argument("--rounds", type=int, default=2, help="alternating rounds of all variants")
    ap.add_argument("--baseline-src", default="", help="source tree of the previous kernel (optional)")
    args = ap.parse_args()

    import numba

    from baja_sim.vehicle_params import VehicleParams

    numba.set_num_threads(1)
    p = VehicleParams()
    hp = p.replace(suspension=p.suspension.replace(kinematics_model="hard_points"))
    every = hp.replace(
        drive=hp.drive.replace(mode="torque"),
        tyre=hp.tyre.replace(relaxation=True, vertical_damping_from="damping_ratio"),
    )
    variants = [("swing arm, prescribed speed (default)", p), ("hard points", hp), ("all new options on", every)]
    best: dict[str, float] = {}
    for _ in range(args.rounds):
        if args.baseline_src:
            env = {**os.environ, "PYTHONPATH": args.baseline_src}
            out = subprocess.run(
                [sys.executable, "-c", _RIDE.format(repeat=args.repeat)],
                env=env,
                capture_output=True,
                text=True,
                timeout=600,
                check=True,
                cwd=args.baseline_src,
            )
            el = json.loads(out.stdout.strip().splitlines()[-1])["elapsed_s"]
            best["previous"] = min(best.get("previous", 1e9), el)
        for name, params in variants:
            best[name] = min(best.get(name, 1e9), _time(params, args.repeat))
    base = best.get("previous")
    if base:
        print(f"previous kernel ({args.baseline_src}): 20 s ride in {base:.3f} s CPU -> {20.0 / base:.0f}x real time")
    ref = best[variants[0][0]]
    for name, _params in variants:
        el = best[name]
        rel = f", {base / el:.2f}x the previous kernel's speed" if base else ""
        print(f"{name}: 20 s ride in {el:.3f} s CPU -> {20.0 / el:.0f}x real time ({ref / el:.2f}x the default{rel})")


if __name__ == "__main__":
    main()
