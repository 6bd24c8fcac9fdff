"""ADAMS .tir reader: the project's Appendix B file, [UNITS] conversion, malformed files."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from baja_control.errors import FileFormatError
from baja_sim.tyre import DEFAULT_TIR_PATH, TirProperties, load_tir
from baja_sim.tyre.tir import tir_properties_from_text

# Seed Appendix B, as printed (a0 restored from "a = 1.65000").
SEED_A = [
    1.65,
    -34.0,
    1250.0,
    3036.0,
    12.80,
    0.00501,
    -0.02103,
    0.77394,
    0.0022890,
    0.013442,
    0.003709,
    19.1656,
    1.21356,
    6.26206,
]
SEED_B = [2.37272, -9.46, 1490.0, 130.0, 276.0, 0.0886, 0.00402, -0.0615, 1.2, 0.0299, -0.176]
SEED_C = [
    2.34,
    1.495,
    6.416654,
    -3.57403,
    -0.087737,
    0.098410,
    0.0027699,
    -0.0001151,
    0.1,
    -1.33329,
    0.025501,
    -0.02357,
    0.03027,
    -0.0647,
    0.0211329,
    0.89469,
    -0.099443,
    -3.336941,
]

TEXT = DEFAULT_TIR_PATH.read_text()


def test_project_file_matches_seed_appendix_b():
    p = load_tir()
    assert isinstance(p, TirProperties)
    assert p.lateral_coefficients == pytest.approx(SEED_A, rel=0, abs=0)
    assert p.longitudinal_coefficients == pytest.approx(SEED_B, rel=0, abs=0)
    assert p.aligning_coefficients == pytest.approx(SEED_C, rel=0, abs=0)
    assert p.use_mode == 4 and p.combined
    assert p.comments[0] == "Tire - XXXXXX" and len(p.comments) == 5


def test_units_converted_to_si():
    p = load_tir()
    assert p.unloaded_radius_m == pytest.approx(0.267)
    assert p.width_m == pytest.approx(0.150)
    assert p.vertical_stiffness_npm == pytest.approx(80e3)  # 80 N/mm
    assert p.vertical_damping_nspm == pytest.approx(3.1e3)  # 3.1 N s/mm
    assert p.lateral_stiffness_npm == pytest.approx(150e3)
    assert p.rolling_resistance == pytest.approx(0.02)


def test_other_units_give_the_same_si_values():
    text = TEXT.replace("LENGTH                   = 'mm'", "LENGTH = 'meter'")
    text = text.replace("FORCE                    = 'newton'", "FORCE = 'kilo_newton'")
    text = re.sub(r"UNLOADED_RADIUS\s*=\s*267", "UNLOADED_RADIUS = 0.267", text)
    text = re.sub(r"WIDTH\s*=\s*150", "WIDTH = 0.150", text)
    # 80 N/mm = 80 kN/m, 3.1 N s/mm = 3.1 kN s/m, 150 N/mm = 150 kN/m: the stiffness and
    # damping numbers stay, only the lengths change, and the SI result must not.
    p = tir_properties_from_text(text, "alt.tir")
    ref = load_tir()
    for name in (
        "unloaded_radius_m",
        "width_m",
        "vertical_stiffness_npm",
        "vertical_damping_nspm",
        "lateral_stiffness_npm",
    ):
        assert getattr(p, name) == pytest.approx(getattr(ref, name)), name


def test_comments_and_quoted_strings(tmp_path: Path):
    text = TEXT.replace(
        "PROPERTY_FILE_FORMAT     = 'PAC89'",
        "PROPERTY_FILE_FORMAT = 'PAC89'  ! trailing comment with 'quotes' $ and dollars",
    )
    text = text.replace("a3                       = 3036.00", "a3 = 3.036e3 $ scientific notation")
    f = tmp_path / "c.tir"
    f.write_text(text)
    p = load_tir(f)
    assert p.lateral_coefficients[3] == 3036.0
    assert p.source_file == str(f)


def _write(tmp_path: Path, text: str) -> Path:
    f = tmp_path / "bad.tir"
    f.write_text(text)
    return f


def _line_of(text: str, needle: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(needle)


def test_missing_section(tmp_path):
    start = TEXT.index("[ALIGNING_COEFFICIENTS]")
    f = _write(tmp_path, TEXT[:start])
    with pytest.raises(FileFormatError, match=r"bad\.tir: missing section \[ALIGNING_COEFFICIENTS\]"):
        load_tir(f)


def test_missing_coefficient_names_key(tmp_path):
    text = "\n".join(l for l in TEXT.splitlines() if not l.startswith("b7 "))
    f = _write(tmp_path, text)
    with pytest.raises(FileFormatError, match=r"bad\.tir:\d+: section \[LONGITUDINAL_COEFFICIENTS\] lacks key 'b7'"):
        load_tir(f)


def test_bad_number_names_line_and_key(tmp_path):
    text = TEXT.replace("a6                       = -0.02103", "a6 = -0.02x03")
    f = _write(tmp_path, text)
    line = _line_of(text, "a6 = -0.02x03")
    with pytest.raises(FileFormatError, match=rf"bad\.tir:{line}: \[LATERAL_COEFFICIENTS\] key 'A6'.*not a number"):
        load_tir(f)


def test_unknown_unit(tmp_path):
    text = TEXT.replace("LENGTH                   = 'mm'", "LENGTH = 'furlong'")
    f = _write(tmp_path, text)
    line = _line_of(text, "furlong")
    with pytest.raises(FileFormatError, match=rf"bad\.tir:{line}: \[UNITS\] key 'LENGTH': unknown unit 'furlong'"):
        load_tir(f)


@pytest.mark.parametrize(
    "old,new,pattern",
    [
        ("PROPERTY_FILE_FORMAT     = 'PAC89'", "PROPERTY_FILE_FORMAT = 'PAC2002'", "expected 'PAC89'"),
        ("USE_MODE                 = 4.0", "USE_MODE = 7", "USE_MODE"),
        ("c17                      = -3.336941", "c17 = -3.336941\nc18 = 1.0", "unexpected key 'c18'"),
        ("a2                       = 1250.00", "a2 = 1250.00\na2 = 1.0", "given twice"),
        ("FORCE                    = 'newton'", "FORCE = 'newton", "unterminated"),
        ("VERTICAL_STIFFNESS       = 80", "VERTICAL_STIFFNESS = -80", "positive"),
        ("[DIMENSION]", "[DIMENSION", "section header"),
        ("WIDTH                    = 150", "WIDTH = 'wide'", "expected a number"),
    ],
)
def test_malformed_variants(tmp_path, old, new, pattern):
    assert old in TEXT
    f = _write(tmp_path, TEXT.replace(old, new))
    with pytest.raises(FileFormatError, match=re.escape(pattern) if "'" in pattern else pattern) as err:
        load_tir(f)
    assert "bad.tir" in str(err.value)


def test_unreadable_file(tmp_path):
    with pytest.raises(
        FileFormatError, match=re.escape(f"tyre property file: '{tmp_path / 'none.tir'}': no such file")
    ):
        load_tir(tmp_path / "none.tir")
