"""Benchmark: reading a bag's sensor samples (``load_measured``), the vectorised decoder against its plain twin.

On the shipped sample (6 s, 3005 messages) and on a longer drive made the same way
(``--seconds``, written as CSV and imported in a temporary directory): the raw messages
of the sensor topics as the one reader gives them (rosbags, after the integrity check:
baja_sim.bag.measured.read_raw), and ``load_measured`` with the vectorised decoding of
fixed-layout messages (``fast=True``, baja_sim.bag.fixed_layout) and with one rosbags
deserialisation per message (``fast=False``). The vectorised decoder is kept because it
is more than twice as fast; test/unit/bag/test_measured.py holds the two equal.

Figures are medians of process CPU time over ``--repeats`` interleaved runs after one
warm-up each; the ratio plain/fast is the speed-up (measured in the same run).

    .venv/bin/python bench/bench_bag_read.py [--repeats 7] [--seconds 120]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
SAMPLE = REPO / "bags" / "samples" / "synthetic_bump"
TOPICS = ["/sensors/suspension", "/sensors/accelerometers", "/imu/data", "/gyro/data", "/sensors/extra"]


def long_bag(tmp: Path, duration_s: float) -> Path:
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import import_csv
    from baja_sim.bag.make_samples import perturbed_vehicle, synthetic_channels, write_csv

    map_path = REPO / "config" / "channels" / "seed_edaq.yaml"
    t, ch = synthetic_channels(perturbed_vehicle(), noisy=False, duration_s=duration_s)
    write_csv(tmp / "long.csv", t, ch, load_channel_map(map_path), ["SYNTHETIC benchmark drive"])
    import_csv(tmp / "long.csv", map_path, tmp / "long", road="bump")
    return tmp / "long"


def cpu_medians(variants: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Median process CPU time [s] of each variant, the variants interleaved (order alternating)."""
    for fn in variants.values():
        fn()  # warm-up: imports, caches
    times: dict[str, list[float]] = {k: [] for k in variants}
    names = list(variants)
    for r in range(repeats):
        for name in names if r % 2 else names[::-1]:
            t0 = time.process_time()
            variants[name]()
            times[name].append(time.process_time() - t0)
    return {k: sorted(v)[len(v) // 2] for k, v in times.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--seconds", type=float, default=120.0, help="duration of the long drive [s]")
    args = parser.parse_args(argv)
    from baja_sim.bag.measured import load_measured, read_raw

    with tempfile.TemporaryDirectory(prefix="baja-bench-bag-read-") as tmp:
        for label, bag in (("sample 6 s", SAMPLE), (f"drive {args.seconds:g} s", long_bag(Path(tmp), args.seconds))):
            cpu = cpu_medians(
                {
                    "read": lambda bag=bag: read_raw(bag, TOPICS),
                    "vectorised": lambda bag=bag: load_measured(bag, fast=True),
                    "per-message": lambda bag=bag: load_measured(bag, fast=False),
                },
                args.repeats,
            )
            print(
                f"{label}: read {cpu['read'] * 1e3:.1f} ms; load_measured vectorised "
                f"{cpu['vectorised'] * 1e3:.1f} ms, per-message {cpu['per-message'] * 1e3:.1f} ms "
                f"(per-message/vectorised {cpu['per-message'] / cpu['vectorised']:.2f})"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
