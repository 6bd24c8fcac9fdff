"""The model comparison of the seed's Ch. 3.2-3.3 (Tables 3-18..3-20) on SYNTHETIC data.

The reference damper (:mod:`reference_damper`) is "measured" with the 30 mm / 2 Hz sinusoid
and the two random signals at the seed's currents; every model is fitted on a development
signal and evaluated on a test signal. Per-level models report the maximum RMS and the maximum
NRMS over the current levels, as Table 3-18 does. ``seed_nrms_pct`` is the seed's figure for
the same model/signal pair (None where the seed gives none).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.damper import fitting
from baja_control.damper.metrics import nrms_error_pct, rms_error
from baja_control.damper.models import recursive
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import ReferenceDamper

SIX_CURRENTS = (0.0, 0.25, 0.5, 0.75, 1.25, 1.75)  # seed Ch. 3.2.4-3.2.6
RANDOM_CURRENTS = tuple(np.round(np.arange(0.0, 2.01, 0.25), 2))  # Tables 3-4, 3-7, 3-11
SIN_LEVEL_CURRENTS = (0.5, 1.75)  # Tables 3-2, 3-3, 3-6, 3-9

#: seed NRMS [%] per (model, development, test) (Tables 3-11, 3-12..3-17, 3-18, 3-20)
SEED_NRMS = {
    ("bingham", "sinusoid", "sinusoid"): 19.99,
    ("modified_bingham", "sinusoid", "sinusoid"): 3.97,
    ("modified_bingham", "random1", "random1"): 15.82,
    ("modified_bingham", "random1", "random2"): 15.71,
    ("bouc_wen", "sinusoid", "sinusoid"): 5.74,
    ("bouc_wen", "random1", "random1"): 11.25,
    ("bouc_wen", "random1", "random2"): 10.67,
    ("kwok", "sinusoid", "sinusoid"): 3.65,
    ("kwok", "random1", "random1"): 24.67,
    ("kwok", "random1", "random2"): 22.82,
    ("kwok_0a", "random1", "random1"): 3.47,
    ("kwok_0a", "random1", "random2"): 2.97,
    ("polynomial", "sinusoid", "sinusoid"): 12.57,
    ("polynomial_split", "sinusoid", "sinusoid"): 7.76,
    ("polynomial_split", "random1", "random1"): 13.71,
    ("polynomial_split", "random1", "random2"): 31.69,
    ("bls", "sinusoid", "sinusoid"): 11.40,
    ("bls", "random1", "random1"): 12.13,
    ("bls", "random1", "random2"): 14.86,
    ("lms_measured", "sinusoid", "sinusoid"): 3.52,
    ("lms_measured", "random1", "random1"): 4.15,
    ("lms_measured", "random1", "random2"): 4.11,
    ("lms_calculated", "sinusoid", "sinusoid"): 11.93,
}


@dataclass(frozen=True)
class StudyConfig:
    sinusoid_duration_s: float = 5.0
    random_duration_s: float = 10.0
    random_currents: tuple[float, ...] = RANDOM_CURRENTS
    rest_s: float = 60.0  # cooling pause between runs
    seed: int = 1

    @classmethod
    def quick(cls) -> StudyConfig:
        return cls(sinusoid_duration_s=2.0, random_duration_s=4.0, random_currents=(0.0, 0.5, 1.75))


def measure(cfg: StudyConfig) -> dict[str, dict[float, fitting.Series]]:
    """Synthetic test program: signal name -> current -> prepared Series."""
    damper = ReferenceDamper(seed=cfg.seed)
    signals = {
        "sinusoid": (
            excitation.sinusoid(0.030, 2.0, cfg.sinusoid_duration_s),
            sorted(set(SIX_CURRENTS) | set(SIN_LEVEL_CURRENTS)),
        ),
        "random1": (
            excitation.random_displacement("random1", cfg.random_duration_s),
            sorted(set(SIX_CURRENTS) | set(cfg.random_currents)),
        ),
        "random2": (
            excitation.random_displacement("random2", cfg.random_duration_s),
            sorted(set(SIX_CURRENTS) | set(cfg.random_currents)),
        ),
    }
    out: dict[str, dict[float, fitting.Series]] = {}
    for name, ((t, x, v), currents) in signals.items():
        out[name] = {}
        for i in currents:
            rec = damper.run(t, x, v, float(i))
            damper.rest(cfg.rest_s)
            out[name][float(i)] = fitting.prepare(
                rec.time_s, rec.displacement_m, rec.current_a, rec.force_n, name=f"{name}@{i:g}A"
            )
    return out


def _row(model: str, dev: str, test: str, rms: float, nrms: float) -> dict[str, Any]:
    return {
        "model": model,
        "development_signal": dev,
        "test_signal": test,
        "rms_n": float(rms),
        "nrms_pct": float(nrms),
        "seed_nrms_pct": SEED_NRMS.get((model, dev, test)),
    }


def save_data(data: dict[str, dict[float, fitting.Series]], out_dir: str | Path) -> list[str]:
    """Write each synthetic run as ``<signal>_<current>A.csv`` (labelled SYNTHETIC)."""
    from baja_control.damper import io
    from baja_sim.damper_lab.reference_damper import SYNTHETIC_LABEL

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for sig, runs in data.items():
        for i, s in runs.items():
            p = out / f"{sig}_{i:.2f}A.csv"
            io.write_csv(
                p,
                s.time_s,
                s.displacement_m,
                s.current_a,
                s.force_n,
                comment=f"{SYNTHETIC_LABEL}\nsignal {sig}, nominal current {i:.2f} A",
            )
            files.append(str(p))
    return files


#: The current-dependent models fitted on the six concatenated current levels: (model, fit
#: options, development signals).
CURRENT_DEPENDENT_FITS: tuple[tuple[str, dict[str, Any], list[str]], ...] = (
    ("tanh", {}, ["sinusoid", "random1"]),
    ("polynomial", {"order": 7}, ["sinusoid", "random1"]),
    ("polynomial_split", {"order": 8, "split": "displacement"}, ["sinusoid"]),
    ("polynomial_split", {"order": 8, "split": "acceleration"}, ["random1"]),
    ("bls", {}, ["sinusoid", "random1"]),
)


def run_table(
    cfg: StudyConfig | None = None, progress: bool = True, save_dir: str | Path | None = None
) -> tuple[list[dict[str, Any]], dict[tuple[Any, ...], Any]]:
    """Rows of the comparison table and a dict of fitted models (for plots / the off state)."""
    from baja_sim.progress import progress_bar

    cfg = cfg or StudyConfig()
    data = measure(cfg)
    if save_dir is not None:
        save_data(data, save_dir)
    rows: list[dict[str, Any]] = []
    fitted: dict[tuple[Any, ...], Any] = {}  # (model, signal[, current]) -> fitted model
    per_level = [
        ("bingham", ["sinusoid"]),
        ("modified_bingham", ["sinusoid", "random1"]),
        ("kwok", ["sinusoid", "random1"]),
        ("bouc_wen", ["sinusoid", "random1"]),
    ]
    jobs = sum(len(SIN_LEVEL_CURRENTS if d == "sinusoid" else cfg.random_currents) for _, ds in per_level for d in ds)
    # one step per fitted level, per current-dependent model, and one for the recursive models
    bar = progress_bar(jobs + len(CURRENT_DEPENDENT_FITS) + 1, "damper table", "fit", enabled=progress)
    for model, devs in per_level:
        for dev in devs:
            levels = SIN_LEVEL_CURRENTS if dev == "sinusoid" else cfg.random_currents
            tests = ["sinusoid"] if dev == "sinusoid" else ["random1", "random2"]
            errs: dict[str, list[tuple[float, float]]] = {t: [] for t in tests}
            for i in levels:
                res = fitting.fit_model(model, data[dev][i])
                fitted[(model, dev, i)] = res.model
                for t in tests:
                    rms, nrms, _ = fitting.evaluate(res.model, data[t][i])
                    errs[t].append((rms, nrms))
                if model == "kwok" and dev == "random1" and i == 0.0:
                    for t in tests:
                        rows.append(_row("kwok_0a", dev, t, *fitting.evaluate(res.model, data[t][0.0])[:2]))
                bar.update(1)
            for t in tests:
                e = np.array(errs[t])
                rows.append(_row(model, dev, t, e[:, 0].max(), e[:, 1].max()))
    # current-dependent models on the six concatenated levels
    six = {s: [data[s][i] for i in SIX_CURRENTS] for s in data}
    for model, kw, devs in CURRENT_DEPENDENT_FITS:
        for dev in devs:
            res = fitting.fit_model(model, six[dev], **kw)
            fitted[(model, dev)] = res.model
            for t in ["sinusoid"] if dev == "sinusoid" else ["random1", "random2"]:
                rows.append(_row(model, dev, t, *fitting.evaluate(res.model, six[t])[:2]))
        bar.update(1)
    # recursive models, started from the BLS fits (Ch. 3.2.6)
    for dev, tests in (("sinusoid", ["sinusoid"]), ("random1", ["random1", "random2"])):
        theta0 = np.asarray(fitted[("bls", dev)].theta)
        for t in tests:
            phi, f = fitting.bls_rows(six[t])
            fh, _ = recursive.lms(phi, f, theta0, 0.2)
            rows.append(_row("lms_measured", dev, t, rms_error(fh, f), nrms_error_pct(fh, f)))
            if dev == t:
                fh, _ = recursive.projection(phi, f, theta0, 1.0, 1e-3)
                rows.append(_row("projection", dev, t, rms_error(fh, f), nrms_error_pct(fh, f)))
                fh, _ = recursive.rls(phi, f, theta0, 0.8, 1e4)  # lam = 1 - gamma_1 (seed eq. 32 note)
                rows.append(_row("rls", dev, t, rms_error(fh, f), nrms_error_pct(fh, f)))
            if dev == "sinusoid":
                fh, _ = recursive.lms_calculated(phi, theta0, 0.02)
                rows.append(_row("lms_calculated", dev, t, rms_error(fh, f), nrms_error_pct(fh, f)))
    bar.update(1)
    rows += seed_preset_rows(data, cfg.random_currents)
    bar.close()
    return rows, fitted


def seed_preset_rows(
    data: dict[str, dict[float, fitting.Series]], random_currents: Sequence[float]
) -> list[dict[str, Any]]:
    """The seed's own parameter sets evaluated on our SYNTHETIC data (development_signal
    'seed'): a check of the reference damper against the real one. Per-level presets report
    the maximum over their levels present in the data."""
    from baja_control.damper import presets as P

    rows: list[dict[str, Any]] = []

    def per_level(name: str, preset: P.Preset, test: str, seed_nrms: float) -> None:
        errs = []
        for i, m in preset.models.items():
            if i in data[test] and (test == "sinusoid" or i in random_currents):
                errs.append(fitting.evaluate(m, data[test][i])[:2])
        if errs:
            e = np.array(errs)
            rows.append(
                {
                    "model": name,
                    "development_signal": "seed",
                    "test_signal": test,
                    "rms_n": float(e[:, 0].max()),
                    "nrms_pct": float(e[:, 1].max()),
                    "seed_nrms_pct": seed_nrms,
                }
            )

    per_level("bingham[table_3_2]", P.bingham_table_3_2(), "sinusoid", 19.99)
    per_level("modified_bingham[table_3_3]", P.modified_bingham_table_3_3(), "sinusoid", 3.97)
    per_level("modified_bingham[table_3_4]", P.modified_bingham_table_3_4(), "random1", 15.82)
    per_level("modified_bingham[table_3_4]", P.modified_bingham_table_3_4(), "random2", 15.71)
    per_level("kwok[table_3_9]", P.kwok_table_3_9(), "sinusoid", 3.65)
    per_level("bouc_wen[table_3_6]", P.bouc_wen_preset("table_3_6"), "sinusoid", 5.74)
    six = {sig: [data[sig][i] for i in SIX_CURRENTS] for sig in data}
    for name, preset, test, seed_nrms in (
        ("polynomial[table_3_12]", P.polynomial_table_3_12(), "sinusoid", 12.57),
        ("polynomial_split[table_3_14]", P.polynomial_table_3_14(), "random1", 13.71),
        ("polynomial_split[table_3_14]", P.polynomial_table_3_14(), "random2", 31.69),
        ("bls[table_3_15]", P.bls_table_3_15(), "sinusoid", 11.40),
        ("bls[table_3_16]", P.bls_table_3_16(), "random1", 12.13),
        ("bls[table_3_16]", P.bls_table_3_16(), "random2", 14.86),
    ):
        rms, nrms, _ = fitting.evaluate(preset.models[P.ALL_CURRENTS], six[test])
        rows.append(
            {
                "model": name,
                "development_signal": "seed",
                "test_signal": test,
                "rms_n": float(rms),
                "nrms_pct": float(nrms),
                "seed_nrms_pct": seed_nrms,
            }
        )
    return rows


def fit_off_state(cfg: StudyConfig | None = None) -> fitting.FitResult:
    """The 0 A Kwok off-state model fitted to the synthetic Random #1 at 0 A (FITTED BY US)."""
    cfg = cfg or StudyConfig()
    damper = ReferenceDamper(seed=cfg.seed)
    t, x, v = excitation.random_displacement("random1", cfg.random_duration_s)
    rec = damper.run(t, x, v, 0.0)
    s = fitting.prepare(rec.time_s, rec.displacement_m, rec.current_a, rec.force_n, name="random1@0A")
    return fitting.fit_kwok(s)
