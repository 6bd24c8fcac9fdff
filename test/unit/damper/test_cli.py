import json

import numpy as np
import pytest

from baja_control.damper import io
from baja_sim.cli.main import main
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import SYNTHETIC_LABEL, ReferenceDamper

KEYS = {"model", "development_signal", "test_signal", "rms_n", "nrms_pct", "seed_nrms_pct"}


def _run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr().out
    return rc, out


@pytest.fixture(scope="module")
def csv_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("damper")
    damper = ReferenceDamper(seed=7)
    files = {}
    for name, sig in (("dev", "random1"), ("test", "random2")):
        t, x, v = excitation.random_displacement(sig, 3.0)
        r = damper.run(t, x, v, 1.0)
        files[name] = d / f"{name}_1A.csv"
        io.write_csv(files[name], r.time_s, r.displacement_m, r.current_a, r.force_n, comment=SYNTHETIC_LABEL)
        # multi-current file for the current-dependent models
        parts = [damper.run(t, x, v, i) for i in (0.0, 0.5, 1.25)]
        tt = np.concatenate([p.time_s + k * (t[-1] + t[1]) for k, p in enumerate(parts)])
        files[name + "_multi"] = d / f"{name}_multi.csv"
        io.write_csv(
            files[name + "_multi"],
            tt,
            np.concatenate([p.displacement_m for p in parts]),
            np.concatenate([p.current_a for p in parts]),
            np.concatenate([p.force_n for p in parts]),
            comment=SYNTHETIC_LABEL,
        )
    return files


def test_table_quick_json(capsys, tmp_path):
    rc, out = _run(capsys, "damper", "table", "--quick", "--json", "--out", str(tmp_path))
    saved = sorted(tmp_path.glob("*.csv"))
    assert any(p.name == "random1_1.75A.csv" for p in saved)
    assert saved[0].read_text().startswith("# SYNTHETIC")
    assert rc == 0
    rows = json.loads(out)
    assert all(set(r) == KEYS for r in rows)
    by = {(r["model"], r["development_signal"], r["test_signal"]): r for r in rows}
    for key in [
        ("bouc_wen", "random1", "random2"),
        ("polynomial_split", "random1", "random1"),
        ("lms_measured", "sinusoid", "sinusoid"),
        ("lms_calculated", "sinusoid", "sinusoid"),
        ("kwok_0a", "random1", "random1"),
        ("tanh", "random1", "random2"),
    ]:
        assert key in by, key
    assert by[("bouc_wen", "random1", "random2")]["seed_nrms_pct"] == 10.67
    assert by[("tanh", "random1", "random2")]["seed_nrms_pct"] is None
    # the seed's orderings hold on our synthetic data too
    assert by[("lms_measured", "sinusoid", "sinusoid")]["rms_n"] < by[("bls", "sinusoid", "sinusoid")]["rms_n"]
    assert by[("lms_calculated", "sinusoid", "sinusoid")]["rms_n"] > by[("bls", "sinusoid", "sinusoid")]["rms_n"]
    assert by[("modified_bingham", "sinusoid", "sinusoid")]["rms_n"] < by[("bingham", "sinusoid", "sinusoid")]["rms_n"]
    for r in rows:
        assert r["nrms_pct"] > 0 and np.isfinite(r["rms_n"])
    # the seed's own presets on the synthetic data (development_signal 'seed')
    seed_rows = [r for r in rows if r["development_signal"] == "seed"]
    assert {r["model"] for r in seed_rows} >= {"polynomial_split[table_3_14]", "bls[table_3_16]"}


@pytest.mark.parametrize("model", ["bingham", "modified_bingham", "kwok", "bouc_wen"])
def test_fit_per_level_model_with_test_file(capsys, csv_files, model):
    rc, out = _run(
        capsys,
        "damper",
        "fit",
        "--model",
        model,
        "--data",
        str(csv_files["dev"]),
        "--test",
        str(csv_files["test"]),
        "--json",
    )
    assert rc == 0
    d = json.loads(out)
    assert {"model", "parameters", "rms_n", "nrms_pct", "test_rms_n", "test_nrms_pct"} <= set(d)
    assert d["model"] == model and d["rms_n"] > 0 and d["test_nrms_pct"] < 30
    opt = d["optimiser"]
    assert set(opt) == {
        "method",
        "converged",
        "iterations",
        "evaluations",
        "message",
        "n_starts",
        "best_nrms_pct",
        "worst_nrms_pct",
        "seed",
    }
    assert opt["converged"] and opt["best_nrms_pct"] == pytest.approx(d["nrms_pct"], rel=1e-6)
    assert opt["worst_nrms_pct"] >= opt["best_nrms_pct"]
    assert d["time_base"]["sample_rate_hz"] == pytest.approx(500.0, rel=1e-9)


def test_fit_bouc_wen_reports_its_starts_and_seed(capsys, csv_files):
    rc, out = _run(
        capsys, "damper", "fit", "--model", "bouc_wen", "--data", str(csv_files["dev"]), "--seed", "5", "--json"
    )
    opt = json.loads(out)["optimiser"]
    assert rc == 0 and opt["n_starts"] == 4 and opt["seed"] == 5 and opt["iterations"] > 0


@pytest.mark.parametrize("model", ["tanh", "polynomial", "polynomial_split", "bls"])
def test_fit_current_dependent_model(capsys, csv_files, model):
    rc, out = _run(
        capsys,
        "damper",
        "fit",
        "--model",
        model,
        "--data",
        str(csv_files["dev_multi"]),
        "--test",
        str(csv_files["test_multi"]),
        "--json",
    )
    assert rc == 0
    d = json.loads(out)
    assert d["nrms_pct"] < 25 and "test_rms_n" in d


def test_fit_rejects_single_current_for_current_dependent(capsys, csv_files):
    rc = main(["damper", "fit", "--model", "bls", "--data", str(csv_files["dev"])])
    err = capsys.readouterr().err
    assert rc == 2 and "single current level" in err


def test_inverse_json(capsys):
    rc, out = _run(
        capsys, "damper", "inverse", "--velocity-mps", "0.12", "--force-n", "600", "--acceleration-mps2", "1", "--json"
    )
    d = json.loads(out)
    from baja_control.damper.presets import seed_polynomial_model

    m = seed_polynomial_model()
    assert rc == 0 and 0.0 < d["current_a"] < 2.0
    assert d["deliverable_force_n"] == pytest.approx(600.0)
    assert float(m.force(0.12, d["current_a"], 1.0)) == pytest.approx(600.0)
    rc, out = _run(
        capsys, "damper", "inverse", "--velocity-mps", "0.12", "--force-n", "5000", "--acceleration-mps2", "1", "--json"
    )
    d = json.loads(out)
    assert d["current_a"] == 2.0 and d["clamped"] and d["deliverable_force_n"] < 5000


def test_plot_writes_pngs(capsys, tmp_path):
    rc, out = _run(capsys, "damper", "plot", "--out", str(tmp_path), "--quick", "--json")
    files = json.loads(out)["files"]
    assert rc == 0 and len(files) == 2
    for f in files:
        assert open(f, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
