"""The bag and replay sub-commands, in process."""

from __future__ import annotations

import json

from baja_sim.cli.main import main

from .conftest import SEED_MAP


def test_bag_import_json(tmp_path, capsys, sample_csv):
    assert (
        main(
            [
                "bag",
                "import",
                str(sample_csv),
                "--channels",
                str(SEED_MAP),
                "--out",
                str(tmp_path / "b"),
                "--road",
                "bump",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["rows"] == 601 and out["topics"]["gyro/data"] == 601 and out["road"] == "bump"
    assert out["config"] == [str(SEED_MAP)]  # the command names the channel map it read
    assert (tmp_path / "b" / "import" / "channel_map.yaml").read_text() == SEED_MAP.read_text()


def test_bag_import_bad_map_is_an_error(tmp_path, capsys, sample_csv):
    bad = tmp_path / "m.yaml"
    bad.write_text(
        "channel_map: {sample_rate_hz: 100, time: {column: Time, unit: s}, columns: "
        "[{column: X, channel: nope, unit: m}]}"
    )
    assert main(["bag", "import", str(sample_csv), "--channels", str(bad), "--out", str(tmp_path / "b")]) == 2
    assert "nope" in capsys.readouterr().err and not (tmp_path / "b").exists()


def test_bag_recover_cli(tmp_path, capsys, sample_bag):
    cut = tmp_path / "cut"
    cut.mkdir()
    data = next(sample_bag.glob("*.mcap")).read_bytes()
    (cut / "cut.mcap").write_bytes(data[: len(data) - 1000])
    assert main(["bag", "recover", str(cut), "--json"]) == 1  # the cut tail is lost: not the whole bag
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["bag"] == str(tmp_path / "cut-recovered") and out["messages"] > 0 and not out["complete"]
    assert f"kept {out['messages']} of" in captured.err


def test_replay_validate_json(tmp_path, capsys, sample_bag):
    assert main(["replay", str(sample_bag), "--mode", "validate", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inputs"]["road"] == "bump" and out["duration_s"] == 6.0
    stroke = out["channels"]["damper_stroke_fl"]
    assert set(stroke) >= {"peak_diff_pct", "valley_diff_pct", "rms_error", "nrms", "correlation", "lag_s"}


def test_replay_of_a_truncated_bag_fails_clearly(tmp_path, capsys, sample_bag):
    cut = tmp_path / "cut"
    cut.mkdir()
    data = next(sample_bag.glob("*.mcap")).read_bytes()
    (cut / "cut.mcap").write_bytes(data[: len(data) // 2])
    assert main(["replay", str(cut), "--mode", "validate"]) == 2
    assert f"bag: '{cut / 'metadata.yaml'}': no such file" in capsys.readouterr().err


def test_replay_validate_with_the_true_vehicle_file(capsys, sample_bag):
    # the sample was made with the rear dampers x1.6 (synthetic_bump.vehicle.yaml): that file
    # fits the rear strokes better
    truth = sample_bag.parent / "synthetic_bump.vehicle.yaml"
    assert main(["replay", str(sample_bag), "--mode", "validate", "--json"]) == 0
    nominal = json.loads(capsys.readouterr().out)["channels"]
    assert main(["replay", str(sample_bag), "--mode", "validate", "--vehicle", str(truth), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    fitted = out["channels"]
    # the vehicle files it read: the truth (a whole car) laid over the default car
    assert out["config"] == [str(sample_bag.parents[2] / "config" / "vehicle.yaml"), str(truth)]
    for ch in ("damper_stroke_rl", "damper_stroke_rr"):
        assert fitted[ch]["rms_error"] < nominal[ch]["rms_error"]
