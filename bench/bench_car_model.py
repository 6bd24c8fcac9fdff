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

Run: .venv/bin/python bench/bench_car_model.py [--repeat N] [--rounds N] [--batch N] [--baseline-src DIR]
(``--batch N``: also the CPU time per run of a batch of N default cars, as the sweeps run them.)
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
batch = None
if {batch}:
    from baja_sim.vehicle import simulate_batch
    from baja_sim.vehicle_params import PassiveDamperParams
    plist = [VehicleParams(passive_damper=PassiveDamperParams(c_fac=c)) for c in [i / {batch} for i in range({batch})]]
    simulate_batch(M.ride("flat", 25.0, 0.05), plist[:2])
    t0 = time.process_time(); simulate_batch(sc, plist); batch = (time.process_time() - t0) / {batch}
print(json.dumps({{"elapsed_s": best, "batch_cpu_s_per_run": batch}}))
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


def _batch(n: int) -> float:
    """CPU seconds per run of a batch of ``n`` default cars (c_fac sweep), all threads."""
    from baja_sim import maneuvers as M
    from baja_sim.vehicle import simulate_batch
    from baja_sim.vehicle_params import PassiveDamperParams, VehicleParams

    plist = [VehicleParams(passive_damper=PassiveDamperParams(c_fac=i / n)) for i in range(n)]
    simulate_batch(M.ride("flat", 25.0, 0.05), plist[:2])
    t0 = time.process_time()
    simulate_batch(M.ride("belgian_block", 25.0, 20.0, output_rate_hz=100.0), plist)
    return (time.process_time() - t0) / n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3, help="runs per variant (the fastest counts)")
    ap.add_argument("--batch", type=int, default=0, help="also time a batch of N default cars (CPU s per run)")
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
    batch: dict[str, float] = {}
    for _ in range(args.rounds):
        if args.baseline_src:
            env = {**os.environ, "PYTHONPATH": args.baseline_src}
            out = subprocess.run(
                [sys.executable, "-c", _RIDE.format(repeat=args.repeat, batch=args.batch)],
                env=env,
                capture_output=True,
                text=True,
                timeout=600,
                check=True,
                cwd=args.baseline_src,
            )
            rec = json.loads(out.stdout.strip().splitlines()[-1])
            best["previous"] = min(best.get("previous", 1e9), rec["elapsed_s"])
            if rec["batch_cpu_s_per_run"]:
                batch["previous"] = min(batch.get("previous", 1e9), rec["batch_cpu_s_per_run"])
        if args.batch:
            batch["current"] = min(batch.get("current", 1e9), _batch(args.batch))
        for name, params in variants:
            best[name] = min(best.get(name, 1e9), _time(params, args.repeat))
    base = best.get("previous")
    if base:
        print(f"previous kernel ({args.baseline_src}): 20 s ride in {base:.3f} s CPU -> {20.0 / base:.0f}x real time")
    if "current" in batch:
        prev = batch.get("previous")
        rel = f" ({prev / batch['current']:.2f}x the previous kernel's {prev:.3f} s)" if prev else ""
        print(
            f"batch of {args.batch} default cars: {batch['current']:.3f} CPU s per 20 s run{rel}; 441 runs on 2 "
            f"cores about {441 * batch['current'] / 2:.0f} s"
        )
    ref = best[variants[0][0]]
    for name, _params in variants:
        el = best[name]
        rel = f", {base / el:.2f}x the previous kernel's speed" if base else ""
        print(f"{name}: 20 s ride in {el:.3f} s CPU -> {20.0 / el:.0f}x real time ({ref / el:.2f}x the default{rel})")


if __name__ == "__main__":
    main()
