"""Run a sweep into a directory, resumably.

Layout of ``out_dir``:

- ``points.jsonl``: one JSON record per finished point, appended (and flushed) as each
  chunk finishes; a restarted sweep reads it and skips every point whose key is there;
- ``traces/<n>.npz``: compact time traces of handling points (for Fig. 5-18 to 5-22);
- ``sweep.csv`` / ``sweep.json``: the requested grid's records, written at the end
  (atomically);
- ``sweep.spec.json``: the sweep the directory holds (its settings and point keys).

A directory is resumed when the requested grid contains every point of the sweep there
(the same grid, or one extended with more gains or factors: its CSV keeps every row). A
grid that would drop points of the sweep there is refused, naming what differs, unless
``force`` (then sweep.csv / sweep.json are replaced; points.jsonl keeps every record). A
non-empty directory that holds no sweep is refused unless ``force``; nothing is deleted.

Chunks of ``batch_size`` points run either in this process (``executor='local'``: the
numba kernel uses both cores while the previous chunk's metrics are computed, see
:func:`baja_sim.studies.sweep.evaluate_chunks`; Python-path points go to a process pool) or on Dask
(``executor='dask'``: one task per chunk on a distributed cluster; a LocalCluster on
127.0.0.1 unless a scheduler address is given). Results do not depend on the executor or
the chunking: every point is deterministic for the spec (road seed, sensor seed).
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import io
import json
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import ConfigError, DataError, brief
from baja_sim.api import SweepSpec
from baja_sim.studies.grid import SweepPoint
from baja_sim.studies.sweep import evaluate_chunks, evaluate_points, uses_kernel

CORNERS = ("FL", "FR", "RL", "RR")
LEADING = ("control", "gain_nspm", "c_fac", "bias", "damper")

Evaluator = Callable[[SweepSpec, Sequence[SweepPoint]], list[dict]]


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.bool_,)):
        return bool(v)
    return v


def scenario_tag(spec: SweepSpec) -> str:
    """Hash of the settings that are not per point (road, speed, duration, seed, files)."""
    return hashlib.sha1(json.dumps(spec.scenario_key(), sort_keys=True).encode()).hexdigest()[:12]


def record_key(spec: SweepSpec, point: SweepPoint) -> str:
    return f"{scenario_tag(spec)}|{point.key()}"


class PointStore:
    """Append-only record file with the keys of finished points."""

    def __init__(self, out_dir: Path) -> None:
        self.dir = Path(out_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.path = self.dir / "points.jsonl"
        self.records: dict[str, dict] = {}
        if self.path.exists():
            with open(self.path) as f:
                for n, line in enumerate(f, 1):
                    line = line.strip()
                    if not line:
                        continue
                    try:
                        rec = json.loads(line)
                    except json.JSONDecodeError:  # a line cut by an interrupt: redo that point
                        print(f"sweep: {self.path}:{n}: incomplete record ignored", file=sys.stderr)
                        continue
                    if not (isinstance(rec, dict) and isinstance(rec.get("key"), str)):
                        raise ConfigError(
                            f"sweep: {self.path}:{n}: {brief(rec)} is not a sweep's point record; expected "
                            'an object with its "key" (this is not a sweep directory: use another --out)'
                        )
                    if "gain" in rec and "gain_nspm" not in rec:  # a record of an earlier release
                        rec["gain_nspm"] = rec.pop("gain")
                    self.records[rec["key"]] = rec

    def add(self, key: str, rec: dict) -> None:
        self.add_many([(key, rec)])

    def add_many(self, items: Sequence[tuple[str, dict]]) -> None:
        """Append the records of a chunk, then flush and fsync once (not once per point)."""
        lines = []
        for key, rec in items:
            trace = rec.pop("trace", None)
            if trace is not None:
                tdir = self.dir / "traces"
                tdir.mkdir(exist_ok=True)
                name = hashlib.sha1(key.encode()).hexdigest()[:16] + ".npz"
                np.savez_compressed(tdir / name, **trace)
                rec["trace_file"] = f"traces/{name}"
            lines.append({"key": key, **_jsonable(rec)})
        with open(self.path, "a") as f:
            f.write("".join(json.dumps(r) + "\n" for r in lines))
            f.flush()
            os.fsync(f.fileno())
        for r in lines:
            self.records[r["key"]] = r


SPEC_FILE = "sweep.spec.json"


def _axis(values: Sequence[float]) -> str:
    v = sorted(values)
    return f"{len(v)} value{'s' * (len(v) != 1)} {v[0]:g}..{v[-1]:g}" if v else "none"


def _differences(old: dict, new: dict) -> list[str]:
    out = []
    for name in sorted(set(old) | set(new)):
        a, b = old.get(name), new.get(name)
        if name in ("gains", "c_facs"):
            if sorted(a or []) != sorted(b or []):
                out.append(f"{name}: {_axis(a or [])} there, {_axis(b or [])} asked")
        elif a != b:
            out.append(f"{name}: {a!r} there, {b!r} asked")
    return out


def check_out_dir(spec: SweepSpec, out_dir: Path, keys: Sequence[str], force: bool = False) -> None:
    """Refuse ``out_dir`` when the requested grid would replace another sweep's results
    (see the module docstring); ConfigError saying what differs."""
    if not out_dir.exists():
        return
    if not out_dir.is_dir():
        raise ConfigError(f"sweep: --out '{out_dir}' is a file; expected a directory")
    names = set(os.listdir(out_dir))
    spec_path, json_path = out_dir / SPEC_FILE, out_dir / "sweep.json"
    old_spec: dict | None = None
    if spec_path.is_file():
        try:
            held = json.loads(spec_path.read_text(encoding="utf-8"))
            old_keys, old_spec = set(held["keys"]), dict(held["spec"])
        except (OSError, ValueError, KeyError, TypeError):
            raise ConfigError(
                f"sweep: {spec_path} is unreadable; expected the record of the sweep there (use another --out)"
            ) from None
    elif json_path.is_file():  # a sweep written before sweep.spec.json existed
        found: set[str] | None
        try:
            found = {r["key"] for r in json.loads(json_path.read_text(encoding="utf-8"))}
        except (OSError, ValueError, KeyError, TypeError):
            found = None
        if found is None and not force:
            raise ConfigError(
                f"sweep: --out '{out_dir}' holds a sweep.json that is not a sweep's "
                "(not a sweep directory); expected another --out, or --force to replace it"
            )
        old_keys = found or set()
    elif names - {"points.jsonl", "traces"} and not force:
        raise ConfigError(
            f"sweep: --out '{out_dir}' is not empty and is not a sweep directory (it holds "
            f"{sorted(names)[:5]}); expected a new or a sweep directory, or --force "
            "(files are added beside yours; sweep.csv / sweep.json are replaced)"
        )
    else:
        return  # empty, an interrupted sweep (points only), or forced
    missing = old_keys - set(keys)
    if missing and not force:
        what = (_differences(old_spec, _spec_dict(spec)) if old_spec is not None else []) or [
            f"{len(missing)} of its {len(old_keys)} points are not in the requested grid"
        ]
        raise ConfigError(
            f"sweep: --out '{out_dir}' holds another sweep ({'; '.join(what)}); expected the same "
            "grid (resume) or one containing it; use another --out, or --force to replace its "
            "sweep.csv / sweep.json"
        )


def _spec_dict(spec: SweepSpec) -> dict:
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in dataclasses.asdict(spec).items()}


def _write_atomic(path: Path, text: str) -> None:
    from baja_control.atomic import write_text_atomic

    write_text_atomic(path, text, force=True)  # the sweep's own files (checked before the run)


def _chunks(items: list, n: int) -> list[list]:
    return [items[i : i + n] for i in range(0, len(items), n)]


def _progress(total: int, initial: int, enabled: bool):
    """The sweep's progress over its grid points (:func:`baja_sim.progress.progress_bar`)."""
    from baja_sim.progress import progress_bar

    return progress_bar(total, "sweep", "pt", enabled=enabled, initial=initial)


