"""SYNTHETIC example inputs for the README's commands: ``baja examples DIR``.

No measured Baja data ship with baja, so the inputs the README's examples read are made
by the project's own generators, each file labelled SYNTHETIC in its header:

- ``run.csv`` / ``test.csv``: MR damper test runs (``time_s,displacement_m,current_a,force_n``)
  of the reference damper (:mod:`baja_sim.damper_lab`: Bouc-Wen of the dissertation's
  Table 3-7, coil heating, load-cell noise; 500 Hz as the eDAQ): a 30 mm 2 Hz sinusoid
  at 1 A for ``baja damper fit --data``, a random displacement at 1 A for ``--test``;
- ``drive.csv``: the sample drive of :mod:`baja_sim.bag.make_samples` (the bump test on a
  car with a stiffer rear damper, emulated sensors) in the raw units of
  ``config/channels/seed_edaq.yaml``, for ``baja bag import``;
- ``runs/pitch_run1..9.csv``: pitch oscillation runs of the bench of the dissertation's
  Ch. 4.2.2 (:func:`baja_sim.identify.synthetic.pivot_run`, Appendix A geometry) for
  ``baja identify inertia``.

Files already in DIR that this command did not write are never replaced
(:func:`baja_sim.owned_files.claim`); each file is written to a temporary name and renamed.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

TOOL = "examples"
#: The damper runs: amplitude [m], frequency [Hz] and length [s] of the sinusoid; current [A].
DAMPER_SINE = (0.030, 2.0, 4.0)
DAMPER_CURRENT_A = 1.0
DAMPER_RANDOM_S = 6.0
#: Pitch runs written (the dissertation's bench took nine).
PITCH_RUNS = 9
PITCH_TITLE = "pitch oscillation (SYNTHETIC, written by baja examples)"


def _write(path: Path, fill: Callable[[Path], object]) -> Path:
    """``fill(tmp)`` writes the file at a temporary name beside ``path``; then it is renamed."""
    from baja_sim.owned_files import claim

    claim(path, TOOL, option="DIR")
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        fill(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def damper_runs(directory: Path) -> list[Path]:
    from baja_control.damper import io
    from baja_sim.damper_lab import excitation
    from baja_sim.damper_lab.reference_damper import SYNTHETIC_LABEL, ReferenceDamper

    damper = ReferenceDamper(seed=1)
    out = []
    for name, (t, x, v) in (
        ("run.csv", excitation.sinusoid(*DAMPER_SINE)),
        ("test.csv", excitation.random_displacement("random1", DAMPER_RANDOM_S)),
    ):
        rec = damper.run(t, x, v, DAMPER_CURRENT_A)
        damper.rest(30.0)
        note = f"{SYNTHETIC_LABEL}\nwritten by baja examples: {name}, nominal current {DAMPER_CURRENT_A:g} A"

        def fill(p: Path, r: Any = rec, c: str = note) -> None:
            io.write_csv(p, r.time_s, r.displacement_m, r.current_a, r.force_n, comment=c)

        out.append(_write(directory / name, fill))
    return out


def drive(directory: Path) -> Path:
    from baja_control.params.paths import resolve_config
    from baja_sim.bag import make_samples as ms
    from baja_sim.bag.channel_map import load_channel_map

    cmap = load_channel_map(resolve_config("channels/seed_edaq.yaml"))
    t, ch = ms.synthetic_channels(ms.perturbed_vehicle())
    comments = [
        "SYNTHETIC DATA -- NOT MEASURED. Written by baja examples (the generator of baja_sim.bag.make_samples)",
        f"from the baja 12-DOF model with the rear passive damper curve x {ms.REAR_DAMPER_FACTOR},",
        f"bump test at {ms.SPEED_KMH:g} km/h, sensor emulation at 100 Hz; layout of config/channels/seed_edaq.yaml.",
    ]
    return _write(directory / "drive.csv", lambda p: ms.write_csv(p, t, ch, cmap, comments))


def pitch_runs(directory: Path, seed: int = 1) -> list[Path]:
    from baja_sim.identify.io import write_bench_csv
    from baja_sim.identify.synthetic import study_pitch_runs

    out = []
    for i, (cols, meta) in enumerate(study_pitch_runs(np.random.default_rng(seed), PITCH_RUNS)):

        def write(p: Path, c: Any = cols, m: Any = meta) -> None:
            write_bench_csv(p, c, m, PITCH_TITLE)

        out.append(_write(directory / "runs" / f"pitch_run{i + 1}.csv", write))
    return out


def write_examples(directory: str | Path, progress: Callable[[str], None] | None = None) -> list[Path]:
    """Write every example input into ``directory``; the paths written."""
    say = progress or (lambda _s: None)
    d = Path(directory)
    say("damper test runs (reference damper model)")
    files = damper_runs(d)
    say("bench pitch runs")
    files += pitch_runs(d)
    say("sample drive (12-DOF bump test; the first run compiles the model's kernels)")
    files.append(drive(d))
    return files
