"""Write identified parameters as a config fragment and plot the fits (PNG, Agg).

The fragment is a ROS 2 parameter file (``/vehicle_simulator:
ros__parameters: ...``) holding only keys that exist in
:class:`baja_sim.vehicle_params.VehicleParams`, each with a comment naming the
measurement file(s) it came from, so it can be merged into
``config/vehicle.yaml`` or passed as an extra ``--vehicle`` (``baja ride``, ``baja
graph run``, ...: laid over the car, later files win). The damper
curve is resampled onto the simulator's ``passive_damper.velocities_mps``
breakpoints; the full-resolution spring and damper tables, which have no
schema key, go into a separate section ``/identified_spring_damper`` in the
same file, which the vehicle node ignores (see docs/identify.md).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baja_sim.identify.cg import CgResult
from baja_sim.identify.inertia import InertiaResult, fit_oscillation
from baja_sim.identify.unit import UnitResult, resample_damper
from baja_sim.vehicle_params import VehicleParams

NODE = "vehicle_simulator"
CURVES_SECTION = "identified_spring_damper"


def yaml_float(value: float, digits: int = 6) -> str:
    """A float literal ROS 2 and PyYAML both read as a double (always has a '.')."""
    text = np.format_float_positional(float(value), precision=digits, unique=True, fractional=False, trim="0")
    return text if "." in text else text + ".0"


def _yaml_list(values: Iterable[float], digits: int = 6) -> str:
    return "[" + ", ".join(yaml_float(v, digits) for v in values) + "]"


def _bool_list(values: Iterable[bool]) -> str:
    return "[" + ", ".join("true" if v else "false" for v in values) + "]"


def _header(tool: str, sources: Sequence[str], method: str) -> list[str]:
    return [
        f"# Identified by `baja identify {tool}` ({method})",
        "# from: " + ", ".join(sources),
        "# Merge into config/vehicle.yaml, or pass as an extra --vehicle (later files win).",
    ]


def cg_yaml(res: CgResult) -> str:
    src = res.source
    lines = _header("cg", [src], "tilt test, seed Ch. 4.2.1 eq. 43")
    lines += [
        f"/{NODE}:",
        "  ros__parameters:",
        "    mass:",
        f"      sprung_mass_kg: {yaml_float(res.mass_kg)}  # kg, tilted mass stated in {src}",
        f"      cg_from_front_pivot_m: {yaml_float(res.b_m, 5)}  # m, {src}, eq. 43 at theta = 0",
        (
            f"      cg_height_m: {yaml_float(res.h_m, 5)}  # m, {src}, +-{res.h_uncertainty_m * 1e3:.1f} mm "
            f"(half range over {res.angles_deg.size} angles; converged: {str(res.converged).lower()})"
        ),
    ]
    if res.pivot_height_m == 0.0:
        lines.append(
            "      # cg_height_m is above the PIVOT AXIS (no pivot_height_m in the data); "
            "the model expects height above ground"
        )
    return "\n".join(lines) + "\n"


def inertia_yaml(res: InertiaResult) -> str:
    sources = [r.source for r in res.runs]
    lines = _header("inertia", sources, "spring-pivot oscillation, seed Ch. 4.2.2 eq. 44-53")
    lines += [
        f"/{NODE}:",
        "  ros__parameters:",
        "    mass:",
        (
            f"      {res.axis}_inertia_kgm2: {yaml_float(res.inertia_kgm2, 5)}  # kg m^2, mean of "
            f"{len(res.runs)} runs (std {res.inertia_std_kgm2:.2f}) from the files above"
        ),
    ]
    return "\n".join(lines) + "\n"


def _schema_has(group: str, key: str) -> bool:
    """Whether VehicleParams has ``group.key`` (the schema grows while tools stay usable)."""
    fields = {f.name: f for f in dataclasses.fields(VehicleParams)}
    if group not in fields:
        return False
    return key in {f.name for f in dataclasses.fields(fields[group].metadata["baja_group"])}


def default_damper_breakpoints() -> tuple[float, ...] | None:
    """passive_damper.velocities_mps of the schema defaults, or None if the schema has none."""
    if not _schema_has("passive_damper", "velocities_mps"):
        return None
    return tuple(VehicleParams().passive_damper.velocities_mps)


def unit_yaml(res: UnitResult, damper_breakpoints_mps: Sequence[float] | None = None) -> str:
    """Fragment for one unit: spring preload and gas column, the damper table of that corner
    at the simulator's velocity breakpoints (``damper_breakpoints_mps``, default: schema
    defaults), and the full-resolution curves in their own section."""
    sources = sorted({tr.source for tr in res.traces})
    p, d, s, g = res.preload, res.damper, res.spring, res.gas
    c = res.corner
    lines = _header("unit", sources, "spring-damper rig, seed Ch. 4.2.3")
    lines += [
        f"/{NODE}:",
        "  ros__parameters:",
        "    spring:",
        (
            f"      precharge_{c}_pa: {yaml_float(p.effective_precharge_pa, 5)}  # Pa, effective: "
            f"preload {p.measured_n:.1f} N at full extension / piston area (from {s.source}); "
            f"P*A check {p.expected_n:.1f} N, {100 * p.relative_error:+.1f} %"
        ),
    ]
    if _schema_has("spring", f"gas_column_{c}_m"):
        lines.append(
            f"      gas_column_{c}_m: {yaml_float(g.gas_column_m)}  # m, polytropic fit (n = "
            f"{g.polytropic_n:g}) to {g.points} spring-curve points of {s.source}, rms {g.rms_residual_n:.1f} N"
        )
    breakpoints = damper_breakpoints_mps if damper_breakpoints_mps is not None else default_damper_breakpoints()
    if breakpoints is not None and _schema_has("passive_damper", f"forces_{c}_n"):
        forces, beyond = resample_damper(d, breakpoints)
        flagged = [yaml_float(v, 4) for v, b in zip(breakpoints, beyond) if b]
        lines += [
            "    passive_damper:",
            f"      # at velocities_mps = {_yaml_list(breakpoints, 4)} (must match the config in use);",
            f"      # EXTRAPOLATED beyond the measured {d.max_measured_speed_mps:.3f} m/s at: "
            + (", ".join(flagged) if flagged else "none")
            + ".",
            "      # A measured curve is the real force: use curve_scale 1.0 with it (not written here).",
            f"      forces_{c}_n: {_yaml_list(forces)}  # N, peak-velocity points of the files above",
        ]
    lines += [
        "# Full-resolution curves (no VehicleParams key; the vehicle node ignores this section).",
        f"/{CURVES_SECTION}:",
        "  ros__parameters:",
        f"    {res.corner}:",
        f"      # spring: mean of compression and rebound branches of {s.source};",
        "      # displacement positive in extension, 0 = fully extended; force tension positive [N]",
        f"      spring_displacement_m: {_yaml_list(s.displacement_m, 5)}",
        f"      spring_force_n: {_yaml_list(s.force_n)}",
        "      # damper: force at peak velocities of each file (velocity positive in extension),",
        (
            f"      # friction {d.friction_extension_n:.1f} / {d.friction_compression_n:.1f} N near 0; points with "
            f"extrapolated = true lie beyond the measured {d.max_measured_speed_mps:.3f} m/s"
        ),
        f"      damper_velocity_mps: {_yaml_list(d.velocity_mps, 5)}",
        f"      damper_force_n: {_yaml_list(d.force_n)}",
        f"      damper_extrapolated: {_bool_list(d.extrapolated)}",
    ]
    return "\n".join(lines) + "\n"


#: First words of every fragment ``baja identify`` writes (:func:`_header`).
FRAGMENT_MARK = "# Identified by `baja identify"


def written_by_identify(path: Path) -> bool:
    """Whether the regular file ``path`` starts as a fragment of ``baja identify`` (its first line)."""
    if not path.is_file():
        return False
    try:
        with path.open("r", encoding="utf-8", errors="replace") as fh:
            return fh.read(len(FRAGMENT_MARK)) == FRAGMENT_MARK
    except OSError:
        return False


def write_text(path: str | Path, text: str, force: bool = False) -> Path:
    """Write a config fragment atomically; an existing file only with ``force`` (a fragment
    is a few lines: written over a whole vehicle file it would lose the rest). The refusal
    says whether the file is an earlier fragment of this command (possibly edited since)."""
    from baja_control.atomic import write_text_atomic
    from baja_control.errors import ConfigError

    target = Path(path)
    if not force and written_by_identify(target):
        raise ConfigError(
            f"--out: '{target}' already exists (a fragment an earlier baja identify wrote, perhaps edited "
            "since); expected a new file name, or --force to replace it"
        )
    return write_text_atomic(target, text, force=force, option="--out")


def _figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (8.0, 5.0)) -> tuple[Any, Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, ncols, figsize=size, squeeze=False)
    return plt, fig, axes


def plot_cg(res: CgResult, out_dir: str | Path) -> Path:
    plt, fig, ax = _figure()
    a = ax[0][0]
    a.plot(res.angles_deg, res.h_per_angle_m * 1e3, "o-", label="h per angle (eq. 43)")
    a.axhline(res.h_m * 1e3, color="k", label=f"weighted mean {res.h_m * 1e3:.1f} mm")
    a.axhspan(
        (res.h_m - res.h_uncertainty_m) * 1e3,
        (res.h_m + res.h_uncertainty_m) * 1e3,
        color="0.85",
        label=f"+-{res.h_uncertainty_m * 1e3:.1f} mm",
    )
    a.set_xlabel("lift angle [deg]")
    a.set_ylabel("CoM height [mm]")
    a.set_title(f"Tilt test: b = {res.b_m:.4f} m, h = {res.h_m:.4f} m ({Path(res.source).name})")
    a.legend()
    a.grid(True)
    path = Path(out_dir) / "identify_cg.png"
    return _save(plt, fig, path)


#: Unit of each oscillation column an inertia run may carry (:data:`baja_sim.identify.inertia.SIGNAL_COLUMNS`).
SIGNAL_UNITS = {"deflection_m": "m", "angle_rad": "rad", "angular_rate_radps": "rad/s"}


def plot_inertia(
    res: InertiaResult,
    tables_t_y: Sequence[tuple[str, np.ndarray, np.ndarray]],
    out_dir: str | Path,
    signal: str | None = None,
) -> Path:
    """Each run's trace with its fitted decay envelope, and the per-run inertia; ``signal``:
    the runs' oscillation column (its unit on the y axis)."""
    plt, fig, ax = _figure(1, 2, (12.0, 5.0))
    for (src, t, y), _run in zip(tables_t_y, res.runs):
        osc = fit_oscillation(t, y, src)
        tt = t - t[0]
        env = osc.amplitude * np.exp(-osc.log_decrement / osc.damped_period_s * tt)
        (line,) = ax[0][0].plot(tt, y, lw=0.6, label=Path(src).name)
        ax[0][0].plot(tt, osc.offset + env, "--", color=line.get_color(), lw=0.8)
    ax[0][0].set_xlabel("time [s]")
    ax[0][0].set_ylabel(f"{signal} [{SIGNAL_UNITS[signal]}]" if signal in SIGNAL_UNITS else "trace [as recorded]")
    ax[0][0].set_title("free decay and fitted envelope")
    ax[0][0].grid(True)
    if len(res.runs) <= 10:
        ax[0][0].legend(fontsize=7)
    vals = [r.inertia_axis_kgm2 for r in res.runs]
    ax[0][1].plot(range(1, len(vals) + 1), vals, "o")
    ax[0][1].axhline(
        res.inertia_kgm2, color="k", label=f"mean {res.inertia_kgm2:.2f} +- {res.inertia_std_kgm2:.2f} kg m^2"
    )
    ax[0][1].set_xlabel("run")
    ax[0][1].set_ylabel(f"I_{res.axis} about CoM [kg m^2]")
    ax[0][1].legend()
    ax[0][1].grid(True)
    return _save(plt, fig, Path(out_dir) / f"identify_inertia_{res.axis}.png")


