"""The seed's MR damper parameter sets (Ch. 3.2, Tables 3-2..3-16) as named presets.

Numbers are copied as printed in the seed; units are stated per table. The PDF extraction
scrambled several tables; each preset's ``resolution`` says how the column order was fixed,
normally by reproducing F_max = RMS / NRMS (eq. 35) for the stated excitation, the 30 mm
amplitude, 2 Hz sinusoid (peak velocity 2 pi 2 0.030 = 0.377 m/s). Those checks are
repeated in test/unit/damper/test_presets.py. Missing values are reported, never invented.

Sign convention: the seed's forces already are tension positive (F0 < 0: the gas accumulator
pushes the rod out), with x, v extension positive; no sign change is needed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from baja_control.damper.models import (
    BinghamModel,
    BLSModel,
    BoucWenModel,
    DamperModel,
    KwokModel,
    ModifiedBinghamModel,
    PolynomialModel,
)
from baja_control.errors import ConfigError


@dataclass(frozen=True)
class SeedError:
    """An error figure printed by the seed: RMS [N] and NRMS [%] (eq. 34-35)."""

    rms_n: float
    nrms_pct: float

    @property
    def implied_fmax_n(self) -> float:
        """|F_max| = RMS / NRMS of the measured data the figure refers to (eq. 35)."""
        return self.rms_n / (self.nrms_pct / 100.0)


@dataclass(frozen=True)
class Preset:
    """A seed table: model(s), the seed's error figures and how the columns were resolved."""

    name: str
    table: str
    signal: str
    models: Mapping[float, DamperModel]  # current [A] -> model; key -1.0 for current-dependent models
    errors: Mapping[str, Mapping[float, SeedError]] = field(default_factory=dict)  # test signal -> current -> error
    resolution: str = ""
    units: str = "SI"


SINUSOID = "sinusoid 30 mm amplitude, 2 Hz"
RANDOM1 = "Random #1"
ALL_CURRENTS = -1.0  # key of a current-dependent model in Preset.models

# ------------------------------------------------------------------------------------- Bingham
_T32 = {0.50: (519.76, 2241.1, -137.56, 200.55, 13.81), 1.75: (955.85, 4186.6, -147.02, 503.55, 19.99)}

_T33 = {
    0.50: (1000.4, 38.134, 852.65, -140.46, 53.180, 3.66, 0.008),
    1.75: (2185.9, 34.537, 621.95, -157.34, 100.10, 3.97, 0.012),
}

# Fc, b, c, F0, RMS#1, NRMS#1, delay#1, RMS#2, NRMS#2, delay#2 (Tables 3-4 and 3-5)
_T34 = {
    0.00: (796.65, 1.7133, 413.41, -135.74, 23.424, 3.44, 0.0, 25.937, 3.08, 0.0),
    0.25: (571.35, 19.413, 779.37, -133.71, 94.238, 8.60, 0.002, 99.641, 8.08, 0.002),
    0.50: (1169.5, 19.457, 630.58, -142.89, 190.32, 11.56, 0.004, 201.69, 11.45, 0.004),
    0.75: (1654.3, 19.142, 597.38, -153.15, 267.01, 12.77, 0.004, 279.40, 12.65, 0.004),
    1.00: (1947.2, 19.497, 536.13, -176.75, 333.82, 14.05, 0.006, 349.94, 14.00, 0.004),
    1.25: (2137.2, 19.109, 496.22, -189.53, 366.36, 14.33, 0.006, 389.49, 14.58, 0.006),
    1.50: (2295.6, 18.556, 397.51, -199.99, 396.35, 14.83, 0.006, 435.73, 15.07, 0.006),
    1.75: (2398.4, 18.293, 349.64, -210.50, 419.04, 15.21, 0.006, 464.40, 15.65, 0.006),
    2.00: (2473.2, 17.599, 436.05, -229.44, 449.97, 15.82, 0.006, 461.55, 15.71, 0.006),
}

