"""``baja report study --vehicle FILE ...``: repeatable overlays over config/vehicle.yaml (later files
win, every file named in the summary's config list), the calibration ensemble found beside the one
overlay that has one, and one-line refusals naming --vehicle. The conclusion runs themselves
(minutes of batch kernel, ``test_report_study_cli.py``) are replaced by a stand-in that keeps the
cars it is given: what is checked here is which cars reach them."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from baja_control.params import load_params, load_params_files
from baja_sim.cli.main import main
from baja_sim.studies.report import conclusions as C
from baja_sim.testing.fragments import mass_fragment
from baja_sim.vehicle_params import VehicleParams

REPO = Path(__file__).resolve().parents[3]
DEFAULT = REPO / "config" / "vehicle.yaml"
CONTROL = REPO / "config" / "control.yaml"
IDENTIFIED = REPO / "config" / "vehicle_identified.yaml"


_fragment = mass_fragment  # a vehicle overlay: the sprung mass [kg] (and the roll inertia [kg m^2])


@pytest.fixture
def seen(monkeypatch):
    """The ensembles the conclusions were asked to evaluate (no kernel run)."""
    got = []

    def fake(ensemble, duration_s=20.0, progress=None, cache_dir=None):
        got.append(ensemble)
        return C.ConclusionsReport((), (), tuple(m.label for m in ensemble.members), ensemble.size_in_file, duration_s)

    monkeypatch.setattr(C, "run_conclusions", fake)
    return got


def _study(out: Path, *vehicles: Path, extra: tuple[str, ...] = ()) -> list[str]:
    argv = ["report", "study", "--out", str(out), "--studies", "conclusions", "--quiet", "--json", *extra]
    for v in vehicles:
        argv += ["--vehicle", str(v)]
    return argv


def test_two_overlays_are_merged_later_winning_and_named(tmp_path, capsys, seen):
    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    a = _fragment(tmp_path / "a.yaml", base.mass.sprung_mass_kg + 20.0, inertia=base.mass.roll_inertia_kgm2 + 3.0)
    b = _fragment(tmp_path / "b.yaml", base.mass.sprung_mass_kg + 7.0)
    out = tmp_path / "rep"
    assert main(_study(out, a, b, extra=("--members", "1"))) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["config"] == [str(DEFAULT), str(a), str(b), str(CONTROL)]
    merged = load_params(Path(s["vehicle"]), VehicleParams, "vehicle_simulator")
    assert Path(s["vehicle"]).parent == out
    assert merged.mass.sprung_mass_kg == base.mass.sprung_mass_kg + 7.0  # b is later: it wins
    assert merged.mass.roll_inertia_kgm2 == base.mass.roll_inertia_kgm2 + 3.0  # only a names it
    assert merged.replace(mass=base.mass) == base
    # no ensemble beside either file: the conclusions of the merged car alone
    (ens,) = seen
    assert [m.label for m in ens.members] == ["identified"] and ens.params == (merged,)
    md = (out / "report.md").read_text()
    assert f"Vehicle: {a}, then {b} over {DEFAULT}" in md and "ensemble: none" in md
    # the order matters: the other way round, a wins (another merged car, another file)
    capsys.readouterr()
    assert main(_study(out, b, a, extra=("--members", "1"))) == 0
    s2 = json.loads(capsys.readouterr().out)
    assert s2["vehicle"] != s["vehicle"]
    swapped = load_params(Path(s2["vehicle"]), VehicleParams, "vehicle_simulator")
    assert swapped.mass.sprung_mass_kg == base.mass.sprung_mass_kg + 20.0


def test_the_ensemble_beside_the_single_identified_file_is_found(tmp_path, capsys, seen):
    doc = json.loads(IDENTIFIED.with_name("vehicle_identified.ensemble.json").read_text())
    assert main(_study(tmp_path / "rep", IDENTIFIED, extra=("--members", "2"))) == 0
    s = json.loads(capsys.readouterr().out)
    (ens,) = seen
    assert [m.label for m in ens.members] == ["identified", "member 1"]
    assert ens.size_in_file == len(doc["members"])
    identified = load_params_files([DEFAULT, IDENTIFIED], VehicleParams, "vehicle_simulator")
    assert ens.params[0].mass.sprung_mass_kg == identified.mass.sprung_mass_kg  # not fitted: the fragment's car
    assert ens.params[0].mass.unsprung_mass_front_kg == pytest.approx(doc["best"]["mass.unsprung_mass_front_kg"])
    assert s["config"] == [str(DEFAULT), str(IDENTIFIED), str(CONTROL)]
    md = (tmp_path / "rep" / "report.md").read_text()
    assert "ensemble: " + str(IDENTIFIED.with_name("vehicle_identified.ensemble.json")) in md


def test_an_overlay_before_the_identified_file_reaches_every_member(tmp_path, capsys, seen):
    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    heavier = _fragment(tmp_path / "heavier.yaml", base.mass.sprung_mass_kg + 25.0)
    assert main(_study(tmp_path / "rep", heavier, IDENTIFIED, extra=("--members", "3"))) == 0
    (ens,) = seen
    assert len(ens.params) == 3  # the ensemble is still the identified file's
    assert {p.mass.sprung_mass_kg for p in ens.params} == {base.mass.sprung_mass_kg + 25.0}


def test_two_ensembles_are_ambiguous_unless_one_is_named(tmp_path, capsys, seen):
    files = []
    for stem in ("fit1", "fit2"):
        shutil.copy(IDENTIFIED, tmp_path / f"{stem}.yaml")
        shutil.copy(IDENTIFIED.with_name("vehicle_identified.ensemble.json"), tmp_path / f"{stem}.ensemble.json")
        files.append(tmp_path / f"{stem}.yaml")
    out = tmp_path / "rep"
    assert main(_study(out, *files)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--vehicle" in err and "--ensemble" in err and "fit1.yaml" in err and "fit2.yaml" in err
    assert seen == [] and not out.exists()
    named = tmp_path / "fit2.ensemble.json"
    assert main(_study(out, *files, extra=("--members", "1", "--ensemble", str(named)))) == 0
    assert len(seen) == 1
    # one file named twice has one ensemble
    assert main(_study(tmp_path / "rep2", files[0], files[0], extra=("--members", "1"))) == 0
    assert len(seen) == 2


@pytest.mark.parametrize(
    "name, needle",
    [
        ("missing.yaml", "--vehicle: '{path}': no such file"),
        (str(CONTROL), "--vehicle: "),  # a parameter file, but no car in it
    ],
)
def test_a_bad_vehicle_file_is_one_line_naming_the_option(tmp_path, capsys, seen, name, needle):
    path = tmp_path / name if name == "missing.yaml" else Path(name)
    out = tmp_path / "rep"
    assert main(_study(out, path)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle.format(path=path) in err
    if path == CONTROL:
        assert "vehicle_simulator" in err
    assert seen == [] and not out.exists()


def test_the_validation_compares_the_default_car_with_the_merged_one(tmp_path, monkeypatch):
    from baja_sim.calibrate import validation as V
    from baja_sim.studies.report.ensemble import run_validation

    cars = []

    class Stop(Exception):
        pass

    def fake(vehicles, duration_s=20.0, progress=None):
        cars.extend(vehicles)
        raise Stop

    monkeypatch.setattr(V, "quick_studies", fake)
    a = _fragment(tmp_path / "a.yaml", 230.0)
    b = _fragment(tmp_path / "b.yaml", 245.0)
    with pytest.raises(Stop):
        run_validation([DEFAULT, a, b], None, progress=False)
    base = load_params(DEFAULT, VehicleParams, "vehicle_simulator")
    assert cars == [base, base.replace(mass=base.mass.replace(sprung_mass_kg=245.0))]
