"""Benchmark of ``baja sweep``: the 21 x 21 ride grid (skyhook G 0..4000 x c_fac 0..1, 20 s on
the Belgian block at 25 km/h, ideal forces on true states), as ``baja sweep`` runs it
(runner.run_sweep: kernel + metrics + point store), against a baseline measured in the same
run, back to back:

- the sweep code of a baseline checkout (``--baseline-tree``, e.g. made with
  ``git worktree add --detach /tmp/sweep_old <commit>``), same grid, same machine;
- the Python closed loop (baja_sim.closed_loop via :func:`baja_sim.studies.sweep.run_point`, the
  single run of :mod:`baja_sim.api`: what a per-step controller hook costs) on a few points,
  extrapolated.

Target: <= 30 s wall for the 441 points on this 2-core machine. Each sweep runs in its own
process (cold numba dispatch after a warm-up run, as the CLI does) on the first ``--rows`` c_fac
rows of 21 points (21 = the full grid); the figure for 441 points is projected linearly. Wall
and CPU seconds (all threads) are printed: other processes on the machine slow the wall figures,
so the load average is printed around every measurement, and CPU / 2 is the wall time the same
work would take on two otherwise idle cores. The records of the two trees are compared (largest
relative difference of every metric).

The kernel runs on numba's thread count (NUMBA_NUM_THREADS, default: the cores); each
line says how many threads it had.

Run: .venv/bin/python bench/bench_sweep.py [--rows K] [--baseline-tree DIR] [--baseline-runs N]
     [--split]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
TARGET_S = 30.0  # the 441-point sweep on the 2 cores [s wall]

# runs inside the tree under test (cwd and sys.path[0] = that tree); prints one JSON line
CHILD = r"""
import json, os, sys, time
import numpy as np
from baja_sim.studies.runner import run_sweep
from baja_sim.studies.sweep import SweepSpec, evaluate_chunks, evaluate_points
rows, duration, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
gains = tuple(float(g) for g in np.linspace(0.0, 4000.0, 21))
cfacs = tuple(float(f"{c:.3g}") for c in np.linspace(0.0, 1.0, 21))[:rows]
warm = SweepSpec("ride", "skyhook", (0.0,), (0.5,), duration_s=1.5)
evaluate_points(warm, warm.points())  # numba cache load / compile, not timed
list(evaluate_chunks(warm, [warm.points()]))  # the sweep's own kernel path, likewise
spec = SweepSpec("ride", "skyhook", gains, cfacs, duration_s=duration)
load0 = os.getloadavg()[0]
w0, c0 = time.perf_counter(), time.process_time()
recs = run_sweep(spec, out, progress=False)
w1, c1 = time.perf_counter(), time.process_time()
import numba
print(json.dumps({"points": len(recs), "wall_s": w1 - w0, "cpu_s": c1 - c0, "load0": load0,
                  "load1": os.getloadavg()[0], "threads": numba.get_num_threads()}))
