"""Figures in the style of the seed's Ch. 5: ride surfaces over (c_fac, G) (Fig. 5-6 to 5-9)
and handling time traces per setting (Fig. 5-18 to 5-22)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import ConfigError
from baja_sim.studies.runner import grid_table, load_trace

#: The passive factor's axis label: the value --c-fac takes (0..1), not a percentage.
C_FAC_LABEL = "passive damping factor c_fac [1] (--c-fac, 0..1)"

RIDE_PANELS = (
    ("weighted_rms_wb", None, "weighted RMS body a_z (Wb) [m/s^2]", "wb"),
    ("wheel_rms_lp20hz", 3, "RMS rear-right wheel a_z (20 Hz LP) [m/s^2]", "wheel_rr"),
)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path, tool: str = "sweep", option: str = "--out") -> str:
    """Lay out, write (90 dpi) and close ``fig``; the path written. A file there that ``tool``
    did not write is refused (:func:`baja_sim.owned_files.claim`)."""
    from baja_sim.owned_files import claim

    try:
        claim(path, tool, option=option)
    except (ConfigError, OSError):
        _plt().close(fig)
        raise
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    _plt().close(fig)
    return str(path)


def ride_figures(records: Sequence[dict], out_dir: Path, title: str, option: str = "--out") -> list[str]:
    """Heatmap and 3-D surface per metric (body Wb as Fig. 5-6/5-8, RR wheel as Fig. 5-7/5-9)."""
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    files = []
    for metric, corner, label, tag in RIDE_PANELS:
        cf, gs, Z = grid_table(records, metric, corner)
        fig = plt.figure(figsize=(12, 4.8))
        ax = fig.add_subplot(1, 2, 1)
        # c_fac as the --c-fac option takes it: a fraction 0..1 of the baseline passive damping
        im = ax.pcolormesh(gs, cf, Z, shading="nearest", cmap="viridis")
        fig.colorbar(im, ax=ax, label=label)
        i, j = np.unravel_index(np.nanargmin(Z), Z.shape)
        ax.plot(gs[j], cf[i], "r*", ms=12, label=f"min {Z[i, j]:.3f} (G={gs[j]:g} N s/m, c_fac {cf[i]:g})")
        ax.set_xlabel("control gain G [N s/m] (--gains)")
        ax.set_ylabel(C_FAC_LABEL)
        ax.legend(loc="upper right", fontsize=8)
        if len(cf) > 1 and len(gs) > 1:
            ax3 = fig.add_subplot(1, 2, 2, projection="3d")
            GG, CC = np.meshgrid(gs, cf)
            ax3.plot_surface(GG, CC, Z, cmap="viridis", linewidth=0, antialiased=True)
            ax3.set_xlabel("G [N s/m]")
            ax3.set_ylabel("c_fac [1]")
            ax3.set_zlabel(f"{metric} {label[label.index('[') :]}" if "[" in label else metric)
        fig.suptitle(title)
        files.append(_save(fig, out_dir / f"ride_{tag}.png", option=option))
    return files


def handling_figures(
    records: Sequence[dict],
    sweep_dir: Path,
    out_dir: Path,
    title: str,
    prefix: str = "handling",
    option: str = "--out",
    course: Any = None,
) -> list[str]:
    """Angles, rates, tyre forces, path, accelerations vs time, one line per setting (a legend
    on every panel); the path with the manoeuvre's ``course`` (:class:`baja_sim.maneuvers.Course`:
    cones and reference line)."""
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = []
    for r in records:
        tr = load_trace(sweep_dir, r)
        if tr is not None:
            runs.append((f"c_fac {r['c_fac']:g} + G {r['gain_nspm']:g} N s/m", tr))
    if not runs:
        return []
    files = []
    deg = np.degrees
    panels = [
        (
            "angles",
            "Fig. 5-18: pitch, roll, yaw [deg]",
            [
                ("pitch [deg]", lambda t: deg(t["euler_rad"][:, 1])),
                ("roll [deg]", lambda t: deg(t["euler_rad"][:, 0])),
                ("yaw [deg]", lambda t: deg(t["euler_rad"][:, 2] - t["euler_rad"][0, 2])),
            ],
        ),
        (
            "rates",
            "Fig. 5-19: pitch, roll, yaw rates [deg/s]",
            [
                ("pitch rate [deg/s]", lambda t: deg(t["angular_velocity_body_radps"][:, 1])),
                ("roll rate [deg/s]", lambda t: deg(t["angular_velocity_body_radps"][:, 0])),
                ("yaw rate [deg/s]", lambda t: deg(t["angular_velocity_body_radps"][:, 2])),
            ],
        ),
        (
            "tyre_forces",
            "Fig. 5-20: vertical tyre forces [N]",
            [
                (f"{c} Fz [N]", (lambda k: lambda t: t["tyre_vertical_force_n"][:, k])(i))
                for i, c in enumerate(("FL", "FR", "RL", "RR"))
            ],
        ),
        (
            "accel",
            "Fig. 5-22: accelerations at the CoM [g]",
            [
                ("a_x [g]", lambda t: t["accel_body_mps2"][:, 0] / 9.80665),
                ("a_y [g]", lambda t: t["accel_body_mps2"][:, 1] / 9.80665),
            ],
        ),
    ]
    for tag, head, rows in panels:
        fig, axs = plt.subplots(len(rows), 1, figsize=(9, 2.3 * len(rows) + 0.8), sharex=True)
        axs = np.atleast_1d(axs)
        for ax, (name, fn) in zip(axs, rows):
            for label, tr in runs:
                ax.plot(tr["time_s"], fn(tr), label=label, lw=1)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
            if len(runs) > 1:
                ax.legend(fontsize=6, ncol=3)
        axs[-1].set_xlabel("t [s]")
        fig.suptitle(f"{title} - {head}")
        files.append(_save(fig, out_dir / f"{prefix}_{tag}.png", option=option))
    fig, ax = plt.subplots(figsize=(9, 4))
    for label, tr in runs:
        ax.plot(tr["position_m"][:, 0], tr["position_m"][:, 1] - tr["position_m"][0, 1], label=label, lw=1)
    if course is not None:
        ax.plot(course.reference_x_m, course.reference_y_m, "k--", lw=0.8, label="reference")
        if course.cones_m:
            cones = np.asarray(course.cones_m, dtype=float)
            ax.plot(cones[:, 0], cones[:, 1], "^", color="orange", ms=6, ls="none", label="cones", gid="cones")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("lateral Y [m]")
    ax.set_title(f"{title} - Fig. 5-21: path" + (f" ({course.description})" if course is not None else ""))
    ax.legend(fontsize=7, ncol=3)
    ax.grid(alpha=0.3)
    files.append(_save(fig, out_dir / f"{prefix}_path.png", option=option))
    return files
