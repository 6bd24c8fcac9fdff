"""Channel map parsing: the shipped seed map, and malformed maps fail with the field named."""

from __future__ import annotations

import math
import re

import pytest

from baja_control.errors import ConfigError
from baja_sim.bag.channel_map import CHANNELS, G0, ColumnSpec, load_channel_map, parse_channel_map

from .conftest import SEED_MAP, write_map


def test_seed_map_covers_table_4_2():
    cmap = load_channel_map(SEED_MAP)
    chans = set(cmap.by_channel())
    # Table 4-2: 4 damper pots + rack, 9 body axes, 4 wheel Z, 3 gyro rates, laser, CVT, VBox, IMU 9
    assert len(cmap.columns) == 5 + 9 + 4 + 3 + 3 + 9
    assert chans == set(CHANNELS)
    assert cmap.sample_rate_hz == 100.0


def test_conversion_formula():
    spec = ColumnSpec("A", "wheel_accel_fl", "g", scale=2.0, offset=0.5, sign=-1)
    assert spec.to_si(1.0) == pytest.approx(-G0 * (2.0 * 1.0 + 0.5))
    assert ColumnSpec("R", "gyro_yaw_rate", "deg/s").to_si(180.0) == pytest.approx(math.pi)
    assert ColumnSpec("C", "cvt_secondary_speed", "rpm").to_si(60.0) == pytest.approx(2 * math.pi)
    assert ColumnSpec("V", "vbox_speed", "km/h").to_si(36.0) == pytest.approx(10.0)


@pytest.mark.parametrize(
    "column, expect",
    [
        ({"column": "x", "channel": "no_such_channel", "unit": "m"}, "no_such_channel"),
        ({"column": "x", "channel": "body_height", "unit": "g"}, "needs a m unit"),
        ({"column": "x", "channel": "body_height", "unit": "furlong"}, "furlong"),
        ({"column": "x", "channel": "body_height", "unit": "mm", "sign": 2}, "sign"),
        ({"column": "x", "channel": "body_height", "unit": "mm", "scale": 0}, "scale"),
        ({"column": "x", "channel": "body_height", "unit": "mm", "gain": 3}, "gain"),
    ],
)
def test_malformed_column_names_the_problem(tmp_path, column, expect):
    path = write_map(tmp_path / "m.yaml", [column])
    with pytest.raises(ConfigError, match=expect):
        load_channel_map(path)


def test_partly_mapped_topic_is_rejected(tmp_path):
    path = write_map(tmp_path / "m.yaml", [{"column": "g", "channel": "gyro_roll_rate", "unit": "rad/s"}])
    with pytest.raises(ConfigError, match=r"gyro/data.*partly mapped"):
        load_channel_map(path)


def test_duplicates_and_structure(tmp_path):
    cols = [
        {"column": "h", "channel": "body_height", "unit": "mm"},
        {"column": "h", "channel": "vbox_speed", "unit": "m/s"},
    ]
    with pytest.raises(ConfigError, match="more than once"):
        load_channel_map(write_map(tmp_path / "a.yaml", cols))
    cols = [
        {"column": "h", "channel": "body_height", "unit": "mm"},
        {"column": "k", "channel": "body_height", "unit": "m"},
    ]
    with pytest.raises(ConfigError, match="more than one column"):
        load_channel_map(write_map(tmp_path / "b.yaml", cols))
    with pytest.raises(ConfigError, match="channel_map"):
        parse_channel_map({"columns": []})
    with pytest.raises(ConfigError, match="time"):
        parse_channel_map(
            {
                "channel_map": {
                    "sample_rate_hz": 100,
                    "columns": [{"column": "h", "channel": "body_height", "unit": "m"}],
                }
            }
        )
    (tmp_path / "bad.yaml").write_text("channel_map: [unclosed")
    with pytest.raises(ConfigError, match="YAML"):
        load_channel_map(tmp_path / "bad.yaml")
    with pytest.raises(ConfigError, match=re.escape("none.yaml': no such file")):
        load_channel_map(tmp_path / "none.yaml")