"""


def run_tree(tree: Path, rows: int, duration: float, out: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    r = subprocess.run(
        [sys.executable, "-c", CHILD, str(rows), str(duration), str(out)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        raise SystemExit(f"bench_sweep: sweep in {tree} failed:\n{r.stderr[-3000:]}")
    res = json.loads(r.stdout.strip().splitlines()[-1])
    res["records"] = json.loads((out / "sweep.json").read_text())
    return res


def max_rel_diff(a: list[dict], b: list[dict]) -> tuple[float, str]:
    """Largest |x - y| / max(1, |y|) over every numeric metric of matching records."""
    import numpy as np

    worst, where = 0.0, ""
    for ra, rb in zip(a, b):
        for k, vb in rb.items():
            va = ra.get(k)
            if isinstance(vb, bool) or not isinstance(vb, (int, float, list)) or va is None:
                continue
            try:
                x, y = np.asarray(va, float), np.asarray(vb, float)
            except (TypeError, ValueError):
                continue
            d = float(np.max(np.abs(x - y) / np.maximum(1.0, np.abs(y)))) if x.shape == y.shape else float("inf")
            if d > worst:
                worst, where = d, k
    return worst, where


def split(duration: float) -> None:
    """Kernel vs metrics per run on one 16-point chunk, in this process (this tree)."""
    import numpy as np

    from baja_sim.studies.sweep import SweepSpec, evaluate_points, kernel_fields, kernel_records, simulate_kernel

    gains = tuple(float(g) for g in np.linspace(0.0, 4000.0, 21))
    spec = SweepSpec("ride", "skyhook", gains, (0.5,), duration_s=duration)
    warm = SweepSpec("ride", "skyhook", (0.0,), (0.5,), duration_s=1.5)
    evaluate_points(warm, warm.points())
    pts = spec.points()[:16]
    w0, c0 = time.perf_counter(), time.process_time()
    ch = simulate_kernel(spec, pts, fields=kernel_fields(spec, False))  # as the sweep runs it
    w1, c1 = time.perf_counter(), time.process_time()
    kernel_records(spec, ch, False)
    w2, c2 = time.perf_counter(), time.process_time()
    n = len(pts)
    print(
        f"split (16-point chunk, this tree): setup + kernel {(w1 - w0) / n:.3f} s wall / {(c1 - c0) / n:.3f} s CPU "
        f"per run; metrics (ride_summary) {(w2 - w1) / n:.3f} s wall / {(c2 - c1) / n:.3f} s CPU per run; "
        f"steps per run {int(round(duration / 1e-3)) + 1} (RK4, 4 derivative evaluations each)"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=21, help="c_fac rows of 21 points to run (21 = the 441-point grid)")
    ap.add_argument("--duration", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument(
        "--baseline-tree",
        type=Path,
        default=Path("/tmp/sweep_old"),
        help="checkout of the baseline commit (skipped if missing)",
    )
    ap.add_argument("--baseline-runs", type=int, default=2, help="Python closed-loop runs (extrapolated); 0: skip")
    ap.add_argument("--split", action="store_true", help="also print kernel vs metrics per run (this tree)")
    args = ap.parse_args()
    if not 1 <= args.rows <= 21:
        raise SystemExit(f"--rows {args.rows}: expected 1..21")
    n = 21 * args.rows
    scale = 441 / n
    print(
        f"cores: {os.cpu_count()}  load average: {os.getloadavg()}  grid subset: {n} points "
        f"({args.rows} c_fac rows), projected to 441 x {scale:.2f}"
    )

    with tempfile.TemporaryDirectory() as d:
        res = {}
        trees = [("baseline", args.baseline_tree)] if (args.baseline_tree / "baja_sim").is_dir() else []
        if not trees:
            print(f"baseline tree {args.baseline_tree} missing: only this tree is measured")
        for name, tree in trees + [("this tree", HERE)]:
            r = res[name] = run_tree(tree, args.rows, args.duration, Path(d) / name.replace(" ", "_"))
            print(
                f"{name:>10} ({tree}): {r['points']} points in {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU "
                f"-> 441 points: {r['wall_s'] * scale:.1f} s wall, CPU/2 {r['cpu_s'] * scale / 2:.1f} s "
                f"({r['threads']} kernel thread{'s' * (r['threads'] != 1)}; load {r['load0']:.2f} -> {r['load1']:.2f})"
            )
        new = res["this tree"]
        if "baseline" in res:
            old = res["baseline"]
            diff, key = max_rel_diff(new["records"], old["records"])
            print(
                f"ratio baseline / this tree: wall {old['wall_s'] / new['wall_s']:.2f}x, "
                f"CPU {old['cpu_s'] / new['cpu_s']:.2f}x; records differ by at most {diff:.3g} (relative, {key or '-'})"
            )
        ok = new["wall_s"] * scale <= TARGET_S
        what = "441 points" if n == 441 else f"441 points (projected from {n})"
        print(
            f"target {TARGET_S:g} s wall for {what}: {'met' if ok else 'NOT met'} in this run: "
            f"{new['wall_s'] * scale:.1f} s wall on {new['threads']} kernel thread{'s' * (new['threads'] != 1)} "
            f"at load {new['load0']:.2f} (CPU/2 {new['cpu_s'] * scale / 2:.1f} s)"
        )

    if args.baseline_runs > 0:
        import numpy as np

        from baja_sim.studies.sweep import SweepSpec, run_point

        gains = tuple(float(g) for g in np.linspace(0.0, 4000.0, 21))
        spec = SweepSpec("ride", "skyhook", gains, (0.5,), duration_s=args.duration)
        w0 = time.perf_counter()
        for p in spec.points()[1 : 1 + args.baseline_runs]:
            run_point(spec, p)
        per = (time.perf_counter() - w0) / args.baseline_runs
        print(
            f"Python closed loop: {per:.2f} s per run -> {per * 441:.0f} s for 441 on one core "
            f"({per * 441 / 2:.0f} s on 2); ratio to this tree's sweep: {per * 441 / (new['wall_s'] * scale):.1f}x "
            f"(load {os.getloadavg()[0]:.2f})"
        )
    if args.split:
        split(args.duration)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
