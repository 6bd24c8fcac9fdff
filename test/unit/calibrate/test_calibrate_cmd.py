"""``baja calibrate``: one-line errors for bad files, the fragment loads over the base file,
and nothing existing is overwritten without --force."""

import json

import pytest

from baja_control.params import load_params_files
from baja_sim.calibrate import DEFAULT_VEHICLE
from baja_sim.cli.main import main
from baja_sim.vehicle_params import VehicleParams

PARAMS = """parameters:
  - {key: mass.unsprung_mass_front_kg, lo: 8.0, hi: 16.0, source: "test range"}
  - {key: "hard_points_rear.mr_arm_m[1]", lo: 0.24, hi: 0.32, source: "test range"}
"""
TARGETS = """targets:
  - {name: mass, experiment: static, metric: total_mass_kg, value: 302.0, sigma: 1.0, unit: kg, source: "test"}
  - {name: droop, experiment: static, metric: rear_mr_droop_m, value: 0.025, sigma: 0.001, unit: m, source: "test"}
"""


@pytest.fixture
def files(tmp_path):
    p, t = tmp_path / "p.yaml", tmp_path / "t.yaml"
    p.write_text(PARAMS)
    t.write_text(TARGETS)
    return tmp_path, p, t


def _run(argv, capsys):
    code = main(["calibrate", *argv])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_writes_a_fragment_that_loads_over_the_base(files, capsys):
    d, p, t = files
    out = d / "fit.yaml"
    code, stdout, _ = _run(
        ["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet", "--json"], capsys
    )
    assert code == 0
    s = json.loads(stdout)
    assert s["fragment"] == str(out) and (d / "fit.ensemble.json").exists()
    assert s["config"] == [str(p), str(t), str(DEFAULT_VEHICLE)]  # the files it read
    assert {r["name"] for r in s["targets"]} == {"mass", "droop"}
    vp = load_params_files([DEFAULT_VEHICLE, out], VehicleParams, "vehicle_simulator")
    ident = {r["key"]: r["identified"] for r in s["parameters"]}
    assert vp.mass.unsprung_mass_front_kg == pytest.approx(ident["mass.unsprung_mass_front_kg"], rel=1e-6)
    assert vp.hard_points_rear.mr_arm_m[1] == pytest.approx(ident["hard_points_rear.mr_arm_m[1]"], rel=1e-6)
    # the droop target is reached (it depends on the MR mount only): residual within its sigma
    droop = next(r for r in s["targets"] if r["name"] == "droop")
    assert abs(droop["normalised"]) < 1.0
    # the header says what the file is: the tool, its targets and fit, the search that made it
    header = [line for line in out.read_text().splitlines() if line.startswith("#")]
    assert header[0].startswith("# Vehicle parameters identified by `baja calibrate`")
    assert "buildable and drivable" in header[1]
    assert f"2 targets (mass, droop): chi^2 {s['chi2']:.3f} (base {s['chi2_base']:.3f})" in header[2]
    assert header[3].startswith("# Search: differential evolution") and f"{s['n_evaluations']} model" in header[3]


def test_refuses_to_overwrite(files, capsys):
    d, p, t = files
    out = d / "fit.yaml"
    out.write_text("# mine\n")
    code, _, err = _run(["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet"], capsys)
    assert code == 2 and "refusing to overwrite" in err and str(out) in err and err.count("\n") == 1
    assert out.read_text() == "# mine\n"
    assert not (d / "fit.ensemble.json").exists()
    ens = d / "fit.ensemble.json"
    out.unlink()
    ens.write_text("{}")
    code, _, err = _run(["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet"], capsys)
    assert code == 2 and str(ens) in err and not out.exists() and ens.read_text() == "{}"
    code, _, _ = _run(
        ["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet", "--force"], capsys
    )
    assert (
        code == 0
        and out.exists()
        and json.loads(ens.read_text())["parameters"][0]["key"] == "mass.unsprung_mass_front_kg"
    )


@pytest.mark.parametrize(
    "which, text, needle",
    [
        ("p", "parameters:\n  - {key: mass.nope_kg, lo: 1.0, hi: 2.0, source: x}\n", "unknown parameter"),
        ("p", "parameters: [\n", "is not valid YAML"),
        (
            "t",
            (
                "targets:\n  - {name: a, experiment: static, metric: total_mass_kg, value: 1.0, "
                "sigma: -1.0, unit: kg, source: x}\n"
            ),
            "sigma = -1.0",
        ),
        (
            "t",
            (
                "targets:\n  - {name: a, experiment: static, metric: no_such_metric, value: 1.0, "
                "sigma: 1.0, unit: kg, source: x}\n"
            ),
            "no_such_metric",
        ),
    ],
)
def test_bad_files_give_one_line_errors(files, capsys, which, text, needle):
    d, p, t = files
    (p if which == "p" else t).write_text(text)
    out = d / "fit.yaml"
    code, _, err = _run(["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet"], capsys)
    assert code == 2 and needle in err and err.count("\n") == 1 and err.startswith("baja calibrate: error:")
    assert not out.exists()


def test_atomic_write_mode_follows_the_umask(tmp_path):
    import os

    from baja_sim.calibrate.fragment import atomic_write

    old = os.umask(0o022)
    try:
        atomic_write(tmp_path / "f.txt", "x\n", force=False)
    finally:
        os.umask(old)
    assert (tmp_path / "f.txt").stat().st_mode & 0o777 == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]  # no temporary file left


def test_polish_budget_option(files, capsys):
    d, p, t = files
    out = d / "fit.yaml"
    code, _, err = _run(
        ["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet", "--polish-nfev", "0"],
        capsys,
    )
    assert code == 2 and "--polish-nfev: value 0" in err and err.count("\n") == 1 and not out.exists()
    code, stdout, _ = _run(
        [
            "--out",
            str(out),
            "--parameters",
            str(p),
            "--targets",
            str(t),
            "--quick",
            "--quiet",
            "--polish-nfev",
            "1",
            "--json",
        ],
        capsys,
    )
    assert code == 0
    assert json.loads(stdout)["optimiser"]["local"]["nfev"] == 1


def test_the_base_car_takes_vehicle_overlays(files, capsys):
    d, p, t = files
    base = load_params_files([DEFAULT_VEHICLE], VehicleParams, "vehicle_simulator")
    frag = d / "heavier_car.yaml"
    frag.write_text(
        f"/vehicle_simulator:\n  ros__parameters:\n    mass:\n      sprung_mass_kg: {base.mass.sprung_mass_kg + 10.0}\n"
    )
    runs = {}
    for name, extra in (("plain", []), ("heavier", ["--vehicle", str(frag)])):
        out = d / f"{name}.yaml"
        argv = ["--out", str(out), "--parameters", str(p), "--targets", str(t), "--quick", "--quiet", "--json"]
        code, stdout, err = _run([*argv, *extra], capsys)
        assert code == 0, err
        runs[name] = json.loads(stdout)
    heavier = runs["heavier"]
    assert heavier["config"] == [str(p), str(t), str(DEFAULT_VEHICLE), str(frag)]
    ensemble = json.loads((d / "heavier.ensemble.json").read_text())
    assert ensemble["base_config"] == [str(frag)]
    assert json.loads((d / "plain.ensemble.json").read_text())["base_config"] is None

    def base_mass(s):
        return next(r for r in s["targets"] if r["name"] == "mass")["base_model"]

    # the total mass of the base car the fit starts from is 10 kg more with the overlay
    assert base_mass(heavier) - base_mass(runs["plain"]) == pytest.approx(10.0, abs=1e-6)
