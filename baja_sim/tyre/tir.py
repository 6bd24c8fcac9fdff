"""Reader of ADAMS tyre property files (.tir) for the PAC89 model.

Syntax handled (the subset ADAMS/Tire PAC89 files use):

- ``[SECTION]`` headers; ``KEY = value`` lines, value a number or a 'quoted
  string'; keys are case-insensitive (stored upper case, coefficients lower);
- ``$`` and ``!`` start a comment anywhere outside quotes (a whole-line
  comment when first on the line);
- ``(SUBBLOCK)`` headers followed by a ``{column names}`` line and rows of
  values (the ``(COMMENTS)`` table of ``[MDI_HEADER]``).

The ``[UNITS]`` section is honoured: lengths, forces and times in
``[DIMENSION]`` and ``[PARAMETER]`` are converted to SI. The PAC89
coefficients are NOT converted: the model defines them in its own units
(Fz in kN, angles in degrees, slip in percent), whatever ``[UNITS]`` says.

Every problem raises :class:`~baja_control.errors.FileFormatError` whose
message starts with ``file:line`` and names the section and key.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from baja_control.errors import ConfigError, FileFormatError
from baja_control.params import Params, param


#: The project's tyre: seed Appendix B (Maxxis Razr), see config/baja_razr.tir.
def _default_tir_path() -> Path:
    """config/baja_razr.tir of the source tree, $BAJA_CONFIG_DIR or the installed share."""
    from baja_control.params.paths import SOURCE_CONFIG_DIR, config_dirs

    for d in config_dirs():
        if (d / "baja_razr.tir").exists():
            return d / "baja_razr.tir"
    return SOURCE_CONFIG_DIR / "baja_razr.tir"


DEFAULT_TIR_PATH = _default_tir_path()

_SEED_B = "seed Appendix B (Maxxis Razr PAC89 property file), Ch. 4.2.4"

# Unit name -> factor to SI (lower-case names as ADAMS spells them).
_LENGTH = {
    "mm": 1e-3,
    "millimeter": 1e-3,
    "cm": 1e-2,
    "centimeter": 1e-2,
    "m": 1.0,
    "meter": 1.0,
    "km": 1e3,
    "kilometer": 1e3,
    "inch": 0.0254,
    "in": 0.0254,
    "foot": 0.3048,
    "ft": 0.3048,
}
_FORCE = {
    "newton": 1.0,
    "n": 1.0,
    "kilo_newton": 1e3,
    "kn": 1e3,
    "millinewton": 1e-3,
    "pound_force": 4.4482216152605,
    "lbf": 4.4482216152605,
    "kg_force": 9.80665,
    "ounce_force": 0.27801385095378,
    "dyne": 1e-5,
}
_ANGLE = {
    "radians": 1.0,
    "radian": 1.0,
    "rad": 1.0,
    "degrees": math.pi / 180.0,
    "degree": math.pi / 180.0,
    "deg": math.pi / 180.0,
}
_MASS = {
    "kg": 1.0,
    "kilogram": 1.0,
    "gram": 1e-3,
    "g": 1e-3,
    "tonne": 1e3,
    "pound_mass": 0.45359237,
    "lbm": 0.45359237,
    "slug": 14.593902937,
    "kpound_mass": 453.59237,
}
_TIME = {
    "sec": 1.0,
    "second": 1.0,
    "s": 1.0,
    "millisecond": 1e-3,
    "ms": 1e-3,
    "minute": 60.0,
    "min": 60.0,
    "hour": 3600.0,
}
_UNIT_TABLES = {"LENGTH": _LENGTH, "FORCE": _FORCE, "ANGLE": _ANGLE, "MASS": _MASS, "TIME": _TIME}

_N_LAT, _N_LON, _N_ALN = 14, 11, 18


@dataclass(frozen=True)
class TirProperties(Params):
    """PAC89 tyre properties in SI (coefficients in PAC89's own units).

    Built by :func:`load_tir`; validated on construction like every Params.
    """

    source_file: str = param("", unit="1", source="path of the .tir file read")
    property_file_format: str = param("PAC89", unit="1", source=_SEED_B, choices=("PAC89",))
    use_mode: int = param(4, unit="1", lo=1, hi=4, source=_SEED_B + ": USE_MODE = 4 (smoothing + combined slip)")
    unloaded_radius_m: float = param(0.267, unit="m", lo=0.05, hi=2.0, source=_SEED_B + ": 267 mm")
    width_m: float = param(0.150, unit="m", lo=0.01, hi=1.0, source=_SEED_B + ": 150 mm")
    aspect_ratio: float = param(0.75, unit="1", lo=0.05, hi=2.0, source=_SEED_B)
    vertical_stiffness_npm: float = param(80e3, unit="N/m", lo=1e3, hi=1e8, source=_SEED_B + ": 80 N/mm")
    vertical_damping_nspm: float = param(3.1e3, unit="N s/m", lo=0.0, hi=1e6, source=_SEED_B + ": 3.1 N s/mm")
    lateral_stiffness_npm: float = param(150e3, unit="N/m", lo=0.0, hi=1e9, source=_SEED_B + ": 150 N/mm")
    rolling_resistance: float = param(0.02, unit="1", lo=0.0, hi=1.0, source=_SEED_B)
    lateral_coefficients: tuple[float, ...] = param(
        (
            1.65,
            -34.0,
            1250.0,
            3036.0,
            12.8,
            0.00501,
            -0.02103,
            0.77394,
            0.002289,
            0.013442,
            0.003709,
            19.1656,
            1.21356,
            6.26206,
        ),
        unit="PAC89 units (kN, deg)",
        length=_N_LAT,
        source=_SEED_B + ": a0..a13",
    )
    longitudinal_coefficients: tuple[float, ...] = param(
        (2.37272, -9.46, 1490.0, 130.0, 276.0, 0.0886, 0.00402, -0.0615, 1.2, 0.0299, -0.176),
        unit="PAC89 units (kN, %)",
        length=_N_LON,
        source=_SEED_B + ": b0..b10",
    )
    aligning_coefficients: tuple[float, ...] = param(
        (
            2.34,
            1.495,
            6.416654,
            -3.57403,
            -0.087737,
            0.09841,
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
        ),
        unit="PAC89 units (kN, deg, N m)",
        length=_N_ALN,
        source=_SEED_B + ": c0..c17",
    )
    comments: tuple[str, ...] = param((), unit="1", source="[MDI_HEADER] (COMMENTS) table")

    @property
    def combined(self) -> bool:
        """USE_MODE 3 and 4 switch combined slip on (ADAMS PAC89 mode table)."""
        return self.use_mode >= 3

    def coefficient_array(self, combined: bool | None = None, large_slip_guard: bool = False) -> np.ndarray:
        """Pack what :func:`baja_sim.tyre.pac89.pac89_kernel` needs (float64, C-contiguous).

        ``combined`` defaults to the file's USE_MODE; ``large_slip_guard`` holds
        Fx and Fy at their peak beyond the peak slip (see pac89.py).
        """
        from baja_sim.tyre import pac89

        out = np.zeros(pac89.N_COEFFS, dtype=np.float64)
        out[pac89.IDX_A : pac89.IDX_A + _N_LAT] = self.lateral_coefficients
        out[pac89.IDX_B : pac89.IDX_B + _N_LON] = self.longitudinal_coefficients
        out[pac89.IDX_C : pac89.IDX_C + _N_ALN] = self.aligning_coefficients
        out[pac89.IDX_COMBINED] = 1.0 if (self.combined if combined is None else combined) else 0.0
        out[pac89.IDX_GUARD] = 1.0 if large_slip_guard else 0.0
        out[pac89.IDX_ROLLING_RESISTANCE] = self.rolling_resistance
        out[pac89.IDX_RADIUS] = self.unloaded_radius_m
        out[pac89.IDX_KZ] = self.vertical_stiffness_npm
        out[pac89.IDX_CZ] = self.vertical_damping_nspm
        # derived: peak-solve targets and Newton starts (pac89.IDX_PEAK_X / IDX_PEAK_Y)
        fz = pac89.PEAK_START_LOAD_N * 1e-3
        a, b = self.lateral_coefficients, self.longitudinal_coefficients
        ex = b[6] * fz * fz + b[7] * fz + b[8]
        ey = a[6] * fz + a[7]
        out[pac89.IDX_PEAK_X : pac89.IDX_PEAK_X + 4] = pac89.peak_start(b[0], ex)
        out[pac89.IDX_PEAK_Y : pac89.IDX_PEAK_Y + 4] = pac89.peak_start(a[0], ey)
        n = 3 + 2 * pac89.N_START
        out[pac89.IDX_START_X : pac89.IDX_START_X + n] = pac89.start_table(
            b[0], *pac89.curvature_range((b[6], b[7], b[8]))
        )
        out[pac89.IDX_START_Y : pac89.IDX_START_Y + n] = pac89.start_table(
            a[0], *pac89.curvature_range((0.0, a[6], a[7]))
        )
        return out


# --------------------------------------------------------------------------- parsing


@dataclass(frozen=True)
class _Entry:
    value: float | str
    line: int


@dataclass
class _Section:
    line: int
    keys: dict[str, _Entry]
    tables: dict[str, list[_Entry]]


_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


def _strip_comment(text: str) -> str:
    """Drop a ``$`` or ``!`` comment that is not inside single quotes."""
    inside = False
    for i, ch in enumerate(text):
        if ch == "'":
            inside = not inside
        elif ch in "$!" and not inside:
            return text[:i]
    return text


def _parse_value(raw: str, where: str) -> float | str:
    raw = raw.strip()
    if len(raw) >= 2 and raw[0] == "'" and raw[-1] == "'":
        return raw[1:-1].strip()
    if raw.startswith("'"):
        raise FileFormatError(f"{where}: unterminated quoted string {raw!r}")
    if not _NUMBER.match(raw):
        raise FileFormatError(f"{where}: value {raw!r} is not a number or a 'quoted string'")
    value = float(raw.replace("d", "e").replace("D", "e"))
    if not math.isfinite(value):
        raise FileFormatError(f"{where}: value {raw!r} is not finite")
    return value


def parse_tir_text(text: str, origin: str) -> dict[str, _Section]:
    """Parse .tir text into sections (upper-case names) of keys and tables."""
    sections: dict[str, _Section] = {}
    current: _Section | None = None
    cur_name = ""
    table: list[_Entry] | None = None
    for lineno, raw_line in enumerate(text.splitlines(), start=1):
        line = _strip_comment(raw_line).strip()
        if not line:
            continue
        where = f"{origin}:{lineno}"
        if line.startswith("["):
            if not line.endswith("]") or len(line) < 3:
                raise FileFormatError(f"{where}: malformed section header {line!r}; expected [NAME]")
            cur_name = line[1:-1].strip().upper()
            if cur_name in sections:
                raise FileFormatError(f"{where}: section [{cur_name}] appears twice")
            current = _Section(lineno, {}, {})
            sections[cur_name] = current
            table = None
            continue
        if current is None:
            raise FileFormatError(f"{where}: {line!r} before the first [SECTION] header")
        if line.startswith("("):
            if not line.endswith(")"):
                raise FileFormatError(f"{where}: malformed sub-block header {line!r}; expected (NAME)")
            table = []
            current.tables[line[1:-1].strip().upper()] = table
            continue
        if line.startswith("{"):
            if table is None or not line.endswith("}"):
                raise FileFormatError(f"{where}: column header {line!r} outside a (SUB-BLOCK)")
            continue
        if "=" in line and not line.startswith("'"):
            key, _, raw = line.partition("=")
            key = key.strip().upper()
            if not re.match(r"^[A-Z_][A-Z0-9_]*$", key):
                raise FileFormatError(f"{where}: [{cur_name}] malformed key {key!r}")
            if key in current.keys:
                raise FileFormatError(
                    f"{where}: [{cur_name}] key {key!r} given twice (first on line {current.keys[key].line})"
                )
            current.keys[key] = _Entry(_parse_value(raw, f"{where}: [{cur_name}] key {key!r}"), lineno)
            table = None
            continue
        if table is not None:
            table.append(_Entry(_parse_value(line, f"{where}: [{cur_name}] table row"), lineno))
            continue
        raise FileFormatError(f"{where}: [{cur_name}] cannot parse {line!r}; expected KEY = value")
    return sections


class _Reader:
    """Typed access to parsed sections with file/line/key error messages."""

    def __init__(self, sections: dict[str, _Section], origin: str) -> None:
        self.sections = sections
        self.origin = origin

    def section(self, name: str) -> _Section:
        sec = self.sections.get(name)
        if sec is None:
            raise FileFormatError(f"{self.origin}: missing section [{name}]; found {sorted(self.sections)}")
        return sec

    def entry(self, sec_name: str, key: str) -> _Entry:
        sec = self.section(sec_name)
        ent = sec.keys.get(key.upper())
        if ent is None:
            raise FileFormatError(f"{self.origin}:{sec.line}: section [{sec_name}] lacks key {key!r}")
        return ent

    def number(self, sec_name: str, key: str) -> tuple[float, int]:
        ent = self.entry(sec_name, key)
        if not isinstance(ent.value, float):
            raise FileFormatError(
                f"{self.origin}:{ent.line}: [{sec_name}] key {key!r}: value {ent.value!r} "
                "is a string; expected a number"
            )
        return ent.value, ent.line

    def string(self, sec_name: str, key: str) -> tuple[str, int]:
        ent = self.entry(sec_name, key)
        if not isinstance(ent.value, str):
            raise FileFormatError(
                f"{self.origin}:{ent.line}: [{sec_name}] key {key!r}: value {ent.value!r} "
                "is a number; expected a 'quoted string'"
            )
        return ent.value, ent.line

    def unit(self, key: str) -> float:
        name, line = self.string("UNITS", key)
        table = _UNIT_TABLES[key]
        factor = table.get(name.strip().lower())
        if factor is None:
            raise FileFormatError(
                f"{self.origin}:{line}: [UNITS] key {key!r}: unknown unit {name!r}; expected one of {sorted(table)}"
            )
        return factor

    def coefficients(self, sec_name: str, prefix: str, count: int) -> tuple[float, ...]:
        sec = self.section(sec_name)
        expected = {f"{prefix.upper()}{i}" for i in range(count)}
        extra = sorted(set(sec.keys) - expected)
        if extra:
            ent = sec.keys[extra[0]]
            raise FileFormatError(
                f"{self.origin}:{ent.line}: [{sec_name}] unexpected key {extra[0].lower()!r}; "
                f"PAC89 expects exactly {prefix}0..{prefix}{count - 1}"
            )
        return tuple(self.number(sec_name, f"{prefix}{i}")[0] for i in range(count))


def tir_properties_from_text(text: str, origin: str = "<text>") -> TirProperties:
    """Build :class:`TirProperties` from .tir text (see :func:`load_tir`)."""
    rd = _Reader(parse_tir_text(text, origin), origin)
    rd.section("MDI_HEADER")
    length, force, time = rd.unit("LENGTH"), rd.unit("FORCE"), rd.unit("TIME")
    rd.unit("ANGLE"), rd.unit("MASS")  # validated; no angle or mass in PAC89's SI fields

    fmt, fmt_line = rd.string("MODEL", "PROPERTY_FILE_FORMAT")
    if fmt.upper() != "PAC89":
        raise FileFormatError(
            f"{origin}:{fmt_line}: [MODEL] key 'PROPERTY_FILE_FORMAT': value {fmt!r} is not supported; expected 'PAC89'"
        )
    mode, mode_line = rd.number("MODEL", "USE_MODE")
    if mode != round(mode) or not 1 <= mode <= 4:
        raise FileFormatError(f"{origin}:{mode_line}: [MODEL] key 'USE_MODE': value {mode!r}; expected 1, 2, 3 or 4")

    def positive(sec: str, key: str, scale: float) -> float:
        value, line = rd.number(sec, key)
        if value < 0.0 or (value == 0.0 and key != "VERTICAL_DAMPING"):
            raise FileFormatError(f"{origin}:{line}: [{sec}] key {key!r}: value {value!r}; expected a positive number")
        return value * scale

    comments = tuple(str(e.value) for e in rd.section("MDI_HEADER").tables.get("COMMENTS", []))
    try:
        return TirProperties(
            source_file=origin,
            property_file_format="PAC89",
            use_mode=int(mode),
            unloaded_radius_m=positive("DIMENSION", "UNLOADED_RADIUS", length),
            width_m=positive("DIMENSION", "WIDTH", length),
            aspect_ratio=positive("DIMENSION", "ASPECT_RATIO", 1.0),
            vertical_stiffness_npm=positive("PARAMETER", "VERTICAL_STIFFNESS", force / length),
            vertical_damping_nspm=positive("PARAMETER", "VERTICAL_DAMPING", force * time / length),
            lateral_stiffness_npm=positive("PARAMETER", "LATERAL_STIFFNESS", force / length),
            rolling_resistance=positive("PARAMETER", "ROLLING_RESISTANCE", 1.0),
            lateral_coefficients=rd.coefficients("LATERAL_COEFFICIENTS", "a", _N_LAT),
            longitudinal_coefficients=rd.coefficients("LONGITUDINAL_COEFFICIENTS", "b", _N_LON),
            aligning_coefficients=rd.coefficients("ALIGNING_COEFFICIENTS", "c", _N_ALN),
            comments=comments,
        )
    except ConfigError as exc:  # a converted value out of its plausible range
        raise FileFormatError(f"{origin}: {exc}") from None


def load_tir(path: str | os.PathLike[str] = DEFAULT_TIR_PATH) -> TirProperties:
    """Read an ADAMS PAC89 .tir file; SI properties, PAC89 coefficients as printed.

    Raises FileFormatError (file, line, key) for a malformed file and for a
    file that cannot be read.
    """
    from baja_control.infile import read_regular_text

    p = Path(path)
    text = read_regular_text(p, "tyre property file", origin=str(p), errors="replace")  # no FIFO, device, folder
    return tir_properties_from_text(text, str(p))
