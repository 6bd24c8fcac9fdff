"""Benchmark: the CSV importer's header checks against the number of columns, and hostile CSV files.

Part 1 times ``baja_sim.bag.importer._header`` (duplicate names, the channel map's columns, names
neither mapped nor ignored) on headers of n = 500 .. 4000 distinct names (the column bound is
``MAX_COLUMNS``), best of several repeats. The ratio t(4n)/t(n) is about 4 for a linear pass and 16
for a quadratic one (a ``list.count`` per name).

Part 2 runs ``read_csv`` on the hostile files of the importer's tests (a header of 10^5 columns, the
sample with bare-CR line ends) and on the shipped sample CSV, the baseline measured in the same run:
each hostile file is refused in a time of the order of reading the sample.

    .venv/bin/python bench/bench_csv_header.py [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
SAMPLE_CSV = REPO / "bags" / "samples" / "synthetic_bump.csv"
SEED_MAP = REPO / "config" / "channels" / "seed_edaq.yaml"


def _best(fn, repeats: int = 5) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def header_times(cmap) -> dict[int, float]:
    from baja_control.errors import DataError
    from baja_sim.bag.importer import _header

    sample = [h.strip() for h in SAMPLE_CSV.read_text().splitlines()[0].split(",")]
    out = {}
    for n in (500, 1000, 2000, 4000):
        names = sample + [f"extra_{k}" for k in range(n - len(sample))]

        def run(names=names):
            try:
                _header(Path("bench.csv"), iter([(1, names)]), cmap)
            except DataError:
                pass  # the unknown names are refused after every check has run

        out[n] = _best(run)
    return out


def hostile_times(cmap) -> dict[str, float]:
    from baja_control.errors import DataError
    from baja_sim.bag.importer import read_csv

    lines = [ln for ln in SAMPLE_CSV.read_text().splitlines() if ln and not ln.startswith("#")]
    with tempfile.TemporaryDirectory() as d:
        wide = Path(d) / "wide.csv"
        n = 100_000
        wide.write_text(",".join(f"c{k}" for k in range(n)) + "\n" + ",".join("0" for _ in range(n)) + "\n")
        cr = Path(d) / "cr.csv"
        cr.write_text("\r".join(lines * 3) + "\r")

        def refused(path):
            try:
                read_csv(path, cmap)
            except DataError:
                return
            raise SystemExit(f"{path.name} was not refused")

        return {
            "sample_csv_read_s": _best(lambda: read_csv(SAMPLE_CSV, cmap), 3),
            "wide_1e5_columns_s": _best(lambda: refused(wide), 3),
            "bare_cr_s": _best(lambda: refused(cr), 3),
        }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    from baja_sim.bag.channel_map import load_channel_map

    cmap = load_channel_map(SEED_MAP)
    times = header_times(cmap)
    result = {
        "header_check_s": {str(n): t for n, t in times.items()},
        "ratio_4000_over_1000": times[4000] / times[1000],
        **hostile_times(cmap),
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for n, t in times.items():
            print(f"header of {n:5d} columns: {t * 1e3:8.3f} ms")
        print(f"t(4000)/t(1000) = {result['ratio_4000_over_1000']:.1f} (linear ~4, quadratic ~16)")
        for k in ("sample_csv_read_s", "wide_1e5_columns_s", "bare_cr_s"):
            print(f"{k}: {result[k]:.3f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