def run_sweep(
    spec: SweepSpec,
    out_dir: str | os.PathLike,
    executor: str = "local",
    batch_size: int | None = None,
    workers: int = 2,
    scheduler: str | None = None,
    progress: bool = True,
    evaluator: Evaluator | None = None,
    force: bool = False,
) -> list[dict]:
    """Run the missing points of ``spec`` into ``out_dir``; returns the grid's records in
    grid order (c_fac outer, gain inner) and writes sweep.csv / sweep.json. Another sweep
    in ``out_dir`` is refused unless ``force`` (:func:`check_out_dir`)."""
    if executor not in ("local", "dask"):
        raise ConfigError(f"sweep: executor = {executor!r}; expected 'local' or 'dask'")
    pipelined = evaluator is None and uses_kernel(spec)  # evaluate_chunks: files read once, metrics beside the kernel
    evaluator = evaluator or evaluate_points
    points = spec.points()
    keys = [record_key(spec, p) for p in points]
    check_out_dir(spec, Path(out_dir), keys, force)
    store = PointStore(Path(out_dir))
    _write_atomic(Path(out_dir) / SPEC_FILE, json.dumps({"spec": _spec_dict(spec), "keys": keys}, indent=1))
    todo = [p for p, k in zip(points, keys) if k not in store.records]
    bs = batch_size or (16 if uses_kernel(spec) else 1)
    chunks = _chunks(todo, bs)
    bar = _progress(len(points), len(points) - len(todo), progress)

    def done(chunk: Sequence[SweepPoint], recs: list[dict]) -> None:
        if len(recs) != len(chunk):
            raise DataError(f"sweep: evaluator returned {len(recs)} records for {len(chunk)} points")
        store.add_many([(record_key(spec, p), r) for p, r in zip(chunk, recs)])
        if bar is not None:
            bar.update(len(chunk))

    try:
        if not chunks:
            pass
        elif executor == "dask":
            _run_dask(spec, chunks, done, workers, scheduler, evaluator)
        elif pipelined:
            for c, recs in evaluate_chunks(spec, chunks):
                done(c, recs)
        elif uses_kernel(spec) or workers <= 1 or len(chunks) == 1:
            for c in chunks:
                done(c, evaluator(spec, c))
        else:
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(max_workers=workers) as pool:
                for c, recs in zip(chunks, pool.map(evaluator, [spec] * len(chunks), chunks)):
                    done(c, recs)
    finally:
        if bar is not None:
            bar.close()
    records = [store.records[k] for k in keys]
    write_outputs(records, Path(out_dir))
    return records


