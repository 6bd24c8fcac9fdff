"""CSV import: every channel round-trips with its unit and sign; bad files fail with line numbers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from baja_control.errors import ConfigError, DataError
from baja_sim.bag.channel_map import load_channel_map
from baja_sim.bag.importer import import_csv, import_info, read_csv
from baja_sim.bag.measured import load_measured
from baja_sim.bag.model_channels import frame_channels

from .conftest import SEED_MAP, write_map

# Independent of baja_sim.bag.channel_map.UNITS on purpose.
FACTORS = {
    "s": 1.0,
    "mm": 0.001,
    "g": 9.80665,
    "deg/s": math.pi / 180,
    "deg": math.pi / 180,
    "rpm": 2 * math.pi / 60,
    "km/h": 1000.0 / 3600.0,
}


def _expected(csv_path: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    spec = yaml.safe_load(SEED_MAP.read_text())["channel_map"]
    lines = [ln for ln in csv_path.read_text().splitlines() if not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    col = {h: data[:, i] for i, h in enumerate(header)}
    out = {
        c["channel"]: c["sign"] * FACTORS[c["unit"]] * (c["scale"] * col[c["column"]] + c["offset"])
        for c in spec["columns"]
    }
    return col[spec["time"]["column"]], out


def _bag_channels(bag: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    drive = load_measured(bag)
    return drive.time_s, {**frame_channels(drive.frames), **drive.extras}


def test_sample_csv_round_trips_every_channel(tmp_path, sample_csv):
    bag = tmp_path / "bag"
    report = import_csv(sample_csv, SEED_MAP, bag, road="bump")
    t_exp, exp = _expected(sample_csv)
    t, got = _bag_channels(bag)
    assert report["rows"] == t_exp.size == t.size
    np.testing.assert_allclose(t, t_exp, atol=1e-9)
    assert set(got) == set(exp)
    for name in exp:  # IMU angles pass through a quaternion: allow float round-off
        np.testing.assert_allclose(got[name], exp[name], rtol=1e-9, atol=1e-12, err_msg=name)
    assert import_info(bag)["road"] == "bump"


def test_the_vectorised_encoding_is_what_rosbags_decodes_message_by_message(tmp_path, sample_csv):
    """The importer writes fixed-layout messages as byte matrices (baja_sim.bag.fixed_layout); rosbags'
    per-message deserialisation of the bag gives the CSV's values as well."""
    bag = tmp_path / "bag"
    import_csv(sample_csv, SEED_MAP, bag)
    t_exp, exp = _expected(sample_csv)
    drive = load_measured(bag, fast=False)
    got = {**frame_channels(drive.frames), **drive.extras}
    np.testing.assert_allclose(drive.time_s, t_exp, atol=1e-9)
    for name in exp:
        np.testing.assert_allclose(got[name], exp[name], rtol=1e-9, atol=1e-12, err_msg=name)


def test_an_imported_bag_offers_the_sensor_qos_and_is_no_recording(tmp_path, sample_csv):
    """Each topic carries the QoS the sensor emulator's publishers offer (reliable, keep last 100,
    volatile: config of baja_control.nodes.qos), so ``ros2 bag play`` offers it again; the MCAP
    header does not name the recorder (log rotation removes only recordings)."""
    from baja_control.recording.mcap_bag import WRITER_LIBRARY
    from baja_control.recording.parts import mcap_library

    bag = tmp_path / "bag"
    import_csv(sample_csv, SEED_MAP, bag)
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert len(info["topics_with_message_count"]) == 5
    for entry in info["topics_with_message_count"]:
        (qos,) = entry["topic_metadata"]["offered_qos_profiles"]
        assert (qos["reliability"], qos["history"], qos["depth"], qos["durability"]) == (
            "reliable",
            "keep_last",
            100,
            "volatile",
        ), entry["topic_metadata"]["name"]
    assert mcap_library(bag / "bag.mcap") not in (None, WRITER_LIBRARY)


def test_shipped_sample_bag_is_the_import_of_the_sample_csv(sample_csv, sample_bag):
    t_exp, exp = _expected(sample_csv)
    t, got = _bag_channels(sample_bag)
    np.testing.assert_allclose(t, t_exp, atol=1e-9)
    for name in exp:
        np.testing.assert_allclose(got[name], exp[name], rtol=1e-9, atol=1e-12, err_msg=name)


