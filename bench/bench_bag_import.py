"""Benchmark: ``baja bag import`` of a long CSV (default 10^6 rows): wall time and peak memory.

Writes a CSV in the seed's eDAQ layout (config/channels/seed_edaq.yaml: 34 columns,
the shipped sample's rows repeated, time continuing at 100 Hz) in a temporary
directory, then runs the import as a fresh ``baja bag import`` process and samples
its resident set size (psutil, every 50 ms; the figure is the peak). Reports rows,
wall time, rows/s, peak RSS, bag size, and whether the bag is whole (metadata.yaml
written, message counts = 5 x rows).

Baseline measured in the same run: the time of a process that only parses and
checks the same CSV (baja_sim.bag.importer.iter_csv, nothing written), so the
ratio import / parse says what writing the bag costs on this machine. With
``--baseline-tree DIR`` (e.g. ``git archive HEAD~1 | tar -x -C /tmp/base``) the same import is
run on that tree's code too, alternating with this tree's, and the ratio this/baseline is shown.

    .venv/bin/python bench/bench_bag_import.py [--rows 1000000] [--keep DIR] [--baseline-tree DIR]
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
sys.path.insert(0, str(REPO))  # this tree first (the bag tools are imported in process too)
SAMPLE_CSV = REPO / "bags" / "samples" / "synthetic_bump.csv"
SEED_MAP = REPO / "config" / "channels" / "seed_edaq.yaml"


LAST_CPU_S = [0.0]  # CPU time of the last run() [s]


def write_csv(path: Path, rows: int) -> None:
    lines = [ln for ln in SAMPLE_CSV.read_text().splitlines() if ln and not ln.startswith("#")]
    header, data = lines[0], [ln.split(",", 1)[1] for ln in lines[1:]]
    with path.open("w") as fh:
        fh.write(header + "\n")
        for k in range(rows):
            fh.write(f"{k / 100:.2f},{data[k % len(data)]}\n")


def run(cmd: list[str], tree: Path = REPO) -> tuple[float, int, int]:
    """(wall time [s], peak RSS [bytes], exit code) of a subprocess running ``tree``'s code; its
    CPU time (user + system) [s] goes to ``LAST_CPU_S`` (less disturbed by a busy machine)."""
    import resource

    import psutil

    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)

    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    ps = psutil.Process(proc.pid)
    peak = 0
    while proc.poll() is None:
        try:
            peak = max(peak, ps.memory_info().rss)
        except psutil.Error:
            pass
        time.sleep(0.05)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    LAST_CPU_S[0] = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
    err = proc.stderr.read().decode()
    if proc.returncode != 0:
        print(err[-2000:], file=sys.stderr)
    return wall, peak, proc.returncode


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--keep", default=None, help="directory for the CSV and the bag (default: a temporary one)")
    ap.add_argument("--baseline-tree", type=Path, default=None, help="a checkout whose import is the baseline")
    args = ap.parse_args(argv)
    tmp = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="bench_bag_import_"))
    tmp.mkdir(parents=True, exist_ok=True)
    csv, bag = tmp / "long.csv", tmp / "long_bag"
    write_csv(csv, args.rows)
    parse = [
        sys.executable,
        "-c",
        (
            "import sys; from baja_sim.bag.channel_map import load_channel_map; "
            "from baja_sim.bag.importer import iter_csv; "
            f"print(sum(len(b) for b in iter_csv({str(csv)!r}, load_channel_map({str(SEED_MAP)!r}))))"
        ),
    ]
    t_parse, rss_parse, _ = run(parse)
    imp = [
        sys.executable,
        "-m",
        "baja_sim.cli.main",
        "bag",
        "import",
        str(csv),
        "--channels",
        str(SEED_MAP),
        "--out",
        str(bag),
        "--json",
    ]
    base = None
    if args.baseline_tree is not None:  # baseline first, then this tree: both see the same page cache
        base_bag = tmp / "baseline_bag"
        t_base, rss_base, _ = run([*imp[:-2], str(base_bag), "--json"], tree=args.baseline_tree.resolve())
        base = {
            "baseline_import_wall_s": round(t_base, 2),
            "baseline_import_cpu_s": round(LAST_CPU_S[0], 2),
            "baseline_import_peak_rss_mb": round(rss_base / 1e6, 1),
        }
    t_imp, rss_imp, code = run(imp)
    cpu_imp = LAST_CPU_S[0]
    if base is not None:
        base["import_over_baseline_wall"] = round(t_imp / base["baseline_import_wall_s"], 2)
        base["import_over_baseline_cpu"] = round(cpu_imp / base["baseline_import_cpu_s"], 2)
    whole = (bag / "metadata.yaml").is_file()
    counts = None
    if whole:
        from baja_sim.bag.reader import topic_summary

        counts = {t: v["count"] for t, v in topic_summary(bag).items()}
    size = sum(f.stat().st_size for f in bag.rglob("*") if f.is_file()) if bag.exists() else 0
    print(
        json.dumps(
            {
                "rows": args.rows,
                "csv_mb": csv.stat().st_size / 1e6,
                "exit_code": code,
                "import_wall_s": round(t_imp, 2),
                "import_cpu_s": round(cpu_imp, 2),
                "import_rows_per_s": round(args.rows / t_imp),
                "import_peak_rss_mb": round(rss_imp / 1e6, 1),
                "parse_only_wall_s": round(t_parse, 2),
                "parse_only_peak_rss_mb": round(rss_parse / 1e6, 1),
                "import_over_parse": round(t_imp / t_parse, 2),
                "bag_mb": round(size / 1e6, 1),
                "bag_whole": whole,
                "counts_ok": counts is not None and all(c == args.rows for c in counts.values()) and len(counts) == 5,
                **(base or {}),
            },
            indent=2,
        )
    )
    if not args.keep:
        import shutil

        shutil.rmtree(tmp)
    return 0 if code == 0 and whole else 1


if __name__ == "__main__":
    raise SystemExit(main())
