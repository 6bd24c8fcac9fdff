"""PNG figures in the spirit of the seed's Fig. 3-3/3-4 (loops per current) and of the
measured-vs-model overlays (Fig. 3-14, 3-21), drawn from SYNTHETIC reference-damper data."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from baja_control.damper import fitting
from baja_sim.damper_lab import excitation
from baja_sim.damper_lab.reference_damper import ReferenceDamper
from baja_sim.damper_lab.study import SIX_CURRENTS


def make_plots(out_dir: str | Path, quick: bool = False) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    damper = ReferenceDamper(seed=1)
    t, x, v = excitation.sinusoid(0.030, 2.0, 2.0 if quick else 4.0)
    files = []
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    runs = {}
    for i in SIX_CURRENTS:
        rec = damper.run(t, x, v, i)
        damper.rest(60.0)
        runs[i] = fitting.prepare(rec.time_s, rec.displacement_m, rec.current_a, rec.force_n, name=f"sin@{i}A")
        last = t >= t[-1] - 0.5  # the last cycle
        a1.plot(1e3 * x[last], rec.force_n[last], label=f"{i:.2f} A")
        a2.plot(runs[i].velocity_mps[last], rec.force_n[last], label=f"{i:.2f} A")
    a1.set(xlabel="displacement [mm] (extension +)", ylabel="force [N] (tension +)")
    a2.set(xlabel="velocity [m/s]", ylabel="force [N]")
    a1.legend(fontsize=8, title="coil current")
    a2.legend(fontsize=8, title="coil current")
    fig.suptitle("SYNTHETIC reference damper, 30 mm / 2 Hz sinusoid (cf. seed Fig. 3-3/3-4)")
    fig.tight_layout()
    p = out / "damper_loops_sinusoid.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    files.append(str(p))

    # overlays: per-level Bouc-Wen and Kwok at 1.25 A, polynomial (split) on the six currents
    s = runs[1.25]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    ax[0].plot(s.velocity_mps, s.force_n, "k.", ms=2, label="synthetic 'measured'")
    for name in ("bouc_wen", "kwok", "modified_bingham"):
        res = fitting.fit_model(name, s)
        ax[0].plot(s.velocity_mps, res.predicted_n, lw=1, label=f"{name} (NRMS {res.nrms_pct:.1f} %)")
    ax[0].set(xlabel="velocity [m/s]", ylabel="force [N]", title="1.25 A, fitted per level")
    ax[0].legend(fontsize=8)
    six = [runs[i] for i in SIX_CURRENTS]
    res = fitting.fit_polynomial(six, order=8, split="displacement")
    f = np.concatenate([r.force_n for r in six])
    ax[1].plot(f, "k", lw=0.8, label="synthetic 'measured'")
    ax[1].plot(res.predicted_n, "r", lw=0.8, label=f"polynomial split (NRMS {res.nrms_pct:.1f} %)")
    ax[1].set(xlabel="sample (six currents concatenated)", ylabel="force [N]", title="current-dependent")
    ax[1].legend(fontsize=8)
    fig.suptitle("SYNTHETIC data: measured vs model")
    fig.tight_layout()
    p = out / "damper_model_overlays.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    files.append(str(p))
    return files