def test_units_and_signs_by_hand(tmp_path):
    cols = [
        {"column": "pot", "channel": "body_height", "unit": "mm", "offset": 100.0},
        {"column": "v", "channel": "vbox_speed", "unit": "km/h", "sign": -1},
        {"column": "n", "channel": "cvt_secondary_speed", "unit": "rpm", "scale": 2.0},
    ]
    cmap = write_map(tmp_path / "m.yaml", cols)
    csv = tmp_path / "d.csv"
    csv.write_text("# hand-made\nt,pot,v,n\n0.00,25.4,36,30\n0.01,0,-18,0\n0.02,-50.8,3.6,15\n")  # MIN_ROWS rows
    bag = tmp_path / "bag"
    report = import_csv(csv, cmap, bag)
    assert report["topics"] == {"sensors/extra": 3}  # no sensor topic is mapped
    from baja_sim.bag.reader import read_messages

    msgs = [m.msg for m in read_messages(bag, ["/sensors/extra"])]
    assert list(msgs[0].name) == ["body_height", "cvt_secondary_speed", "vbox_speed"]
    np.testing.assert_allclose(msgs[0].position, [0.1254, 2 * math.pi, -10.0])
    np.testing.assert_allclose(msgs[1].position, [0.1, 0.0, 5.0])
    np.testing.assert_allclose(msgs[2].position, [0.0492, math.pi, -1.0])  # 100 - 50.8 mm; 2 x 15 rpm; -3.6 km/h


def _cut(sample_csv: Path, tmp_path: Path, edit) -> Path:
    lines = sample_csv.read_text().splitlines()
    lines = edit(lines)
    out = tmp_path / "edited.csv"
    out.write_text("\n".join(lines) + "\n")
    return out


def _line_of(lines: list[str], k: int) -> int:
    """1-based file line of data row k."""
    head = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    return head + 2 + k


def test_truncated_csv_fails_with_the_line(tmp_path, sample_csv):
    text = sample_csv.read_text()
    cut = tmp_path / "cut.csv"
    cut.write_text(text[: len(text) // 2])  # mid-line, as a logger killed while writing
    n_lines = len(cut.read_text().splitlines())
    with pytest.raises(DataError, match=rf"lines {n_lines} .*truncated"):
        read_csv(cut, load_channel_map(SEED_MAP))


@pytest.mark.parametrize(
    "what, edit, pattern",
    [
        ("nan", lambda L, k: L[:k] + [L[k].replace(L[k].split(",")[3], "nan", 1)] + L[k + 1 :], "NaN.*lines {line}"),
        (
            "empty",
            lambda L, k: L[:k] + [",".join([L[k].split(",")[0], ""] + L[k].split(",")[2:])] + L[k + 1 :],
            "NaN.*lines {line}",
        ),
        (
            "text",
            lambda L, k: L[:k] + [",".join([L[k].split(",")[0], "abc"] + L[k].split(",")[2:])] + L[k + 1 :],
            "line {line} column 'MRD_FL'",
        ),
        ("duplicate", lambda L, k: L[:k] + [L[k - 1]] + L[k + 1 :], "duplicated on lines {line}"),
        ("gap", lambda L, k: L[:k] + L[k + 1 :], "gaps"),
    ],
)
def test_bad_rows_are_reported_with_line_numbers(tmp_path, sample_csv, what, edit, pattern):
    lines = sample_csv.read_text().splitlines()
    head = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    k = head + 1 + 50  # list index of data row 50
    bad = _cut(sample_csv, tmp_path, lambda L: edit(L, k))
    with pytest.raises(DataError, match=pattern.format(line=k + 1)):
        read_csv(bad, load_channel_map(SEED_MAP))


def test_backwards_time_is_reported(tmp_path, sample_csv):
    lines = sample_csv.read_text().splitlines()
    head = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    k = head + 1 + 20
    lines[k], lines[k + 1] = lines[k + 1], lines[k]
    bad = tmp_path / "b.csv"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(DataError, match=f"backwards on lines {k + 2}"):
        read_csv(bad, load_channel_map(SEED_MAP))


def test_unknown_and_missing_columns(tmp_path, sample_csv):
    lines = sample_csv.read_text().splitlines()
    head = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    extra = [ln + (",Spare" if i == head else ",0") if i >= head else ln for i, ln in enumerate(lines)]
    bad = tmp_path / "u.csv"
    bad.write_text("\n".join(extra) + "\n")
    with pytest.raises(DataError, match=r"unknown columns \['Spare'\]"):
        read_csv(bad, load_channel_map(SEED_MAP))
    # listed under 'ignore', the same column is accepted
    spec = yaml.safe_load(SEED_MAP.read_text())
    spec["channel_map"]["ignore"] = ["Spare"]
    (tmp_path / "ign.yaml").write_text(yaml.safe_dump(spec))
    assert len(read_csv(bad, load_channel_map(tmp_path / "ign.yaml"))) == len(lines) - head - 1
    fewer = [",".join(ln.split(",")[:-1]) if i >= head else ln for i, ln in enumerate(lines)]
    bad.write_text("\n".join(fewer) + "\n")
    with pytest.raises(DataError, match=r"columns \['IMU_AZ'\].*not in the file"):
        read_csv(bad, load_channel_map(SEED_MAP))


def test_existing_output_is_not_overwritten(tmp_path, sample_csv):
    (tmp_path / "bag").mkdir()
    with pytest.raises(ConfigError, match="already exists"):
        import_csv(sample_csv, SEED_MAP, tmp_path / "bag")