# ------------------------------------------------------------------------------------ Bouc-Wen
#: Seed-unit column order of Tables 3-6/3-7 as RESOLVED (x in mm, v in mm/s).
SEED_BOUC_WEN_COLUMNS = ("c_ns_per_mm", "k_n_per_mm", "alpha_n", "gamma_per_mm", "beta_per_mm", "n", "a_per_mm", "f0_n")
_T36 = {
    0.50: (1.5883, 1.0914, 312.86, 1.2951, 1.1295, 1.9083, 11.818, -141.28, 69.733, 4.80),
    1.75: (2.3488, 2.1274, 608.80, 1.8997, 1.1930, 1.0173, 7.818, -142.18, 144.68, 5.74),
}
_T37 = {
    0.00: (1.1834, 0.0000, 3.3549, 1.1644, 1.0275, 2.1517, 22.185, -135.48, 23.500, 3.45),
    0.25: (1.8118, 0.0713, 139.94, 1.3247, 1.0606, 2.3332, 10.421, -136.00, 94.400, 8.62),
    0.50: (2.4984, 0.0718, 327.86, 0.9157, 0.8237, 2.3986, 6.3104, -138.99, 179.37, 10.89),
    0.75: (2.7915, 1.1425, 327.16, 1.5311, 0.7378, 1.4002, 9.3525, -137.34, 235.31, 11.25),
    1.00: (3.3343, 1.2334, 310.97, 0.8832, 0.7244, 1.2930, 7.7126, -136.72, 259.56, 10.93),
    1.25: (3.5942, 1.2330, 329.88, 0.8717, 0.6292, 1.1579, 6.4695, -136.88, 277.70, 10.86),
    1.50: (3.6001, 1.2689, 343.61, 1.1214, 0.5025, 1.0928, 6.7952, -135.44, 282.65, 10.57),
    1.75: (3.6895, 1.5417, 344.68, 1.0934, 0.6927, 1.0996, 7.6236, -137.51, 299.44, 10.87),
    2.00: (3.6911, 1.8978, 371.66, 0.8501, 0.5031, 1.2371, 6.8306, -138.92, 304.11, 10.69),
}
BOUC_WEN_RESOLUTION = (
    "Printed columns 1..7 resolved as c [N s/mm], k [N/mm], alpha [N], gamma, beta [1/mm], n, "
    "A [1/mm]; column 8 is F0 [N]. Check: on the 30 mm/2 Hz sinusoid the post-yield z settles at "
    "(A/(beta+gamma))^(1/n), and only this assignment (A = col 7, n = col 6) gives the measured "
    "peak F_max = RMS/NRMS of Table 3-6: model 1458 N vs 69.733/0.0480 = 1453 N (0.50 A), "
    "2545 N vs 144.68/0.0574 = 2521 N (1.75 A); c, k, alpha first with A, beta, gamma, n in cols "
    "4-7 gives only ~1050 N. Table 3-7 then implies a Random #1 peak velocity of 0.36-0.38 m/s "
    "at every current >= 0.25 A (consistent). NOT resolvable from any stated figure: which of "
    "cols 4 and 5 is gamma and which beta (the peak depends on beta+gamma only); taken in the "
    "order the seed lists them (eq. 11 and Ch. 2.6.3.1.2: gamma, beta, n, A)."
)

# ---------------------------------------------------------------------------------------- Kwok
# c [N s/m], k [N/m], alpha [N], beta [s/m], delta [-], F0 [N], RMS, NRMS (printed as 'Table 3-10')
_T39 = {
    0.50: (1183.9, 393.30, 841.34, 21.814, 0.7497, -143.08, 37.217, 2.56),
    1.75: (1308.5, 118.42, 1839.7, 17.820, 0.9016, -163.19, 91.956, 3.65),
}
KWOK_RESOLUTION = (
    "Column order c, k, alpha, beta, delta, F0. F_max check on the sinusoid fixes c (col 1) and "
    "alpha (col 3): 1431 N vs 37.217/0.0256 = 1454 N, 2496 N vs 91.956/0.0365 = 2519 N; swapping "
    "c and alpha gives 1644 N. k, beta, delta do not change the peak; beta = col 4 (~20 s/m) and "
    "delta = col 5 (< 1) because any other choice makes tanh(.) = sgn(x) or sgn(v), which removes "
    "the smooth pre-/post-yield transition the seed reports for this model (Ch. 3.2.3)."
)
#: Table 3-11: Kwok errors on Random #1 / #2 (the Random #1 parameters are NOT in the seed).
_T311 = {
    0.00: (23.671, 3.47, 25.050, 2.97),
    0.25: (101.01, 9.22, 106.47, 8.63),
    0.50: (229.92, 13.96, 236.90, 13.44),
    0.75: (358.32, 17.14, 363.50, 16.46),
    1.00: (472.42, 19.89, 469.81, 18.79),
    1.25: (546.95, 21.40, 540.45, 20.23),
    1.50: (605.33, 22.65, 638.58, 22.08),
    1.75: (626.20, 22.73, 672.65, 22.66),
    2.00: (701.92, 24.67, 670.45, 22.82),
}

