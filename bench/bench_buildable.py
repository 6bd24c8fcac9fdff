"""Benchmark of the buildable car against the calibrated defaults: the single-run kernel's
real-time factor and the 441-point ride sweep's wall time, for each vehicle variant and each
source tree, all in the same run, as ratios against the first (tree, variant) measured.

Variants (``--variants``, comma separated):

- ``defaults``: ``config/vehicle.yaml`` as it is, road ``belgian_block`` (the defaults of
  ``baja ride`` / ``baja sweep``);
- ``buildable``: the same file with every buildable-car option on: hard-point suspension
  kinematics (``suspension.kinematics_model: hard_points``), tyre vertical damping from
  the damping ratio (``tyre.vertical_damping_from: damping_ratio``, the file's ratio), slip
  relaxation, the large-slip guard, the torque drive (``drive.mode: torque``), and the road
  ``belgian_block:stones`` (the per-axle tandem cams are the runs' contact preprocessing for
  both variants).

Trees: this checkout, and with ``--baseline-tree DIR`` a checkout of another commit (e.g.
``git archive <commit> | tar -x -C DIR``), run with the same interpreter (``PYTHONPATH``).
Each measurement runs in its own process inside its tree. The single run is timed as
:func:`baja_sim.vehicle.simulate` does it on one numba thread (a 20 s ride at 25 km/h,
100 Hz output): the road's per-wheel contact preprocessing is timed apart and the kernel
figure is the run without it (best of ``--repeat``, over ``--rounds`` alternating rounds).
The sweep is ``baja sweep``'s path (:func:`baja_sim.api.run_sweep`, skyhook G 0..4000 x c_fac
0..1, ideal forces on true states) on the first ``--rows`` c_fac rows, projected to 441.

The machine may be shared: every figure is printed with the 1-minute load average around it,
wall and CPU seconds both (CPU / 2 is what the work would take on two idle cores); the
ratios between trees and variants measured here are the honest comparison. The traces and
sweep records of the two trees are compared (largest difference), so a speed-up that changes
results shows here.

Run: .venv/bin/python bench/bench_buildable.py [--variants defaults,buildable]
     [--baseline-tree DIR] [--rows K] [--repeat N] [--rounds N] [--no-sweep]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
TARGET_RTF = 200.0  # single-run kernel, times real time
TARGET_SWEEP_S = 30.0  # 441 points on the 2 cores [s wall]
VARIANTS = ("defaults", "buildable")

# the vehicle file of a variant, written by the tree under test (its own parameter classes)
CONFIG = r"""
import sys
from baja_control.params.loader import dump_params
from baja_sim.api import load_vehicle
variant, out = sys.argv[1], sys.argv[2]
p = load_vehicle(None)
if variant == "buildable":
    p = p.replace(
        suspension=p.suspension.replace(kinematics_model="hard_points"),
        tyre=p.tyre.replace(vertical_damping_from="damping_ratio", relaxation=True, large_slip_guard=True),
        drive=p.drive.replace(mode="torque"),
    )
elif variant != "defaults":
    raise SystemExit(f"variant {variant!r}; expected defaults or buildable")
with open(out, "w") as f:
    f.write(dump_params(p, "vehicle_simulator"))
"""

# one 20 s ride on one thread: road build, contact preprocessing, kernel; prints one JSON line
SINGLE = r"""
import json, os, sys, time
import numba
numba.set_num_threads(1)
import numpy as np
from baja_sim import maneuvers as M
from baja_sim.api import load_vehicle
from baja_sim.vehicle import runner as R
from baja_sim.vehicle.model import build_model
cfg, road, repeat, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
p = load_vehicle(cfg)
m = build_model(p)
R.simulate(M.ride("flat", 25.0, 0.05), p, model=m)  # numba cache load / compile, not timed
w0 = time.perf_counter()
sc = M.ride(road, 25.0, 20.0, output_rate_hz=100.0)
build = time.perf_counter() - w0
R.simulate(sc, p, model=m)
def best(fn):
    w, c = 1e9, 1e9
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        r = fn()
        w, c = min(w, time.perf_counter() - w0), min(c, time.process_time() - c0)
    return w, c, r
load0 = os.getloadavg()[0]
cam_w, cam_c, _ = best(lambda: R._road_arrays(sc, m, p))
run_w, run_c, tr = best(lambda: R.simulate(sc, p, model=m))
np.savez(out, position=tr.position_m, accel=tr.accel_body_mps2, fz=tr.tyre_vertical_force_n,
         stroke=tr.damper_stroke_m, wacc=tr.wheel_vertical_accel_mps2)
