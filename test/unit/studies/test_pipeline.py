"""The pipelined kernel path (evaluate_chunks: parameter files read once, the runs taken one at a
time by worker threads while the metrics of the previous chunk are computed) gives the records
of evaluate_points (one numba-parallel kernel call) chunk by chunk, in order; the point store
writes one line per point of a chunk."""

import json

from baja_sim.studies.runner import PointStore
from baja_sim.studies.sweep import SweepSpec, evaluate_chunks, evaluate_points


def test_chunks_equal_evaluate_points_in_order():
    spec = SweepSpec("ride", "skyhook", (0.0, 1500.0, 3000.0), (0.2, 0.7), duration_s=1.2)
    pts = spec.points()
    chunks = [pts[0:2], pts[2:5], pts[5:6]]
    got = list(evaluate_chunks(spec, chunks))
    assert [c for c, _ in got] == chunks
    flat = [r for _, recs in got for r in recs]
    ref = evaluate_points(spec, pts)  # one kernel call, parameter files read for this call
    assert len(flat) == len(ref) == 6
    assert flat == ref  # bit-equal records (different chunking, threads, cached parameters)
    assert len({r["weighted_rms_wb"] for r in flat}) == 6  # the points differ


def test_two_kernel_workers_give_the_same_records():
    """Runs taken one at a time by two worker threads at once (GIL released): same records."""
    spec = SweepSpec("ride", "hybrid", (500.0, 2500.0, 4000.0), (0.0, 0.4), duration_s=1.2)
    pts = spec.points()
    chunks = [pts[0:4], pts[4:6]]
    got = [r for _, recs in evaluate_chunks(spec, chunks, workers=2) for r in recs]
    assert got == evaluate_points(spec, pts)


def test_handling_chunks_keep_traces_like_evaluate_points():
    spec = SweepSpec("single_lane_change", "skyhook", (0.0, 8000.0), (0.5,))
    pts = spec.points()
    ((c0, recs),) = list(evaluate_chunks(spec, [pts]))
    ref = evaluate_points(spec, pts)
    assert c0 == pts and "trace" in recs[0]
    for a, b in zip(recs, ref):
        ta, tb = a.pop("trace"), b.pop("trace")
        assert a == b
        assert all((ta[k] == tb[k]).all() for k in tb)


def test_store_add_many_appends_one_line_per_point(tmp_path):
    st = PointStore(tmp_path)
    st.add_many([("k1", {"x": 1.0}), ("k2", {"x": 2.0, "wheel_rms": [1, 2, 3, 4]})])
    st.add("k3", {"x": 3.0})
    lines = (tmp_path / "points.jsonl").read_text().splitlines()
    assert [json.loads(s)["key"] for s in lines] == ["k1", "k2", "k3"]
    assert PointStore(tmp_path).records["k2"]["wheel_rms"] == [1, 2, 3, 4]
