"""Resume: finished points are skipped (counted calls), an interrupted record line is redone,
results do not depend on the chunking."""

import json

from baja_sim.studies.runner import PointStore, record_key, run_sweep
from baja_sim.studies.sweep import SweepSpec


class Counting:
    def __init__(self):
        self.points = []

    def __call__(self, spec, points):
        self.points += list(points)
        return [
            {
                "weighted_rms_wb": p.gain + 10 * p.c_fac,
                "control": p.control,
                "gain_nspm": p.gain,
                "c_fac": p.c_fac,
                "bias": p.bias,
                "damper": p.damper,
                "wheel_rms": [1.0, 2.0, 3.0, 4.0],
            }
            for p in points
        ]


def test_resume_skips_finished_points(tmp_path):
    small = SweepSpec("ride", "skyhook", (0.0, 1.0), (0.0,))
    full = SweepSpec("ride", "skyhook", (0.0, 1.0, 2.0), (0.0, 0.5))
    ev = Counting()
    run_sweep(small, tmp_path, evaluator=ev, progress=False, batch_size=1)
    assert len(ev.points) == 2
    ev2 = Counting()
    recs = run_sweep(full, tmp_path, evaluator=ev2, progress=False, batch_size=4)
    assert len(ev2.points) == 4  # 6 grid points, 2 already done
    assert {(p.gain, p.c_fac) for p in ev2.points} == {(2.0, 0.0), (0.0, 0.5), (1.0, 0.5), (2.0, 0.5)}
    assert [r["weighted_rms_wb"] for r in recs] == [0.0, 1.0, 2.0, 5.0, 6.0, 7.0]
    ev3 = Counting()
    run_sweep(full, tmp_path, evaluator=ev3, progress=False)
    assert ev3.points == []
    header = (tmp_path / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["control", "gain_nspm", "c_fac", "bias", "damper"] and "wheel_rms_RR" in header


def test_cut_record_line_is_redone(tmp_path):
    spec = SweepSpec("ride", "skyhook", (0.0, 1.0), (0.0,))
    run_sweep(spec, tmp_path, evaluator=Counting(), progress=False)
    lines = (tmp_path / "points.jsonl").read_text().splitlines()
    (tmp_path / "points.jsonl").write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2])
    ev = Counting()
    run_sweep(spec, tmp_path, evaluator=ev, progress=False)
    assert [p.gain for p in ev.points] == [1.0]


def test_other_scenario_settings_are_not_reused(tmp_path):
    a = SweepSpec("ride", "skyhook", (0.0,), (0.0,), duration_s=20.0)
    b = SweepSpec("ride", "skyhook", (0.0,), (0.0,), duration_s=10.0)
    run_sweep(a, tmp_path, evaluator=Counting(), progress=False)
    ev = Counting()
    run_sweep(b, tmp_path, evaluator=ev, progress=False, force=True)  # another sweep: replaced only when asked
    assert len(ev.points) == 1
    assert record_key(a, a.points()[0]) != record_key(b, b.points()[0])


def test_deterministic_and_chunking_independent(tmp_path):
    spec = SweepSpec("ride", "hybrid", (0.0, 2000.0), (0.2, 0.6), bias=0.5, duration_s=1.2)
    r1 = run_sweep(spec, tmp_path / "a", progress=False, batch_size=4)
    r2 = run_sweep(spec, tmp_path / "b", progress=False, batch_size=1)
    assert [r["weighted_rms_wb"] for r in r1] == [r["weighted_rms_wb"] for r in r2]
    assert len(PointStore(tmp_path / "a").records) == 4
    assert json.loads((tmp_path / "a" / "sweep.json").read_text())[3]["bias"] == 0.5


def test_records_of_an_earlier_release_with_the_gain_key_are_resumed(tmp_path):
    # earlier sweeps wrote the gain as "gain"; it is read back as "gain_nspm", nothing recomputed
    spec = SweepSpec("ride", "skyhook", (0.0, 1.0), (0.0,))
    run_sweep(spec, tmp_path, evaluator=Counting(), progress=False)
    old = []
    for line in (tmp_path / "points.jsonl").read_text().splitlines():
        rec = json.loads(line)
        rec["gain"] = rec.pop("gain_nspm")
        old.append(json.dumps(rec))
    (tmp_path / "points.jsonl").write_text("\n".join(old) + "\n")
    ev = Counting()
    recs = run_sweep(spec, tmp_path, evaluator=ev, progress=False)
    assert ev.points == []
    assert [r["gain_nspm"] for r in recs] == [0.0, 1.0] and all("gain" not in r for r in recs)
