"""`baja identify --out` on an existing file: refused, and the refusal says whose file it is."""

from __future__ import annotations

from baja_sim.cli.main import main


def test_its_own_earlier_fragment_is_named_as_such(tmp_path, capsys, rng, bench):
    src = bench.write_tilt(tmp_path / "tilt.csv", rng)
    out = tmp_path / "cg.yaml"
    assert main(["identify", "cg", str(src), "--out", str(out)]) == 0
    first = out.read_text()
    capsys.readouterr()
    assert main(["identify", "cg", str(src), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "an earlier baja identify wrote" in err and "did not write" not in err and "--force" in err
    assert out.read_text() == first
    assert main(["identify", "cg", str(src), "--out", str(out), "--force"]) == 0


def test_a_users_file_is_refused_without_claiming_who_wrote_it(tmp_path, capsys, rng, bench):
    src = bench.write_tilt(tmp_path / "tilt.csv", rng)
    mine = tmp_path / "vehicle.yaml"
    mine.write_text("# my car\n")
    assert main(["identify", "cg", str(src), "--out", str(mine)]) == 2
    err = capsys.readouterr().err
    assert f"--out: '{mine}' already exists (a file)" in err and "identify wrote" not in err
    assert mine.read_text() == "# my car\n"
