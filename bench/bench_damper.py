"""Benchmarks of baja_control.damper (not run by the tests).

1. One 4-corner current command (polynomial inverse eq. 21 + clamping + deliverable force +
   0 A Kwok off state), target <= 50 us, against a plain-Python scalar loop baseline.
2. Each per-level fit on one current level (10 s of SYNTHETIC Random #1 at 500 Hz; Bouc-Wen
   target <= 30 s), as a ratio to one Bouc-Wen simulation of the same series (the unit of work
   of the nonlinear searches), with the optimiser's evaluations and status.
3. The Bouc-Wen kernel: numba per sample vs the numpy twin.
"""

from __future__ import annotations

import time

import numpy as np

from baja_control.damper import fitting, kernels, presets
from baja_control.damper.inverse import CurrentCommand
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import ReferenceDamper


def per_call_us(fn, n=20000):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def python_loop_command(poly, off, demand, v, sel, x):
    """Baseline: the same eq. 21 computation with Python floats, corner by corner."""
    out = []
    bp, cp, bn, cn = poly.b_pos, poly.c_pos, poly.b_neg, poly.c_neg
    for f, vv, s, xx in zip(demand, v, sel, x):
        b, c = (bp, cp) if s >= 0 else (bn, cn)
        sb = sc = 0.0
        p = 1.0
        for bi, ci in zip(b, c):
            sb += bi * p
            sc += ci * p
            p *= vv
        if f == 0.0:
            out.append((0.0, float(off.force(xx, vv))))
            continue
        i = min(max((f - sb) / sc, 0.0), poly.i_max_a) if sc != 0 else 0.0
        out.append((i, sb + sc * i))
    return out


def main() -> None:
    rng = np.random.default_rng(0)
    poly, off = presets.seed_polynomial_model(), presets.seed_off_state_model()
    cmd = CurrentCommand(poly, off)
    demand = np.array([800.0, -600.0, 0.0, 1500.0])
    v = rng.uniform(-0.3, 0.3, 4)
    sel = np.array([1.0, -1.0, 1.0, -1.0])
    x = rng.uniform(-0.02, 0.02, 4)
    nonzero = np.array([800.0, -600.0, 300.0, 1500.0])
    t_cmd = per_call_us(lambda: cmd(demand, v, sel, x))
    t_cmd_nz = per_call_us(lambda: cmd(nonzero, v, sel, x))
    t_caf = per_call_us(lambda: poly.current_and_force(nonzero, v, sel))
    t_base = per_call_us(lambda: python_loop_command(poly, off, demand, v, sel, x), 5000)
    print("1) 4-corner current command (target <= 50 us)")
    print(f"   CurrentCommand, one corner off-state     : {t_cmd:7.1f} us")
    print(f"   CurrentCommand, all demands non-zero     : {t_cmd_nz:7.1f} us")
    print(f"   PolynomialModel.current_and_force        : {t_caf:7.1f} us")
    print(f"   baseline: Python scalar loop (same math)  : {t_base:7.1f} us  -> ratio {t_base / t_cmd:.2f}x")

    damper = ReferenceDamper(seed=1)
    t, xs, vs = excitation.random_displacement("random1", 10.0)
    rec = damper.run(t, xs, vs, 1.5)
    s = fitting.prepare(rec.time_s, rec.displacement_m, rec.current_a, rec.force_n, name="random1@1.5A")
    lv, tb = presets.bouc_wen_table_si("table_3_7")
    cur = np.full(t.size, 1.5)
    kernels.bw_simulate(s.displacement_m, s.velocity_mps, cur, s.dt_s, lv, tb, 0.0)
    t0 = time.perf_counter()
    for _ in range(20):
        kernels.bw_simulate(s.displacement_m, s.velocity_mps, cur, s.dt_s, lv, tb, 0.0)
    t_sim = (time.perf_counter() - t0) / 20
    print("2) per-level fits, one level, 5000 samples (Bouc-Wen target <= 30 s)")
    print(f"   baseline: one Bouc-Wen simulation of the series {t_sim * 1e3:.2f} ms")
    for name in ("bingham", "modified_bingham", "kwok", "bouc_wen"):
        t0 = time.perf_counter()
        res = fitting.fit_model(name, s)
        dt = time.perf_counter() - t0
        st = res.optimiser
        print(
            f"   {name:<17} {dt:7.3f} s = {dt / t_sim:7.0f} simulations; NRMS {res.nrms_pct:.3f} %; "
            f"{st.evaluations} evaluations, {st.n_starts} starts (NRMS "
            f"{st.best_nrms_pct:.3f}..{st.worst_nrms_pct:.3f} %), "
            f"converged {st.converged}"
        )

    kernels.bw_simulate(xs, vs, cur, 0.002, lv, tb, 0.0)
    t0 = time.perf_counter()
    for _ in range(20):
        kernels.bw_simulate(xs, vs, cur, 0.002, lv, tb, 0.0)
    t_nb = (time.perf_counter() - t0) / 20 / t.size * 1e9
    n = 1000
    t0 = time.perf_counter()
    kernels.bw_simulate_np(xs[:n, None].repeat(4, 1), vs[:n, None].repeat(4, 1), np.full((n, 4), 1.5), 0.002, lv, tb)
    t_np = (time.perf_counter() - t0) / n / 4 * 1e9
    print("3) interpolated Bouc-Wen, 500 Hz, 1.5 A")
    print(f"   numba bw_simulate : {t_nb:8.0f} ns/sample")
    print(f"   numpy twin (4 corners): {t_np:8.0f} ns/sample/corner -> numba is {t_np / t_nb:.0f}x faster")


if __name__ == "__main__":
    main()
