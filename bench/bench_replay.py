"""Benchmark: validation replay (``baja replay BAG --mode validate``) against real time.

Validates the shipped synthetic sample (6 s drive, 601 samples at 100 Hz) and a longer
drive made the same way (60 s, ideal sensors, written as CSV and imported, in a
temporary directory). Each measurement runs in a fresh Python process: one warm-up
validation (imports, numba dispatch: see below), then ``--repeats`` timed ones; the
figures are medians of wall time and of process CPU time (CPU time is less disturbed
by other work on the machine; the target is on wall time). The real-time factor is
drive duration / wall time of the whole ``validate_drive`` (open and read the bag,
vehicle file, model build, simulation, sensor model, metrics; no plots).

Numba: the warm-up excludes one-time compilation from the timed runs. That is only
fair if the compiled kernels are cached on disk (``cache=True``; NUMBA_CACHE_DIR or
``__pycache__``), so a new ``baja replay`` process loads rather than compiles them;
the bench reports the dispatcher's cache hits/misses of the warm-up in a fresh process
and says which. It also times whole cold ``baja replay`` processes (Python start,
imports, loading the cached kernels included), the figure a user sees.

Baseline measured in the same run: ``--baseline-tree DIR`` (e.g. ``git worktree add
/tmp/replay_old HEAD~1``) times that tree's code on the same bags, alternating with
this tree; without it, this tree with the streaming per-sample sensor model
(baja_sim.sensors.emulate) instead of the vectorised ideal_frames.

    .venv/bin/python bench/bench_replay.py [--repeats 5] [--rounds 2] [--baseline-tree DIR]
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

REPO = Path(__file__).resolve().parents[1]
BAG = REPO / "bags" / "samples" / "synthetic_bump"

# Runs in a child process with the tree under test first on sys.path.
WORKER = r"""
import json, statistics, sys, time
bag, repeats, streaming = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
t0 = time.perf_counter()
from baja_sim.bag import model_channels
from baja_sim.bag.measured import load_measured
from baja_sim.bag.validate import validate_drive
from baja_sim.vehicle import kernel as K
if streaming:
    model_channels._is_ideal = lambda p: False
first = validate_drive(bag)
first_s = time.perf_counter() - t0
kernels = [K.integrate]
cache = {"hits": sum(int(sum(k.stats.cache_hits.values())) for k in kernels),
         "misses": sum(int(sum(k.stats.cache_misses.values())) for k in kernels),
         "kernels": [k.py_func.__name__ for k in kernels],
         "dir": ", ".join(sorted({str(k.stats.cache_path) for k in kernels}))}
walls, cpus, sims, loads = [], [], [], []
for _ in range(repeats):
    w, c = time.perf_counter(), time.process_time()
    r = validate_drive(bag)
    walls.append(time.perf_counter() - w); cpus.append(time.process_time() - c); sims.append(r.sim_wall_s)
    w = time.perf_counter(); load_measured(bag); loads.append(time.perf_counter() - w)
med = statistics.median
print(json.dumps({"duration_s": float(first.time_s[-1] - first.time_s[0]), "samples": len(first.time_s),
                  "channels": len(first.metrics), "wall_s": med(walls), "cpu_s": med(cpus), "sim_s": med(sims),
                  "load_s": med(loads), "first_call_s": first_s, "numba": cache}))
"""

CLI = r"""
import contextlib, io, json, sys, time
t0 = time.perf_counter()
from baja_sim.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    main(["replay", sys.argv[1], "--mode", "validate", "--json"])
from baja_sim.vehicle import kernel as K
s = K.integrate.stats
print(json.dumps({"in_process_s": time.perf_counter() - t0, "hits": int(sum(s.cache_hits.values())),
                  "misses": int(sum(s.cache_misses.values()))}))