print(json.dumps({"build_s": build, "cam_wall_s": cam_w, "cam_cpu_s": cam_c, "run_wall_s": run_w,
                  "run_cpu_s": run_c, "duration_s": sc.duration_s, "load0": load0, "load1": os.getloadavg()[0]}))
"""

# the sweep as ``baja sweep`` runs it; prints one JSON line
SWEEP = r"""
import json, os, sys, time
import numpy as np
from baja_sim.studies.runner import run_sweep
from baja_sim.studies.sweep import SweepSpec, evaluate_chunks, evaluate_points
cfg, road, rows, duration, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
gains = tuple(float(g) for g in np.linspace(0.0, 4000.0, 21))
cfacs = tuple(float(f"{c:.3g}") for c in np.linspace(0.0, 1.0, 21))[:rows]
warm = SweepSpec("ride", "skyhook", (0.0,), (0.5,), duration_s=1.5, road=road, config=cfg)
evaluate_points(warm, warm.points())  # numba cache load / compile, not timed
list(evaluate_chunks(warm, [warm.points()]))
spec = SweepSpec("ride", "skyhook", gains, cfacs, duration_s=duration, road=road, config=cfg)
load0 = os.getloadavg()[0]
w0, c0 = time.perf_counter(), time.process_time()
recs = run_sweep(spec, out, progress=False)
w1, c1 = time.perf_counter(), time.process_time()
import numba
print(json.dumps({"points": len(recs), "wall_s": w1 - w0, "cpu_s": c1 - c0, "load0": load0,
                  "load1": os.getloadavg()[0], "threads": numba.get_num_threads()}))
