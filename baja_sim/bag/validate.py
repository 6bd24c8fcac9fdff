"""Validation replay: drive the model with a measured drive's inputs, compare channel by channel.

As the seed's Ch. 4.5: the measured speed (VBox, or the CVT secondary speed through
the fixed reduction ratio) is the rear-axle speed program, the rack pot is the
steering program, the road is the drive's road when known (flat otherwise); the
model's sensors (20 Hz low-pass, no noise) are compared with the measured channels. A
``baja graph run`` bag is replayed on the run's own car, road and sensor settings.

Figures per channel (measured m, simulated s on the measured time stamps):

- ``peak_diff_pct`` = 100 (s_peak - m_peak) / |m_peak| for the largest value and
  ``valley_diff_pct`` = 100 (m_valley - s_valley) / |m_valley| for the smallest: both
  POSITIVE when the simulation overshoots (a higher peak, a deeper valley: the seed's
  "exceed the measured data by ..%"), both taken relative to a common baseline
  b = mean of the first ``baseline_s`` of the MEASURED channel (so a channel that sits
  on 1 g, or on a static stroke, is compared by its excursions, as the seed's plots);
- ``rms_error``: sqrt(mean((s - m)^2)) [channel SI unit];
- ``nrms``: rms_error / (max(m) - min(m)) [1];
- ``correlation``: Pearson coefficient [1] (None for a constant signal);
- ``lag_s``: the shift maximising the cross-correlation within +-``max_lag_s``; positive
  when the simulation LAGS the measurement (s(t) ~ m(t - lag)).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baja_control.errors import DataError

#: Channel groups for the report and the overlay plots.
GROUPS: dict[str, tuple[str, ...]] = {
    "damper_stroke": ("damper_stroke_fl", "damper_stroke_fr", "damper_stroke_rl", "damper_stroke_rr"),
    "body_rates": ("gyro_roll_rate", "gyro_pitch_rate", "gyro_yaw_rate"),
    "body_accel": tuple(
        f"body_accel_{loc}_{ax}" for loc in ("front_middle", "rear_left", "rear_middle") for ax in "xyz"
    ),
    "wheel_accel": ("wheel_accel_fl", "wheel_accel_fr", "wheel_accel_rl", "wheel_accel_rr"),
    "imu": (
        "imu_roll",
        "imu_pitch",
        "imu_yaw",
        "imu_roll_rate",
        "imu_pitch_rate",
        "imu_yaw_rate",
        "imu_accel_x",
        "imu_accel_y",
        "imu_accel_z",
    ),
    "extra": ("body_height", "vbox_speed", "cvt_secondary_speed", "steering_rack"),
}


def channel_metrics(
    t: np.ndarray, measured: np.ndarray, simulated: np.ndarray, baseline_s: float = 0.1, max_lag_s: float = 0.5
) -> dict[str, Any]:
    """The figures of the module docstring for one channel (uniform ``t`` [s])."""
    m = np.asarray(measured, dtype=float)
    s = np.asarray(simulated, dtype=float)
    if m.shape != s.shape or m.ndim != 1 or m.size < 3:
        raise DataError(f"channel_metrics: shapes {m.shape} and {s.shape}; expected equal 1-D arrays of >= 3 samples")
    dt = float(np.median(np.diff(t)))
    nb = max(1, int(round(baseline_s / dt)))
    b = float(np.mean(m[:nb]))
    mp, mv, sp, sv = m.max() - b, m.min() - b, s.max() - b, s.min() - b

    def pct(sim: float, meas: float) -> float | None:
        return None if abs(meas) < 1e-12 else 100.0 * (sim - meas) / abs(meas)

    err = s - m
    rng = float(m.max() - m.min())
    rms = float(np.sqrt(np.mean(err**2)))
    md, sd = m - m.mean(), s - s.mean()
    denom = float(np.sqrt(np.sum(md**2) * np.sum(sd**2)))
    corr = float(np.sum(md * sd) / denom) if denom > 0 else None
    lag = None
    if denom > 0:
        kmax = min(int(round(max_lag_s / dt)), m.size - 2)
        lags = np.arange(-kmax, kmax + 1)
        # xc[k] = sum_i sd[i + k] md[i] over the overlap, all lags at once: rows of the
        # zero-padded sd shifted by k, times md (the padding adds exact zeros)
        padded = np.concatenate((np.zeros(kmax), sd, np.zeros(kmax)))
        xc = np.lib.stride_tricks.sliding_window_view(padded, m.size) @ md
        lag = float(lags[int(np.argmax(xc))] * dt)
    return {
        "measured_peak": mp,
        "simulated_peak": sp,
        "peak_diff_pct": pct(sp, mp),
        "measured_valley": mv,
        "simulated_valley": sv,
        "valley_diff_pct": pct(-sv, -mv),
        "rms_error": rms,
        "nrms": rms / rng if rng > 0 else None,
        "correlation": corr,
        "lag_s": lag,
        "baseline": b,
    }


@dataclass(frozen=True)
class ValidationResult:
    time_s: np.ndarray  # from the start of the drive [s]
    measured: dict[str, np.ndarray]
    simulated: dict[str, np.ndarray]
    metrics: dict[str, dict[str, Any]]
    inputs: dict[str, Any]
    sim_wall_s: float

    def report(self) -> dict[str, Any]:
        return {
            "inputs": self.inputs,
            "duration_s": float(self.time_s[-1] - self.time_s[0]),
            "sim_wall_s": self.sim_wall_s,
            "realtime_factor": float(self.time_s[-1] - self.time_s[0]) / self.sim_wall_s
            if self.sim_wall_s > 0
            else None,
            "channels": self.metrics,
        }


def speed_program(
    t: np.ndarray, measured: dict[str, np.ndarray], source: str, cvt_ratio: float | None, rear_radius_m: float
) -> tuple[np.ndarray, str]:
    """Forward speed [m/s] from the VBox or the CVT secondary speed (``source``: vbox|cvt|auto)."""
    if source in ("vbox", "auto") and "vbox_speed" in measured:
        return measured["vbox_speed"], "vbox_speed"
    if source in ("cvt", "auto") and "cvt_secondary_speed" in measured:
        if cvt_ratio is None:
            raise DataError("speed from the CVT needs 'cvt_reduction_ratio' in the channel map (or --cvt-ratio)")
        return measured["cvt_secondary_speed"] / cvt_ratio * rear_radius_m, "cvt_secondary_speed"
    raise DataError(
        f"speed source {source!r}: the bag has neither a usable vbox_speed nor cvt_secondary_speed "
        f"channel (sensors/extra has {sorted(k for k in measured if k in GROUPS['extra'])})"
    )


def validate_drive(
    bag: str | Path,
    params=None,
    road: str | None = None,
    speed_source: str = "auto",
    cvt_ratio: float | None = None,
    namespace: str = "",
) -> ValidationResult:
    """Load ``bag`` (see baja_sim.bag.measured), simulate with its inputs, compare.

    The road, the CVT ratio and (unless ``params`` is given) the car come from the bag's
    record: ``import/info.yaml`` of an imported bag, ``run/`` of a ``baja graph run`` bag
    (baja_sim.desk_graph.recorded; there also the sensor emulation's rate and low-pass). An
    explicit ``road`` / ``cvt_ratio`` / ``params`` replaces the recorded one."""
    import time as _time

    from baja_sim.bag.importer import import_info
    from baja_sim.bag.make_samples import nominal_vehicle
    from baja_sim.bag.measured import load_measured
    from baja_sim.bag.model_channels import frame_channels, model_channels
    from baja_sim.desk_graph.recorded import recorded_run
    from baja_sim.maneuvers import Scenario
    from baja_sim.road import road_from_spec
    from baja_sim.sensors import SensorParams
    from baja_sim.vehicle.model import build_model, rear_effective_radius

    info = import_info(bag)
    # A `baja graph run` bag documents its run (run/param_files.yaml): its car, its road
    # (the very profile, rebuilt from spec and seed) and its sensor emulation are used.
    run = recorded_run(bag) if not info else None
    profile = None
    if run is not None:
        info = run.info()
        namespace = namespace or run.namespace
        if road is None:
            profile = run.road()
        params = params if params is not None else run.vehicle()
    drive = load_measured(bag, namespace)
    road = road if road is not None else info.get("road")
    cvt_ratio = cvt_ratio if cvt_ratio is not None else info.get("cvt_reduction_ratio")
    params = params if params is not None else nominal_vehicle()
    t = drive.time_s - drive.time_s[0]
    dt = float(np.median(np.diff(t)))
    measured = {**frame_channels(drive.frames), **drive.extras}
    model = build_model(params)
    radius = rear_effective_radius(model)
    v, v_name = speed_program(t, measured, speed_source, cvt_ratio, radius)
    rack = measured["steering_rack"]
    duration = float(t[-1])
    length = float(np.trapezoid(v, t)) + 15.0
    if profile is None and road:
        profile = road_from_spec(road, length, seed=info.get("road_seed", 0))
    scenario = Scenario(
        name=f"replay:{Path(bag).name}",
        duration_s=duration,
        speed_mps=lambda x: np.interp(x, t, v),
        rack_m=lambda x: np.interp(x, t, rack),
        road=profile,
        output_rate_hz=1000.0,
    )
    sens = (run.sensor_params() if run is not None else SensorParams()).replace(sample_rate_hz=1.0 / dt).ideal()
    t0 = _time.perf_counter()
    ts, sim = model_channels(scenario, params, sens, cvt_reduction_ratio=cvt_ratio, model=model)
    wall = _time.perf_counter() - t0
    names = [n for n in measured if n in sim]
    simulated = {n: np.interp(t, ts, sim[n]) for n in names}
    metrics = {n: channel_metrics(t, measured[n], simulated[n]) for n in names}
    for n, m in metrics.items():  # finite inputs are checked on load: a non-finite figure is the model's
        bad = [k for k, v in m.items() if isinstance(v, float) and not np.isfinite(v)]
        if bad or not np.all(np.isfinite(simulated[n])):
            raise DataError(
                f"{bag}: channel {n}: the simulation gives non-finite values or figures {bad}; "
                f"no metrics are reported (check the vehicle parameters and the drive's inputs)"
            )
    made_by = "baja graph run" if run is not None else "baja bag import" if info else "unknown"
    inputs = {
        "bag": str(bag),
        "made_by": made_by,
        "speed_from": v_name,
        "steering_from": "steering_rack",
        "road": road or "flat",
        "cvt_reduction_ratio": cvt_ratio,
        "samples": int(t.size),
        "period_s": dt,
    }
    return ValidationResult(t, {n: measured[n] for n in names}, simulated, metrics, inputs, wall)


def channel_unit(name: str) -> str:
    """The SI unit of a validation channel (its measured and simulated values, its RMS error)."""
    from baja_sim.bag.channel_map import CHANNELS

    channel = CHANNELS.get(name)
    return channel.si_unit if channel is not None else "1"


def report_rows(metrics: dict[str, dict[str, Any]]) -> list[str]:
    """A Ch. 4.5-style table, one line per channel; the RMS error in the channel's SI unit."""
    head = (
        f"{'channel':<28} {'unit':<6} {'peak %':>8} {'valley %':>9} {'RMS err':>10} {'NRMS':>6} {'corr':>6} "
        f"{'lag s':>6}"
    )
    rows = [head, "-" * len(head)]

    def f(v, fmt):
        return f"{v:{fmt}}" if v is not None else "-"

    for names in GROUPS.values():
        for n in names:
            if n in metrics:
                m = metrics[n]
                rows.append(
                    f"{n:<28} {channel_unit(n):<6} {f(m['peak_diff_pct'], '8.1f'):>8} "
                    f"{f(m['valley_diff_pct'], '9.1f'):>9} "
                    f"{m['rms_error']:10.3g} {f(m['nrms'], '6.3f'):>6} {f(m['correlation'], '6.3f'):>6} "
                    f"{f(m['lag_s'], '6.2f'):>6}"
                )
    return rows


def plot_overlays(
    result: ValidationResult, out_dir: str | Path, groups: tuple[str, ...] | None = None, car: str | None = None
) -> list[Path]:
    """One PNG per channel group (all of GROUPS by default): measured vs simulated (matplotlib
    Agg), each panel in its channel's SI unit; the title names the bag, its road and ``car``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from baja_sim.owned_files import claim

    out = Path(out_dir)
    files = []
    for group, names in GROUPS.items():
        if groups is not None and group not in groups:
            continue
        shown = [n for n in names if n in result.metrics]
        if not shown:
            continue
        claim(out / f"validate_{group}.png", "replay")  # a user's file of that name is never replaced
        fig, axes = plt.subplots(len(shown), 1, figsize=(8, 1.8 * len(shown) + 0.6), sharex=True, squeeze=False)
        for ax, n in zip(axes[:, 0], shown):
            ax.plot(result.time_s, result.measured[n], lw=0.8, label="measured")
            ax.plot(result.time_s, result.simulated[n], lw=0.8, label="simulated")
            m = result.metrics[n]
            corr = "-" if m.get("correlation") is None else f"{m['correlation']:.2f}"
            unit = channel_unit(n)
            ax.set_ylabel(f"{n} [{unit}]", fontsize=7)
            rms = "-" if m.get("rms_error") is None else f"{m['rms_error']:.3g}"
            ax.set_title(f"RMS err {rms} {unit}, NRMS {m.get('nrms') or 0:.3f}, r {corr}", fontsize=7, loc="right")
            ax.legend(fontsize=7, loc="upper left")
        axes[-1, 0].set_xlabel("time [s]")
        inputs = result.inputs
        own = "the graph run's own car" if inputs.get("made_by") == "baja graph run" else "the nominal car"
        fig.suptitle(
            f"{group}: measured vs simulated, {Path(str(inputs.get('bag', ''))).name} on road "
            f"{inputs.get('road', 'flat')}, {f'car {car}' if car else own}",
            fontsize=8,
        )
        fig.tight_layout()
        path = out / f"validate_{group}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        files.append(path)
    return files