#: 0 A Kwok model FITTED BY US (the seed's Random #1 Kwok parameters are not in the text):
#: fitting.fit_kwok on the synthetic reference damper (ReferenceDamper defaults, seed 1) driven
#: with our Random #1 (10 s) at 0 A; regenerate with study.fit_off_state() (a test checks that
#: these numbers still come out). Our fit: RMS 6.83 N (1.18 %) vs the seed's 23.671 N (3.47 %)
#: on the real damper (Table 3-11). Used as the off-state model (seed Ch. 3.3, 5.2.3).
OFF_STATE_KWOK_FITTED = dict(
    c_ns_per_m=1181.06, k_n_per_m=129.287, alpha_n=10.3387, beta_s_per_m=18.0655, delta=0.19101, f0_n=-135.542
)

# ---------------------------------------------------------------------------------- Polynomial
_T312_B = (-129.82, 4299.9, -1023.5, -76.311e3, 15.682e3, 750.52e3, -62.226e3, -2.4073e6)
_T312_C = (-66.87, 9487.3, 2157.2, -148.1e3, -21.256e3, 1.231e6, 67.164e3, -3.6607e6)
_T313_BP = (-42.346, 4221.3, -9030.8, -72.699e3, 228.38e3, 708.46e3, -2.1140e6, -2.2716e6, 6.5187e6)
_T313_CP = (567.21, 10.070e3, -46.475e3, -169.56e3, 1.1038e6, 1.4826e6, -10.028e6, -4.6045e6, 30.920e6)
_T313_BN = (-217.55, 4384.5, 7223.0, -80.153e3, -206.73e3, 805.96e3, 2.1014e6, -2.6406e6, -6.9118e6)
_T313_CN_KNOWN = {
    0: -734.60,
    1: 8865.4,
    2: 54.213e3,
    4: -1.2177e6,
    5: 958.28e3,
    6: 10.623e6,
    7: -2.7780e6,
    8: -31.625e6,
}  # c_3 of the negative set is missing in the seed
_T314_BP = (-117.85, 4315.6, -222.42, -69.371e3, 9960.6, 637.92e3, -82.360e3, -1.8565e6, 160.92e3)
_T314_CP = (-326.63, 9308.9, -14.651e3, -161.68e3, -278.95e3, 1.4131e6, 2.1054e6, -4.0640e6, -5.4088e6)
_T314_BN = (-116.07, 3455.7, -2344.5, -42.468e3, 56.155e3, 363.02e3, -520.22e3, -1.0018e6, 1.5178e6)
_T314_CN = (365.55, 8962.3, 15.878e3, -147.56e3, 305.33e3, 1.2800e6, -2.5316e6, -3.6935e6, 7.1070e6)
POLYNOMIAL_RESOLUTION = (
    "Units SI (v in m/s: b_1 ~ 4300 N s/m matches the Bingham c). Column sets as printed "
    "(positive set left). Check of the set assignment: at v = 0 and 1 A the Table 3-14 "
    "'positive acceleration' set gives -444 N and the negative set +250 N, i.e. positive "
    "acceleration is the LOWER loop as Ch. 2.6.3.2.1 states (counter-clockwise hysteresis, "
    "Ch. 3.1); for Table 3-13 the positive-displacement set is the upper loop (x > 0 <=> "
    "acceleration < 0 on a sinusoid), also consistent. Table 3-14 prints rows i = 0..8 "
    "although the text says n = 7: all nine printed rows are used."
)