"""


def _env(tree: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def measure(tree: Path, bag: Path, repeats: int, streaming: bool = False) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", WORKER, str(bag), str(repeats), "1" if streaming else "0"],
        cwd=tree,
        env=_env(tree),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def cold_cli(tree: Path, bag: Path) -> dict:
    import resource

    r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", CLI, str(bag)], cwd=tree, env=_env(tree), capture_output=True, text=True, check=True
    )
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["process_s"] = time.perf_counter() - t0
    res["cpu_s"] = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
    return res


def long_bag(tmp: Path, duration_s: float = 60.0) -> Path:
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import import_csv
    from baja_sim.bag.make_samples import perturbed_vehicle, synthetic_channels, write_csv

    map_path = REPO / "config" / "channels" / "seed_edaq.yaml"
    t, ch = synthetic_channels(perturbed_vehicle(), noisy=False, duration_s=duration_s)
    write_csv(tmp / "long.csv", t, ch, load_channel_map(map_path), ["SYNTHETIC benchmark drive"])
    import_csv(tmp / "long.csv", map_path, tmp / "long", road="bump")
    return tmp / "long"


def _load() -> str:
    try:
        return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg()) + f" on {os.cpu_count()} CPUs"
    except OSError:
        return "load average unknown"


def _row(label: str, r: dict) -> str:
    d = r["duration_s"]
    return (
        f"  {label:<34} wall {r['wall_s'] * 1e3:8.1f} ms -> {d / r['wall_s']:5.1f}x real time | "
        f"CPU {r['cpu_s'] * 1e3:8.1f} ms -> {d / r['cpu_s']:5.1f}x | sim+sensors {r['sim_s'] * 1e3:7.1f} ms | "
        f"load bag {r['load_s'] * 1e3:6.1f} ms"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="timed validations per process")
    ap.add_argument("--rounds", type=int, default=2, help="alternating new/baseline processes per drive")
    ap.add_argument("--baseline-tree", type=Path, default=None, help="another checkout to compare with (old code)")
    args = ap.parse_args(argv)
    base_tree = args.baseline_tree.resolve() if args.baseline_tree else None
    base_label = f"baseline {base_tree}" if base_tree else "baseline: streaming sensor model"

    print(f"start: {_load()}")
    with tempfile.TemporaryDirectory() as tmp:
        bags = {"6 s sample": BAG, "60 s drive": long_bag(Path(tmp))}
        results: dict[str, dict[str, list[dict]]] = {}
        for name, bag in bags.items():
            runs: dict[str, list[dict]] = {"new": [], "base": []}
            for _ in range(args.rounds):  # alternate, so both see the same machine load
                runs["new"].append(measure(REPO, bag, args.repeats))
                runs["base"].append(measure(base_tree or REPO, bag, args.repeats, streaming=base_tree is None))
            results[name] = runs
        cold = {
            "new": [cold_cli(REPO, BAG) for _ in range(2)],
            "base": [cold_cli(base_tree, BAG) for _ in range(2)] if base_tree else [],
        }
    print(f"end:   {_load()}")

    best = lambda rs: min(rs, key=lambda r: r["wall_s"])  # noqa: E731 - the least disturbed process
    for name, runs in results.items():
        new, base = best(runs["new"]), best(runs["base"])
        print(
            f"\n{name}: {new['duration_s']:.2f} s, {new['samples']} samples, {new['channels']} channels "
            f"(best of {args.rounds} processes, each the median of {args.repeats})"
        )
        print(_row("this tree", new))
        print(_row(base_label, base))
        print(
            f"  speed-up (wall, CPU):              {base['wall_s'] / new['wall_s']:.2f}x, "
            f"{base['cpu_s'] / new['cpu_s']:.2f}x"
        )
        rtf = new["duration_s"] / new["wall_s"]
        each = ", ".join(f"{r['duration_s'] / r['wall_s']:.1f}x" for r in runs["new"])
        print(
            f"  target >= 20x real time (wall):   {'met' if rtf >= 20 else 'NOT met'} ({rtf:.1f}x); "
            f"every process of this tree: {each}"
        )

    nb = [r["numba"] for runs in results.values() for r in runs["new"]]
    cached = all(n["misses"] == 0 and n["hits"] > 0 for n in nb)
    where = nb[0]["dir"] + (
        " = NUMBA_CACHE_DIR"
        if os.environ.get("NUMBA_CACHE_DIR")
        else ", no NUMBA_CACHE_DIR: __pycache__ beside the sources"
    )
    print(
        f"\nnumba: in the {len(nb)} fresh processes of this tree the kernels {nb[0]['kernels']} were "
        + (
            f"LOADED from the on-disk cache every time (hits, no compilation; cache {where}): "
            "the warm-up excludes only loading, which a new process pays (see the cold runs)"
            if cached
            else f"COMPILED in some (misses {[n['misses'] for n in nb]}): not cached on disk, so the warm-up "
            "excluded real compilation; the cold runs below include it"
        )
    )
    short = results["6 s sample"]["new"][0]["duration_s"]
    for key, label in (("new", "this tree"), ("base", base_label)):
        for i, c in enumerate(cold[key]):
            print(
                f"cold `baja replay --mode validate` process {i + 1}, {label}: wall {c['process_s']:.2f} s "
                f"(in Python {c['in_process_s']:.2f} s), CPU {c['cpu_s']:.2f} s -> {short / c['process_s']:.1f}x "
                f"real time on the 6 s sample (CPU {short / c['cpu_s']:.1f}x); "
                f"integrator cache hits {c['hits']}, compilations {c['misses']}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