def plot_unit(res: UnitResult, out_dir: str | Path) -> Path:
    plt, fig, ax = _figure(1, 2, (12.0, 5.0))
    s, d = res.spring, res.damper
    slow = min(res.traces, key=lambda tr: tr.peak_speed_mps)
    ax[0][0].plot(slow.x, slow.f, lw=0.4, color="0.7", label="slow stroke (raw)")
    ax[0][0].plot(s.displacement_m, s.compression_force_n, "v", ms=3, label="compression branch")
    ax[0][0].plot(s.displacement_m, s.rebound_force_n, "^", ms=3, label="rebound branch")
    ax[0][0].plot(s.displacement_m, s.force_n, "k-", label="spring curve (mean)")
    ax[0][0].plot([0.0], [-res.preload.expected_n], "rx", ms=10, label="-P*A (eq. 57-58)")
    ax[0][0].set_xlabel("displacement [m] (extension +)")
    ax[0][0].set_ylabel("force [N] (tension +)")
    ax[0][0].legend(fontsize=8)
    ax[0][0].grid(True)
    for tr in res.traces:
        ax[0][1].plot(tr.v, tr.f - s(tr.x), lw=0.3, color="0.8")
    meas = ~d.extrapolated
    ax[0][1].plot(d.velocity_mps[meas], d.force_n[meas], "ko-", label="peak-velocity points")
    label: str | None = "extrapolated (beyond measured)"
    for end, inner in ((0, 1), (-1, -2)):
        if d.extrapolated[end]:
            ax[0][1].plot(d.velocity_mps[[end, inner]], d.force_n[[end, inner]], "r--", label=label)
            label = None
    ax[0][1].set_xlabel("velocity [m/s] (extension +)")
    ax[0][1].set_ylabel("damper force [N] (tension +)")
    ax[0][1].legend(fontsize=8)
    ax[0][1].grid(True)
    return _save(plt, fig, Path(out_dir) / f"identify_unit_{res.corner}.png")


def _save(plt: Any, fig: Any, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