POLYNOMIAL_VALIDITY = (
    "Table 3-14 as printed: dF/dI = sum c_i v^i has the physical sign (> 0 in extension, < 0 in "
    "compression) only for v < 0.174 m/s in the positive-acceleration set (and it is also "
    "negative for 0 <= v < 0.038 m/s, the pre-yield lag of the lower loop) and for v > -0.163 "
    "m/s in the negative set; beyond that more current gives LESS force magnitude (e.g. "
    "v = 0.3 m/s, positive set: F = 459 - 1752 I N; negative set: 401 + 3896 I N). The two sets "
    "mirror each other (F_pos(v) ~ -F_neg(-v)), so this is the fitted polynomial, not an "
    "extraction error; it is consistent with the over-prediction the seed reports on Random #2 "
    "(940 N, Ch. 3.2.4). Eq. 21 + clamping still returns the current in [0, I_max] whose model "
    "force is closest to the demand (the model is linear in I)."
)

# ----------------------------------------------------------------------------------------- BLS
_T315 = (
    157.06e3,
    -313.57e3,
    159.15e3,
    -18.029e3,
    -30.1617,
    -6.3392e3,
    9.9857e3,
    64.238e3,
    -116.39e3,
    58.754e3,
    288.5603,
    -393.86e3,
    825.99e3,
    -461.50e3,
    -136.5418,
)
_T316 = (
    14.880e3,
    -20.725e3,
    8.9593e3,
    -19.626e3,
    -67.7292,
    -10.181e3,
    8.7908e3,
    55.081e3,
    -110.07e3,
    63.683e3,
    453.7338,
    -321.79e3,
    638.55e3,
    -366.14e3,
    -127.6843,
)
BLS_RESOLUTION = (
    "Not scrambled (parameter names printed beside values). SI. The history terms (t-1, t-2) "
    "make the numbers specific to the 500 Hz sampling of the test rig (Ch. 3.1): do not use "
    "them at another sample rate. Table 3-16's RMS/NRMS imply F_max = 2844 N, above the "
    "1.75 A maximum of its six-current data set (about 2.75 kN from Table 3-14): unexplained."
)


# ------------------------------------------------------------------------------------ builders
def bingham_table_3_2() -> Preset:
    models = {i: BinghamModel(fc_n=r[0], c_ns_per_m=r[1], f0_n=r[2]) for i, r in _T32.items()}
    errs = {"sinusoid": {i: SeedError(r[3], r[4]) for i, r in _T32.items()}}
    return Preset(
        "bingham_table_3_2",
        "3-2",
        SINUSOID,
        models,
        errs,
        "Fc, c, F0 as printed; check: peak 1503 N vs 1452 N (0.50 A).",
    )


def modified_bingham_table_3_3() -> Preset:
    models = {
        i: ModifiedBinghamModel(fc_n=r[0], b_s_per_m=r[1], c_ns_per_m=r[2], f0_n=r[3], delay_s=r[6])
        for i, r in _T33.items()
    }
    errs = {"sinusoid": {i: SeedError(r[4], r[5]) for i, r in _T33.items()}}
    return Preset(
        "modified_bingham_table_3_3",
        "3-3",
        SINUSOID,
        models,
        errs,
        "Fc, b, c, F0 as printed (header legible); delays from Ch. 3.2.1.",
    )


def modified_bingham_table_3_4() -> Preset:
    models = {
        i: ModifiedBinghamModel(fc_n=r[0], b_s_per_m=r[1], c_ns_per_m=r[2], f0_n=r[3], delay_s=r[6])
        for i, r in _T34.items()
    }
    errs = {
        "random1": {i: SeedError(r[4], r[5]) for i, r in _T34.items()},
        "random2": {i: SeedError(r[7], r[8]) for i, r in _T34.items()},
    }
    return Preset(
        "modified_bingham_table_3_4",
        "3-4",
        RANDOM1,
        models,
        errs,
        "As printed; Random #2 errors and delays from Table 3-5.",
    )


