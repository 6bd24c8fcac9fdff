"""The one text formatter of every summary: digits, units, corner labels, sub-tables, files."""

from __future__ import annotations

import json
import math
import re

import pytest

from baja_sim.cli.output import emit
from baja_sim.cli.summary_text import (
    CORNERS,
    KEY_UNITS,
    SUFFIX_UNITS,
    format_summary,
    law_text,
    mode_text,
    number,
    unit_of,
)


@pytest.mark.parametrize(
    ("key", "unit"),
    [
        ("suspension_travel_rms_m", "m"),
        ("body_accel_mps2", "m/s^2"),
        ("roll_rate_rms_deg_s", "deg/s"),  # the longer suffix wins over _s
        ("duration_s", "s"),
        ("pitch_rms_deg", "deg"),
        ("sample_rate_hz", "Hz"),
        ("mean_current_a", "A"),
        ("tyre_force_max_n", "N"),
        ("gain_nspm", "N s/m"),
        ("contact_loss_pct", "%"),
        ("lateral_accel_max_g", "g"),
        ("latency_p99_ms", "ms"),
        ("speed_kmh", "km/h"),
        ("speed_ms", "m/s"),  # the quarter car's speed is metres per second
        ("c_ns_per_m", "N s/m"),
        ("beta_per_mm", "1/mm"),
        ("weighted_rms_wb", "m/s^2"),
        ("vdv_wb", "m/s^1.75"),
        ("wheel_rms", "m/s^2"),
        ("samples", ""),
        ("crest_factor_wb", ""),
    ],
)
def test_units_come_from_the_key(key, unit):
    assert unit_of(key) == unit


def test_the_suffix_table_is_longest_first_so_no_suffix_hides_a_longer_one():
    suffixes = [s for s, _ in SUFFIX_UNITS]
    for i, s in enumerate(suffixes):
        for later in suffixes[i + 1 :]:
            assert not later.endswith(s), (s, later)
    assert all(u == "" or re.fullmatch(r"[A-Za-z0-9/^. %]+", u) for u in KEY_UNITS.values())


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (2.5857826257095358, "2.586"),
        (0.01781863135726698, "0.01782"),
        (6320.951118121034, "6321"),
        (999.9999999999991, "1000"),
        (25.0, "25"),
        (-0.001302, "-0.001302"),
        (0.0, "0"),
        (3, "3"),
        (True, "yes"),
        (1.332e-15, "1.332e-15"),
    ],
)
def test_numbers_have_four_significant_digits(value, text):
    assert number(value) == text
    if isinstance(value, float) and value != 0 and "e" not in text:
        assert math.isclose(float(text), value, rel_tol=5e-4)


RIDE = {
    "road": "belgian_block",
    "speed_kmh": 25.0,
    "weighted_rms_wb": 2.5857826257095358,
    "vdv_wb": 4.793535274239131,
    "wheel_rms": [31.851925267099215, 25.47551890703259, 39.894058703667966, 32.25786758751521],
    "wheel_rms_lp20hz_axle": [24.6980637275111, 32.06035317621786],
    "duration_s": 4.0,
    "config": ["/x/vehicle.yaml", "/x/control.yaml"],
    "plots": ["/o/time_histories.png"],
}


def test_a_ride_summary_reads_as_figures_with_units_and_corners():
    text = format_summary(RIDE, title="ride", notes={"duration_s": "the first 1 s left out"})
    lines = text.splitlines()
    assert lines[0] == "ride"
    assert re.search(r"^weighted_rms_wb\s+2\.586 m/s\^2$", text, re.M)
    assert re.search(r"^vdv_wb\s+4\.794 m/s\^1\.75$", text, re.M)
    assert re.search(r"^wheel_rms\s+FL 31\.85  FR 25\.48  RL 39\.89  RR 32\.26 m/s\^2$", text, re.M)
    assert re.search(r"^wheel_rms_lp20hz_axle\s+front 24\.7  rear 32\.06 m/s\^2$", text, re.M)
    assert re.search(r"^duration_s\s+4 s  \(the first 1 s left out\)$", text, re.M)
    # the files at the end, named as read and written
    assert lines[-3:] == ["read   /x/vehicle.yaml", "       /x/control.yaml", "wrote  /o/time_histories.png"]
    # never a Python repr or a 16-digit float
    assert not re.search(r"\[\d|\[\'|\{'", text)
    assert not re.search(r"\d\.\d{6,}", text)


