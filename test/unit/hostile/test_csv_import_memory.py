"""The CSV import streams: its peak memory does not grow with the number of rows."""

from __future__ import annotations

import tracemalloc

import yaml

from baja_sim.bag.importer import import_csv


def _map(path):
    body = {
        "name": "speed_only",
        "sample_rate_hz": 100.0,
        "time": {"column": "t", "unit": "s"},
        "columns": [
            {"column": "v", "channel": "vbox_speed", "unit": "km/h"},
            {"column": "h", "channel": "body_height", "unit": "mm"},
        ],
    }
    path.write_text(yaml.safe_dump({"channel_map": body}))
    return path


def _peak(tmp_path, rows: int) -> int:
    csv = tmp_path / f"r{rows}.csv"
    with csv.open("w") as fh:
        fh.write("t,v,h\n")
        for k in range(rows):
            fh.write(f"{k * 0.01:.2f},{15 + (k % 7) * 0.1:.1f},{380 + k % 11}\n")
    cmap = _map(tmp_path / "m.yaml")
    tracemalloc.start()
    try:
        import_csv(csv, cmap, tmp_path / f"bag{rows}")
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_peak_memory_does_not_grow_with_rows(tmp_path):
    _peak(tmp_path, 100)  # one-time imports and caches (type store, rclpy) out of the measurement
    small, large = _peak(tmp_path, 10_000), _peak(tmp_path, 80_000)
    # a table held whole grows ~8x between the two; a stream stays within its block buffers
    assert large < 1.5 * small + 2_000_000, (small, large)