def bouc_wen_seed_rows(table: str) -> tuple[np.ndarray, np.ndarray]:
    """(levels [A], rows (n, 8)) in SEED units and SEED_BOUC_WEN_COLUMNS order."""
    src = {"table_3_6": _T36, "table_3_7": _T37}.get(table)
    if src is None:
        raise ConfigError(f"bouc_wen table {table!r}; expected 'table_3_6' or 'table_3_7'")
    levels = np.array(sorted(src))
    return levels, np.array([src[i][:8] for i in levels], dtype=float)


def seed_bouc_wen_to_si(rows: np.ndarray) -> np.ndarray:
    """Seed-unit rows (SEED_BOUC_WEN_COLUMNS) -> kernels table (TABLE_COLUMNS, SI).

    x_mm = 1000 x, v_mm = 1000 v: c, k [N s/mm, N/mm] x1000 -> [N s/m, N/m]; in dz/dt every
    term is proportional to v, so A, beta, gamma [1/mm] x1000 -> [1/m]; alpha, n, F0 and z unchanged."""
    c, k, al, g, b, n, a, f0 = (rows[:, j] for j in range(8))
    return np.stack([c * 1e3, k * 1e3, al, a * 1e3, b * 1e3, g * 1e3, n, f0], axis=1)


def bouc_wen_table_si(table: str = "table_3_7") -> tuple[np.ndarray, np.ndarray]:
    """(levels, table) in SI for :mod:`baja_control.damper.kernels`."""
    levels, rows = bouc_wen_seed_rows(table)
    return levels, seed_bouc_wen_to_si(rows)


def bouc_wen_model(table: str = "table_3_7") -> BoucWenModel:
    """Current-interpolated Bouc-Wen model (SI) from Table 3-6 or 3-7."""
    levels, t = bouc_wen_table_si(table)
    return BoucWenModel(
        levels_a=tuple(levels),
        **{
            name: tuple(t[:, j])
            for j, name in enumerate(
                ("c_ns_per_m", "k_n_per_m", "alpha_n", "a_per_m", "beta_per_m", "gamma_per_m", "n", "f0_n")
            )
        },
    )


def bouc_wen_preset(table: str = "table_3_7") -> Preset:
    levels, _t = bouc_wen_table_si(table)
    full = bouc_wen_model(table)
    models = {
        float(i): BoucWenModel(
            levels_a=(float(i),), **{k: (v[j],) for k, v in full.to_mapping().items() if k != "levels_a"}
        )
        for j, i in enumerate(levels)
    }
    src = {"table_3_6": _T36, "table_3_7": _T37}[table]
    key = "sinusoid" if table == "table_3_6" else "random1"
    errs = {key: {i: SeedError(r[8], r[9]) for i, r in src.items()}}
    if table == "table_3_7":  # Table 3-8 (Random #2) is not in the extracted text; only its maximum (Table 3-18)
        errs["random2_max"] = {ALL_CURRENTS: SeedError(311.11, 10.67)}
    return Preset(
        f"bouc_wen_{table}",
        table[6:].replace("_", "-"),
        SINUSOID if key == "sinusoid" else RANDOM1,
        models,
        errs,
        BOUC_WEN_RESOLUTION,
        units="SI (converted from the seed's mm units)",
    )


def kwok_table_3_9() -> Preset:
    models = {
        i: KwokModel(c_ns_per_m=r[0], k_n_per_m=r[1], alpha_n=r[2], beta_s_per_m=r[3], delta=r[4], f0_n=r[5])
        for i, r in _T39.items()
    }
    errs = {"sinusoid": {i: SeedError(r[6], r[7]) for i, r in _T39.items()}}
    return Preset("kwok_table_3_9", "3-9 (printed '3-10')", SINUSOID, models, errs, KWOK_RESOLUTION)


def kwok_random1_errors() -> Mapping[str, Mapping[float, SeedError]]:
    """Table 3-11 (the parameters of those Random #1 fits are not in the seed)."""
    return {
        "random1": {i: SeedError(r[0], r[1]) for i, r in _T311.items()},
        "random2": {i: SeedError(r[2], r[3]) for i, r in _T311.items()},
    }