def _run_dask(spec, chunks, done, workers, scheduler, evaluator) -> None:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError as exc:
        raise ConfigError(
            "sweep: --executor dask needs 'dask' and 'distributed' (pip install dask distributed)"
        ) from exc
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        )
        client = Client(cluster)
    try:
        futs = {client.submit(evaluator, spec, c, pure=False): c for c in chunks}
        for fut in as_completed(list(futs)):
            done(futs[fut], fut.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def flatten(rec: dict) -> dict:
    """Lists of 4 become ``<key>_FL`` ... columns; other lists are JSON strings."""
    out: dict[str, Any] = {}
    for k, v in rec.items():
        if isinstance(v, list) and len(v) == 4 and all(isinstance(x, (int, float, bool)) or x is None for x in v):
            for c, x in zip(CORNERS, v):
                out[f"{k}_{c}"] = x
        elif isinstance(v, (list, dict)):
            out[k] = json.dumps(v)
        else:
            out[k] = v
    return out


def write_outputs(records: list[dict], out_dir: Path) -> tuple[Path, Path]:
    rows = [flatten({k: v for k, v in r.items() if k != "key"}) for r in records]
    cols: list[str] = list(LEADING)
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    csv_path = out_dir / "sweep.csv"
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=cols)
    w.writeheader()
    for r in rows:
        w.writerow(r)
    _write_atomic(csv_path, buf.getvalue())
    json_path = out_dir / "sweep.json"
    _write_atomic(json_path, json.dumps(records, indent=1))
    return csv_path, json_path


def load_trace(out_dir: str | os.PathLike, rec: dict) -> dict[str, np.ndarray] | None:
    f = rec.get("trace_file")
    if not f:
        return None
    with np.load(Path(out_dir) / f) as z:
        return {k: z[k] for k in z.files}


def grid_table(records: Iterable[dict], metric: str, corner: int | None = None):
    """(c_facs, gains, Z[c_fac, gain]) of a metric (a corner of a 4-list with ``corner``)."""
    recs = list(records)
    cf = sorted({r["c_fac"] for r in recs})
    gs = sorted({r["gain_nspm"] for r in recs})
    Z = np.full((len(cf), len(gs)), np.nan)
    for r in recs:
        v = r[metric]
        if corner is not None:
            v = v[corner]
        Z[cf.index(r["c_fac"]), gs.index(r["gain_nspm"])] = float(v)
    return np.array(cf), np.array(gs), Z
