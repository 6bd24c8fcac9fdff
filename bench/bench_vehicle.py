"""Benchmark of the 12-DOF model: real-time factor on a 20 s Belgian-paving run (one core),
beside the same equations integrated by scipy solve_ivp in the same run, and the throughput
of a batch of parameter sets (441 = a 21 x 21 sweep; a reduced count is run and extrapolated).

Run: .venv/bin/python bench/bench_vehicle.py [--batch N] [--ivp-seconds S]
"""

from __future__ import annotations

import argparse
import os
import time


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=8, help="runs in the batch measurement (extrapolated to 441)")
    ap.add_argument("--ivp-seconds", type=float, default=2.0, help="simulated seconds for solve_ivp (slow)")
    ap.add_argument("--full", action="store_true", help="run all 441 runs (21 c_fac x 21 curve scales) in chunks of 49")
    args = ap.parse_args()

    import numba
    import numpy as np
    from scipy.integrate import solve_ivp

    from baja_sim import maneuvers as M
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle import simulate, simulate_batch
    from baja_sim.vehicle.model import RoadArrays, build_model, f, initial_state, rear_effective_radius
    from baja_sim.vehicle_params import PassiveDamperParams, VehicleParams

    params = VehicleParams()
    scenario = M.ride("belgian_block", 25.0, 20.0, output_rate_hz=100.0)
    numba.set_num_threads(1)
    simulate(M.ride("flat", 25.0, 0.05), params)  # compile / load cache
    t0 = time.perf_counter()
    simulate(scenario, params)
    el = time.perf_counter() - t0
    rtf = scenario.duration_s / el
    print(
        f"12-DOF fixed-step RK4 (h = {params.integration.step_s * 1e3:g} ms, numba, 1 thread): "
        f"20 s Belgian block in {el:.3f} s -> real-time factor {rtf:.1f}x (target >= 50x)"
    )

    # the same equations through scipy solve_ivp (RK45, adaptive), for the first seconds
    model = build_model(params)
    from baja_sim.road.contact import wheel_roads

    # the road as simulate() preprocesses it (the profile's contact model, each axle's static load)
    load = model.static_corner_load_n
    road = RoadArrays(
        wheel_roads(
            scenario.road,
            float(model.P[K.P_R0]),
            float(model.P[K.P_KT]),
            (float(load[:2].mean()), float(load[2:].mean())),
        ),
        scenario.road.s0_m,
        scenario.road.ds_m,
    )
    v = 25.0 / 3.6
    u = np.array([0.0, v / rear_effective_radius(model), 0, 0, 0, 0])
    x0 = initial_state(model, v, 0.5 * (road.z[0, 0] + road.z[1, 0]))
    T = args.ivp_seconds
    f(0.0, x0, u, (model, road))
    t0 = time.perf_counter()
    sol = solve_ivp(
        lambda t, x: f(t, x, u, (model, road)), (0.0, T), x0, method="RK45", rtol=1e-6, atol=1e-8, max_step=0.002
    )
    el_ivp = time.perf_counter() - t0
    rtf_ivp = T / el_ivp
    print(
        f"same equations, scipy solve_ivp RK45 (rtol 1e-6, max_step 2 ms): {T:g} s in {el_ivp:.2f} s "
        f"-> real-time factor {rtf_ivp:.2f}x ({sol.nfev} evaluations); numba fixed-step is "
        f"{rtf / rtf_ivp:.0f}x faster"
    )
    # accuracy: the same 2 s by the fixed-step kernel vs solve_ivp
    tr = simulate(M.Scenario("cmp", T, M.constant(v), road=scenario.road, output_rate_hz=1000.0), params)
    dz = np.max(np.abs(np.interp(sol.t, tr.time_s, tr.position_m[:, 2]) - sol.y[2]))
    print(f"  CoM height difference fixed-step vs solve_ivp over {T:g} s: max {dz * 1e3:.3f} mm")

    # batch throughput (parallel over runs)
    ncpu = os.cpu_count() or 1
    numba.set_num_threads(ncpu)
    cf = np.linspace(0.0, 1.0, args.batch)
    plist = [
        VehicleParams(passive_damper=PassiveDamperParams(curve_scale=params.passive_damper.curve_scale, c_fac=float(c)))
        for c in cf
    ]
    simulate_batch(M.ride("flat", 25.0, 0.05), plist[:2])  # compile / load cache
    t0 = time.perf_counter()
    simulate_batch(scenario, plist)
    el_b = time.perf_counter() - t0
    per_run = el_b / args.batch
    print(
        f"batch of {args.batch} runs (c_fac sweep) on {ncpu} threads: {el_b:.2f} s, {per_run:.3f} s/run "
        f"-> 441 runs extrapolated {441 * per_run:.0f} s ({args.batch * 20.0 / el_b:.0f} simulated s per s)"
    )
    print(f"ratio batch throughput / single-run: {(args.batch * 20.0 / el_b) / rtf:.2f}")
    if args.full:
        grid = [(float(c), float(k)) for c in np.linspace(0.0, 1.0, 21) for k in np.linspace(0.5, 2.0, 21)]
        t0 = time.perf_counter()
        wb = []
        from baja_sim.metrics.comfort import weighted_rms

        for i in range(0, len(grid), 49):
            chunk = [
                VehicleParams(passive_damper=PassiveDamperParams(c_fac=c, curve_scale=k)) for c, k in grid[i : i + 49]
            ]
            for tr in simulate_batch(scenario, chunk):
                wb.append(weighted_rms(tr.accel_body_mps2[100:, 2], "Wb", fs_hz=100.0))
        el_f = time.perf_counter() - t0
        print(
            f"full batch of {len(grid)} runs (21 c_fac x 21 curve scales, chunks of 49): {el_f:.1f} s "
            f"({len(grid) * 20.0 / el_f:.0f} simulated s per s); Wb range {min(wb):.2f}..{max(wb):.2f} m/s^2"
        )


if __name__ == "__main__":
    main()
