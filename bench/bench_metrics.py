"""Benchmark of the signal-level metrics and the tyre kernel (not run by the tests).

Prints absolute times and ratios against baselines measured in the same run:
- weighting a 20 s record at 1 kHz (FFT exact-analog and IIR) vs a plain RMS;
- PAC89 kernel calls (combined slip) vs the pure-slip kernel.

    .venv/bin/python bench/bench_metrics.py
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit


def _best(fn, repeat=5):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_weighting() -> None:
    from baja_sim.metrics import comfort_summary, weighted_rms

    fs = 1000.0
    x = np.random.default_rng(0).standard_normal(int(20 * fs))
    base = _best(lambda: np.sqrt(np.mean(x * x)))
    t_fft = _best(lambda: weighted_rms(x, "Wb", fs, method="fft"))
    t_iir = _best(lambda: weighted_rms(x, "Wb", fs, method="iir"))
    t_sum = _best(lambda: comfort_summary(x, "Wb", fs))
    print(f"20 s at 1 kHz: plain RMS {base * 1e6:8.1f} us (baseline)")
    print(f"  Wb weighted RMS, fft  {t_fft * 1e3:8.2f} ms  ({t_fft / base:7.0f} x baseline)")
    print(f"  Wb weighted RMS, iir  {t_iir * 1e3:8.2f} ms  ({t_iir / base:7.0f} x baseline)")
    print(f"  comfort_summary (fft) {t_sum * 1e3:8.2f} ms  ({t_sum / base:7.0f} x baseline)")


def bench_tyre() -> None:
    from baja_sim.tyre import load_tir
    from baja_sim.tyre.pac89 import pac89_kernel

    @njit
    def loop(co, n):
        s = 0.0
        for i in range(n):
            fx, fy, mz = pac89_kernel(co, 600.0 + (i % 200), 0.002 * (i % 50), 0.002 * (i % 90), 0.0)
            s += fx + fy + mz
        return s

    props = load_tir()
    n = 1_000_000
    pure, comb = props.coefficient_array(combined=False), props.coefficient_array(combined=True)
    loop(pure, 10), loop(comb, 10)
    t_pure = _best(lambda: loop(pure, n), 3) / n
    t_comb = _best(lambda: loop(comb, n), 3) / n
    print(
        f"PAC89 kernel: pure slip {t_pure * 1e9:6.0f} ns/call (baseline), "
        f"combined {t_comb * 1e9:6.0f} ns/call ({t_comb / t_pure:4.1f} x)"
    )


if __name__ == "__main__":
    bench_weighting()
    bench_tyre()