def test_nested_mappings_become_sub_tables_and_lists_of_rows_tables():
    data = {
        "figures": {"weighted_rms_wb": 0.9, "contact_loss_pct": [1.0, 2.0, 3.0, 4.0]},
        "topics": {"/sensors/daq": {"count": 100, "rate_hz": 100.0}, "/sim/state": {"count": 1000, "rate_hz": 1000.0}},
        "checked": [
            {"file": "a.yaml", "node": "ctrl", "valid": True},
            {"file": "b.yaml", "node": "sim", "valid": True},
        ],
    }
    lines = format_summary(data).splitlines()
    assert lines[0] == "figures:" and lines[1].startswith("  weighted_rms_wb") and lines[1].endswith("0.9 m/s^2")
    assert lines[2].strip().startswith("contact_loss_pct") and "FL 1  FR 2  RL 3  RR 4 %" in lines[2]
    assert lines[3] == "topics:"
    assert lines[4].split() == ["name", "count", "rate_hz", "[Hz]"]
    assert lines[5].split() == ["/sensors/daq", "100", "100"]
    assert lines[7] == "checked:"
    assert lines[8].split() == ["file", "node", "valid"] and lines[9].split() == ["a.yaml", "ctrl", "yes"]
    assert "{" not in "\n".join(lines)


def test_a_key_inside_a_named_sub_table_takes_its_unit_from_the_path():
    text = format_summary({"regression": {"current": {"max_abs_diff": 0.002}, "force_demand": {"max_abs_diff": 3.0}}})
    assert "current:" in text and "force_demand:" in text  # sub-tables: one unit per row would not fit a column
    assert "max_abs_diff  0.002 A" in text and "max_abs_diff  3 N" in text


def test_mode_codes_are_shown_by_name():
    from baja_control.names import LAW_CODES

    assert mode_text(f"mode {LAW_CODES['skyhook']}/strategy 0") == "skyhook (fixed law)"
    assert mode_text(f"mode {LAW_CODES['skyhook']}/strategy 2") == "skyhook (decision strategy: handling mode)"
    assert mode_text("something else") == "something else"
    text = format_summary({"commanded": {"modes_seen": [f"mode {LAW_CODES['groundhook']}/strategy 0"]}})
    assert "groundhook (fixed law)" in text and "mode 2" not in text


def test_the_decision_strategy_codes_are_the_message_constants():
    msg = pytest.importorskip("baja_msgs.msg")
    from baja_sim.cli.summary_text import mode_names

    modes, strategies = mode_names()
    d = msg.DamperForceDemand
    assert strategies[d.STRATEGY_FIXED] == "fixed" and strategies[d.STRATEGY_RIDE] == "ride"
    assert strategies[d.STRATEGY_HANDLING] == "handling"
    assert modes[d.MODE_SKYHOOK] == "skyhook" and modes[d.MODE_HYBRID] == "hybrid"
    assert modes[d.MODE_HANDLING_RELATIVE] == "handling_relative"


def test_the_law_is_named_with_its_gain_or_the_passive_car():
    assert law_text({"weighted_rms_wb": 1.0}).startswith("passive car")
    text = law_text({"control": "hybrid", "gain_nspm": 1200.0, "bias": 0.5, "damper": "ideal", "estimator": "truth"})
    assert text == "hybrid law, G 1200 N s/m, bias a 0.5, ideal damper, truth estimator"


def test_json_is_the_summary_unchanged(capsys):
    emit(RIDE, True, title="ignored", notes={"duration_s": "ignored"})
    assert json.loads(capsys.readouterr().out) == RIDE


def test_corner_labels_are_in_the_message_order():
    assert CORNERS == ("FL", "FR", "RL", "RR")


def test_files_read_in_a_mapping_of_lists_are_listed_once_each():
    data = {
        "samples": 3,
        "parameter_files": {"damper_controller": ["/r/a.yaml", "/r/b.yaml"], "system_controller": ["/r/a.yaml"]},
        "outputs": "/w/outputs",
    }
    lines = format_summary(data).splitlines()
    assert lines == ["samples  3", "read   /r/a.yaml", "       /r/b.yaml", "wrote  /w/outputs"]


def test_a_note_by_path_reaches_a_nested_figure_and_units_keep_their_table():
    data = {"figures": {"duration_s": 19.0}, "regression": {"current": {"max_abs_diff": 0.1}}}
    text = format_summary(data, notes={"figures.duration_s": "settling left out"})
    assert re.search(r"^  duration_s\s+19 s  \(settling left out\)$", text, re.M)
    assert "max_abs_diff  0.1 A" in text