"""


def _child(tree: Path, script: str, *argv: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    r = subprocess.run(
        [sys.executable, "-c", script, *argv], cwd=tree, env=env, capture_output=True, text=True, timeout=1800
    )
    if r.returncode != 0:
        raise SystemExit(f"bench_buildable: child in {tree} failed:\n{r.stderr[-3000:]}")
    lines = r.stdout.strip().splitlines()
    return json.loads(lines[-1]) if lines else {}


def _road(variant: str) -> str:
    return "belgian_block:stones" if variant == "buildable" else "belgian_block"


def _trace_diff(a: Path, b: Path) -> float:
    """Largest |x - y| / max(1, |y|) over the saved trace channels of two single runs."""
    import numpy as np

    da, db = np.load(a), np.load(b)
    worst = 0.0
    for k in db.files:
        x, y = da[k], db[k]
        if x.shape != y.shape:
            return float("inf")
        worst = max(worst, float(np.max(np.abs(x - y) / np.maximum(1.0, np.abs(y)))))
    return worst


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated: defaults, buildable")
    ap.add_argument("--baseline-tree", type=Path, default=None, help="checkout of the baseline commit (optional)")
    ap.add_argument("--rows", type=int, default=21, help="c_fac rows of 21 sweep points (21 = the 441-point grid)")
    ap.add_argument("--duration", type=float, default=20.0, help="simulated seconds per sweep run")
    ap.add_argument("--repeat", type=int, default=3, help="single runs per process (the fastest counts)")
    ap.add_argument("--rounds", type=int, default=2, help="alternating rounds of the single-run measurements")
    ap.add_argument("--no-sweep", action="store_true", help="single runs only")
    args = ap.parse_args()
    variants = [v for v in args.variants.split(",") if v]
    for v in variants:
        if v not in VARIANTS:
            raise SystemExit(f"--variants: {v!r}; expected a comma-separated list of {', '.join(VARIANTS)}")
    if not 1 <= args.rows <= 21:
        raise SystemExit(f"--rows {args.rows}: expected 1..21")
    trees: list[tuple[str, Path]] = []
    if args.baseline_tree is not None:
        if not (args.baseline_tree / "baja_sim").is_dir():
            raise SystemExit(f"--baseline-tree {args.baseline_tree}: no baja_sim/ there; expected a source checkout")
        trees.append(("baseline", args.baseline_tree.resolve()))
    trees.append(("this tree", HERE))
    print(f"cores: {os.cpu_count()}  load average: {os.getloadavg()}")

    with tempfile.TemporaryDirectory(prefix="bench_buildable_") as tmp:
        d = Path(tmp)
        cfg: dict[tuple[str, str], Path] = {}
        for tname, tree in trees:
            for v in variants:
                path = d / f"{tname.replace(' ', '_')}_{v}.yaml"
                _child(tree, CONFIG, v, str(path))
                cfg[tname, v] = path

        single: dict[tuple[str, str], dict] = {}
        for _ in range(args.rounds):
            for tname, tree in trees:
                for v in variants:
                    out = d / f"{tname.replace(' ', '_')}_{v}.npz"
                    r = _child(tree, SINGLE, str(cfg[tname, v]), _road(v), str(args.repeat), str(out))
                    old = single.get((tname, v))
                    if old is None or r["run_cpu_s"] - r["cam_cpu_s"] < old["run_cpu_s"] - old["cam_cpu_s"]:
                        single[tname, v] = r
        ref = single[trees[0][0], variants[0]]
        ref_k = ref["run_cpu_s"] - ref["cam_cpu_s"]
        print(
            "\nsingle 20 s ride, 1 thread (CPU s, fastest; kernel = run - road contact preprocessing; "
            f"ratios: speed against {trees[0][0]} / {variants[0]})"
        )
        for (tname, v), r in single.items():
            k_cpu = r["run_cpu_s"] - r["cam_cpu_s"]
            k_wall = r["run_wall_s"] - r["cam_wall_s"]
            print(
                f"  {tname:>9} {v:>9}: kernel {k_cpu:.3f} s CPU -> {r['duration_s'] / k_cpu:5.0f}x real time "
                f"(wall {r['duration_s'] / k_wall:4.0f}x; {ref_k / k_cpu:.2f}x the reference); with the "
                f"contact preprocessing {r['duration_s'] / r['run_cpu_s']:4.0f}x; road build {r['build_s']:.2f} s, "
                f"cams {r['cam_cpu_s']:.3f} s  [load {r['load0']:.2f} -> {r['load1']:.2f}]"
            )
        for v in variants:
            k = {t: single[t, v]["run_cpu_s"] - single[t, v]["cam_cpu_s"] for t, _ in trees}
            target = "met" if single["this tree", v]["duration_s"] / k["this tree"] >= TARGET_RTF else "NOT met"
            line = f"  {v}: target >= {TARGET_RTF:g}x real time {target} on this tree"
            if len(trees) > 1:
                diff = _trace_diff(d / f"this_tree_{v}.npz", d / f"baseline_{v}.npz")
                speed = k["baseline"] / k["this tree"]
                line += f"; this tree {speed:.2f}x the baseline's speed, traces differ by {diff:.3g}"
            print(line)

        if args.no_sweep:
            return
        n = 21 * args.rows
        scale = 441 / n
        sweeps: dict[tuple[str, str], dict] = {}
        print(f"\nsweep: {n} points ({args.rows} c_fac rows x 21 gains) projected to 441 x {scale:.2f}")
        for tname, tree in trees:
            for v in variants:
                out = d / f"sweep_{tname.replace(' ', '_')}_{v}"
                r = _child(tree, SWEEP, str(cfg[tname, v]), _road(v), str(args.rows), str(args.duration), str(out))
                r["records"] = json.loads((out / "sweep.json").read_text())
                sweeps[tname, v] = r
                print(
                    f"  {tname:>9} {v:>9}: {r['points']} points {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU -> "
                    f"441 points {r['wall_s'] * scale:.1f} s wall (CPU/2 {r['cpu_s'] * scale / 2:.1f} s); "
                    f"{r['threads']} kernel threads  [load {r['load0']:.2f} -> {r['load1']:.2f}]"
                )
        base = sweeps[trees[0][0], variants[0]]
        for (tname, v), r in sweeps.items():
            ok = r["wall_s"] * scale <= TARGET_SWEEP_S
            print(
                f"  {tname:>9} {v:>9}: {base['wall_s'] / r['wall_s']:.2f}x the reference's wall speed, "
                f"{base['cpu_s'] / r['cpu_s']:.2f}x its CPU; target <= {TARGET_SWEEP_S:g} s wall "
                f"{'met' if ok else 'NOT met'}"
            )
        if len(trees) > 1:
            sys.path.insert(0, str(HERE / "bench"))
            from bench_sweep import max_rel_diff

            for v in variants:
                diff, key = max_rel_diff(sweeps["this tree", v]["records"], sweeps["baseline", v]["records"])
                print(f"  {v}: records of this tree and the baseline differ by at most {diff:.3g} ({key or '-'})")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