def seed_off_state_model() -> KwokModel:
    """0 A off-state Kwok model, FITTED BY US to synthetic data (see OFF_STATE_KWOK_FITTED)."""
    return KwokModel(**OFF_STATE_KWOK_FITTED)


def polynomial_table_3_12() -> Preset:
    m = PolynomialModel(b_pos=_T312_B, c_pos=_T312_C)
    return Preset(
        "polynomial_table_3_12",
        "3-12",
        SINUSOID,
        {ALL_CURRENTS: m},
        {"sinusoid": {ALL_CURRENTS: SeedError(316.50, 12.57)}},
        POLYNOMIAL_RESOLUTION,
    )


def polynomial_table_3_13(c3_negative: float | None = None) -> Preset:
    """Table 3-13 (split by displacement sign). The seed does not print c_3 of the negative
    set: pass it explicitly (e.g. from your own data with fitting.fit_missing_coefficient on
    ``polynomial_table_3_13(c3_negative=0.0)``); without it this raises ConfigError."""
    if c3_negative is None:
        raise ConfigError(
            "polynomial_table_3_13: c_3 of the negative-displacement set is missing in the seed "
            "(Table 3-13); pass c3_negative=<value in N s^3/(A m^3)> from your own fit"
        )
    cn = tuple(_T313_CN_KNOWN.get(i, float(c3_negative)) for i in range(9))
    m = PolynomialModel(b_pos=_T313_BP, c_pos=_T313_CP, b_neg=_T313_BN, c_neg=cn, split="displacement")
    return Preset(
        "polynomial_table_3_13",
        "3-13",
        SINUSOID,
        {ALL_CURRENTS: m},
        {"sinusoid": {ALL_CURRENTS: SeedError(195.49, 7.76)}},
        POLYNOMIAL_RESOLUTION + f" c_3 (negative set) = {c3_negative} supplied by the caller.",
    )


def polynomial_table_3_14() -> Preset:
    m = PolynomialModel(b_pos=_T314_BP, c_pos=_T314_CP, b_neg=_T314_BN, c_neg=_T314_CN, split="acceleration")
    errs = {"random1": {ALL_CURRENTS: SeedError(377.53, 13.71)}, "random2": {ALL_CURRENTS: SeedError(940.48, 31.69)}}
    return Preset("polynomial_table_3_14", "3-14", RANDOM1, {ALL_CURRENTS: m}, errs, POLYNOMIAL_RESOLUTION)


def seed_polynomial_model() -> PolynomialModel:
    """Table 3-14: the model the seed inverts in the vehicle study (Ch. 5.2.3)."""
    return polynomial_table_3_14().models[ALL_CURRENTS]  # type: ignore[return-value]


def bls_table_3_15() -> Preset:
    return Preset(
        "bls_table_3_15",
        "3-15",
        SINUSOID,
        {ALL_CURRENTS: BLSModel(theta=_T315)},
        {"sinusoid": {ALL_CURRENTS: SeedError(287.03, 11.40)}},
        BLS_RESOLUTION,
    )


def bls_table_3_16() -> Preset:
    return Preset(
        "bls_table_3_16",
        "3-16",
        RANDOM1,
        {ALL_CURRENTS: BLSModel(theta=_T316)},
        {"random1": {ALL_CURRENTS: SeedError(344.99, 12.13)}, "random2": {ALL_CURRENTS: SeedError(436.52, 14.86)}},
        BLS_RESOLUTION,
    )


PRESETS = {
    "bingham_table_3_2": bingham_table_3_2,
    "modified_bingham_table_3_3": modified_bingham_table_3_3,
    "modified_bingham_table_3_4": modified_bingham_table_3_4,
    "bouc_wen_table_3_6": lambda: bouc_wen_preset("table_3_6"),
    "bouc_wen_table_3_7": lambda: bouc_wen_preset("table_3_7"),
    "kwok_table_3_9": kwok_table_3_9,
    "polynomial_table_3_12": polynomial_table_3_12,
    "polynomial_table_3_14": polynomial_table_3_14,
    "bls_table_3_15": bls_table_3_15,
    "bls_table_3_16": bls_table_3_16,
}
