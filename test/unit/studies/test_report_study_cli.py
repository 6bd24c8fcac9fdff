"""``baja report study --studies conclusions``: the conclusions across a (bounded) ensemble from the
command line, in JSON and in the report, and its one-line refusals."""

import json

import pytest

from baja_sim.cli.main import main

FRAGMENT = """/vehicle_simulator:
  ros__parameters:
    steering:
      steering_arm_m: 0.06
"""
ENSEMBLE = {
    "parameters": [{"key": "steering.steering_arm_m", "lo": 0.045, "hi": 0.1, "unit": "m", "source": "test range"}],
    "best": {"steering.steering_arm_m": 0.06},
    "members": [
        {"chi2": 1.0 + i, "values": {"steering.steering_arm_m": a}} for i, a in enumerate((0.06, 0.08, 0.09, 0.1))
    ],
    "summary": {},
}


def _files(tmp_path):
    frag = tmp_path / "fit.yaml"
    frag.write_text(FRAGMENT)
    (tmp_path / "fit.ensemble.json").write_text(json.dumps(ENSEMBLE))
    return frag


def _args(out, frag, *extra):
    return ["report", "study", "--out", str(out), "--vehicle", str(frag), "--studies", "conclusions", *extra]


@pytest.mark.timeout(600)
def test_conclusions_across_a_bounded_ensemble(tmp_path, capsys, monkeypatch):
    frag = _files(tmp_path)
    out = tmp_path / "rep"
    assert main(_args(out, frag, "--members", "2", "--validation-duration-s", "1.5", "--quiet", "--json")) == 0
    s = json.loads(capsys.readouterr().out)["conclusions"]
    # the identified set and one of the three others, spread over the file: the first
    assert s["members"] == ["identified", "member 1"] and s["members_in_file"] == 4
    names = [c["name"] for c in s["conclusions"]]
    assert names == [
        "skyhook beats the best passive setting",
        "groundhook lowers every wheel's acceleration at every passive level",
        "less passive damping, more yaw rate in the lane change",
    ]
    for c in s["conclusions"]:
        assert len(c["members"]) == 2 and c["n_holds"] == sum(m["holds"] for m in c["members"])
        assert c["status"] == {2: "holds", 0: "does not hold"}.get(c["n_holds"], "undecided")
        assert (c["measurement"] is None) == (c["status"] == "holds")
    rows = {r["quantity"]: r for r in s["held_out"]}
    # the skyhook figure is the ratio of the two held-out Wb figures of the same car
    sky = s["conclusions"][0]["members"][0]["figure"]
    assert sky == pytest.approx(
        rows["best skyhook Wb [m/s^2]"]["identified"] / rows["best passive Wb [m/s^2]"]["identified"]
    )
    # the steering arm cannot change a straight ride: no spread in the ride figures; it does move the lane change
    for k in ("best passive Wb [m/s^2]", "best skyhook Wb [m/s^2]", "full passive + groundhook 4000: body Wb [m/s^2]"):
        assert rows[k]["spread"]["low"] == rows[k]["spread"]["high"], k
    assert (
        rows["lane change 100 %: peak yaw rate [deg/s]"]["spread"]["low"]
        < rows["lane change 100 %: peak yaw rate [deg/s]"]["spread"]["high"]
    )
    md = (out / "report.md").read_text()
    assert "## The conclusions a user acts on" in md and "### Held-out controlled results" in md
    # a rerun takes every member from the cache: no kernel run, the same conclusions
    from baja_sim.studies.report import member_runs

    monkeypatch.setattr(member_runs, "run_grid", lambda *a, **k: pytest.fail("a cached member was run again"))
    assert main(_args(out, frag, "--members", "2", "--validation-duration-s", "1.5", "--quiet", "--json")) == 0
    assert json.loads(capsys.readouterr().out)["conclusions"] == s
    # the person-readable summary names each conclusion's status
    assert main(_args(out, frag, "--members", "1", "--validation-duration-s", "1.5", "--quiet")) == 0
    text = capsys.readouterr().out
    assert "skyhook beats the best passive setting" in text and "of 1 members" in text


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--members", "0"], "--members: value 0"),
        (["--validation-duration-s", "0.5"], "--validation-duration-s"),
    ],
)
def test_refusals_are_one_line(tmp_path, capsys, argv, needle):
    frag = _files(tmp_path)
    assert main(_args(tmp_path / "r", frag, *argv)) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_unknown_report_and_missing_vehicle_are_refused(tmp_path, capsys):
    assert main(["report", "bogus", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "'bogus'; expected 'study'" in err and err.count("\n") == 1
    assert main(["report", "study", "--out", str(tmp_path / "r"), "--studies", "conclusions"]) == 2
    err = capsys.readouterr().err
    assert "needs --vehicle" in err and err.count("\n") == 1


def test_help_lists_study_not_the_former_name(capsys):
    with pytest.raises(SystemExit):
        main(["report", "--help"])
    text = capsys.readouterr().out
    assert "study" in text and "seed" not in text
