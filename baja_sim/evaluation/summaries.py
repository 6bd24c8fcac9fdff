"""Ride, handling and quarter-car summaries (see package doc)."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from baja_control.errors import DataError
from baja_sim.metrics.comfort import rms, vdv_of_weighted, weighted_rms
from baja_sim.metrics.weighting import apply_weighting
from baja_sim.state import VehicleTrace
from baja_sim.vehicle_params import GRAVITY_MPS2

G = GRAVITY_MPS2

#: The first seconds of a ride left out of its statistics [s]: the car settles from its
#: initial state onto the road (the run's ``duration_s`` figure is the time after them).
RIDE_SETTLE_S = 1.0

#: Seed Ch. 4.5: all measured data were low-pass filtered at 20 Hz (engine/CVT vibration).
SEED_LOWPASS_HZ = 20.0


def seed_lowpass(x: np.ndarray, fs_hz: float, cutoff_hz: float = SEED_LOWPASS_HZ, axis: int = 0) -> np.ndarray:
    """Zero-phase 4th-order Butterworth low-pass along ``axis`` (time; the seed's 20 Hz
    filtering; its filter order is not stated: assumption)."""
    from scipy import signal

    if cutoff_hz >= 0.5 * fs_hz:
        return np.asarray(x, float)
    sos = _lowpass_sos(float(fs_hz), float(cutoff_hz)).copy()  # sosfiltfilt wants a writable array
    return signal.sosfiltfilt(sos, np.asarray(x, float), axis=axis)


@lru_cache(maxsize=8)
def _lowpass_sos(fs_hz: float, cutoff_hz: float) -> np.ndarray:
    """The seed low-pass design, once per rate (a sweep filters thousands of runs)."""
    from scipy import signal

    return signal.butter(4, cutoff_hz, fs=fs_hz, output="sos")


def _rate(trace: VehicleTrace) -> float:
    t = np.asarray(trace.time_s)
    if t.ndim != 1 or t.size < 16:
        raise DataError(f"summary: trace has {t.size} samples; expected a single run of >= 16 samples")
    return float(1.0 / np.median(np.diff(t)))


#: Tyre load below which a wheel counts as having lost contact [N]: 10 N is 0.125 mm of
#: tyre deflection at 80 N/mm and under 2 % of the lightest static corner load (588 N).
CONTACT_LOAD_THRESHOLD_N = 10.0


def contact_loss_pct(in_contact: np.ndarray) -> list[float]:
    """Percentage of samples each wheel is not in contact, for a (N, 4) boolean mask."""
    return [float(100.0 * (1.0 - np.mean(in_contact[:, i]))) for i in range(4)]


def contact_figures(trace: VehicleTrace, sel=slice(None)) -> dict[str, Any]:
    """The two contact-loss figures, per wheel [%]:

    - ``contact_loss_pct``: the tyre load is below ``CONTACT_LOAD_THRESHOLD_N`` (unloaded:
      off the road, or touching it with a load too small to steer or brake);
    - ``separation_pct``: the tyre does not touch the road at all (deflection <= 0,
      ``trace.in_contact`` False). The difference is the time the tyre touches the road
      nearly unloaded."""
    return {
        "contact_loss_pct": contact_loss_pct(trace.tyre_vertical_force_n[sel] >= CONTACT_LOAD_THRESHOLD_N),
        "separation_pct": contact_loss_pct(trace.in_contact[sel]),
        "contact_loss_threshold_n": CONTACT_LOAD_THRESHOLD_N,
    }


def rebound_stop_pct(trace: VehicleTrace, static_travel_m, sel=slice(None)) -> list[float]:
    """Percentage of samples each corner's spring-damper unit rests on its rebound stop [%]:
    the wheel travel from full droop (``trace.wheel_travel_m`` + ``static_travel_m``, the
    model's static travel per corner [m]) is <= 0, i.e. the unit is fully extended and the
    wheel hangs from the body.

    This is what the seed measured as "contact loss" in the slalom (Ch. 5.3.1, 4.5.2): the
    MR damper extension staying at its maximum (about 0.024 m rear) while the wheel is
    off-loaded. With the gas springs' preload the unit tops out as soon as the corner's
    sprung load falls below the preload at the wheel (rear: about 340 of 470 N), well
    before the tyre leaves the road (``separation_pct``)."""
    s_stat = np.asarray(static_travel_m, dtype=float).reshape(-1)
    if s_stat.shape != (4,) or not np.all(np.isfinite(s_stat)):
        raise DataError(f"rebound_stop_pct: static_travel_m = {static_travel_m!r}; expected 4 finite travels [m]")
    droop = np.asarray(trace.wheel_travel_m)[sel] + s_stat
    return contact_loss_pct(droop > 0.0)


def axle_means(per_wheel) -> list[float]:
    """[front, rear] means of a per-wheel [FL, FR, RL, RR] figure.

    The ride targets compare wheel figures per axle: the measured road under the model (the
    ASAM Belgian block) is not the seed's Gerotek track, so which side of it is rougher says
    nothing about the seed's left/right difference (measured FL 18.7, FR 25.4 m/s^2)."""
    w = [float(v) for v in per_wheel]
    if len(w) != 4:
        raise DataError(f"axle_means: {len(w)} values; expected 4 (FL, FR, RL, RR)")
    return [0.5 * (w[0] + w[1]), 0.5 * (w[2] + w[3])]


def stop_contacts(unit_compression_m: np.ndarray, onset_m: float) -> dict[str, list[int]]:
    """Number of entries into the bump stop (> onset) and rebound stop (< 0) per corner."""
    bump = unit_compression_m > onset_m
    reb = unit_compression_m < 0.0

    def count(m: np.ndarray) -> list[int]:
        return [int(np.sum(np.diff(m[:, i].astype(int)) == 1) + int(m[0, i])) for i in range(4)]

    return {"bump_stop_contacts": count(bump), "rebound_stop_contacts": count(reb)}


def _kept(time_s: np.ndarray, skip_s: float):
    """The samples at or after ``time_s[0] + skip_s``: a slice when they are the tail of the
    record (time increasing: views instead of copies), else the boolean mask."""
    sel = time_s >= time_s[0] + skip_s
    i0 = int(np.argmax(sel))
    return slice(i0, None) if sel[i0:].all() else sel


def _rows(x: np.ndarray, sel) -> np.ndarray:
    """(4, n) C-contiguous copy of the kept samples of a (N, 4) channel: one copy per channel,
    each corner's statistics then run on a contiguous row (the bits of a per-corner copy)."""
    return np.ascontiguousarray(np.asarray(x)[sel].T)


def ride_summary(
    trace: VehicleTrace,
    skip_s: float = RIDE_SETTLE_S,
    bump_stop_onset_m: float = 0.16,
    unit_ratio: tuple[float, float, float, float] | None = None,
) -> dict[str, Any]:
    fs = _rate(trace)
    sel = _kept(trace.time_s, skip_s)
    col = lambda a, j: np.ascontiguousarray(a[sel, j])  # noqa: E731
    az = col(trace.accel_body_mps2, 2)
    wb, _ = apply_weighting(az, "Wb", fs_hz=fs)  # once for the RMS, the VDV and the crest factor
    wb_rms = rms(wb)
    wheel_acc = _rows(trace.wheel_vertical_accel_mps2, sel)
    fz = _rows(trace.tyre_vertical_force_n, sel)
    travel = _rows(trace.wheel_travel_m, sel)
    t = trace.time_s[sel]
    out: dict[str, Any] = {
        "weighted_rms_wb": float(wb_rms),
        "weighted_rms_wk": float(weighted_rms(az, "Wk", fs_hz=fs)),
        "vdv_wb": float(vdv_of_weighted(wb, fs)),
        "crest_factor_wb": float(np.max(np.abs(wb)) / wb_rms),
        "unweighted_rms": float(rms(az)),
        "wheel_rms": [float(rms(w)) for w in wheel_acc],
        # as the seed processed its measurements (20 Hz low-pass): comparable to 18.7-27.9 m/s^2
        "wheel_rms_lp20hz": [float(np.std(w)) for w in seed_lowpass(wheel_acc, fs, axis=-1)],
        "weighted_rms_wb_lp20hz": float(weighted_rms(seed_lowpass(az, fs), "Wb", fs_hz=fs)),
        **contact_figures(trace, sel),
        "tyre_force_min_n": [float(np.min(f)) for f in fz],
        "tyre_force_max_n": [float(np.max(f)) for f in fz],
        "suspension_travel_rms_m": [float(np.std(s)) for s in travel],
        "suspension_travel_min_m": [float(np.min(s)) for s in travel],
        "suspension_travel_max_m": [float(np.max(s)) for s in travel],
        "damper_stroke_rms_m": [float(np.std(s)) for s in _rows(trace.damper_stroke_m, sel)],
        "pitch_rms_deg": float(np.degrees(np.std(col(trace.euler_rad, 1)))),
        "roll_rms_deg": float(np.degrees(np.std(col(trace.euler_rad, 0)))),
        "pitch_rate_rms_deg_s": float(np.degrees(rms(col(trace.angular_velocity_body_radps, 1)))),
        "roll_rate_rms_deg_s": float(np.degrees(rms(col(trace.angular_velocity_body_radps, 0)))),
        "mean_speed_kmh": float(3.6 * np.mean(col(trace.velocity_body_mps, 0))),
        "lateral_drift_m": float(trace.position_m[-1, 1] - trace.position_m[0, 1]),
        "duration_s": float(t[-1] - t[0]),
        "sample_rate_hz": fs,
    }
    out["wheel_rms_lp20hz_axle"] = axle_means(out["wheel_rms_lp20hz"])
    return out


def handling_summary(trace: VehicleTrace, static_travel_m=None) -> dict[str, Any]:
    """Peak rates, angles and accelerations of a manoeuvre, the contact figures and, with
    the model's ``static_travel_m`` (4,) [m], ``rebound_stop_pct`` (:func:`rebound_stop_pct`)."""
    _rate(trace)
    w = trace.angular_velocity_body_radps
    e = trace.euler_rad
    a = trace.accel_body_mps2
    y = trace.position_m[:, 1] - trace.position_m[0, 1]
    return {
        "yaw_rate_max_deg_s": float(np.degrees(np.max(np.abs(w[:, 2])))),
        "roll_rate_max_deg_s": float(np.degrees(np.max(np.abs(w[:, 0])))),
        "pitch_rate_max_deg_s": float(np.degrees(np.max(np.abs(w[:, 1])))),
        "roll_max_deg": float(np.degrees(np.max(np.abs(e[:, 0])))),
        "pitch_max_deg": float(np.degrees(np.max(np.abs(e[:, 1])))),
        "yaw_max_deg": float(np.degrees(np.max(np.abs(e[:, 2] - e[0, 2])))),
        "yaw_final_deg": float(np.degrees(e[-1, 2] - e[0, 2])),
        "lateral_accel_max_g": float(np.max(np.abs(a[:, 1])) / G),
        "longitudinal_accel_max_g": float(np.max(np.abs(a[:, 0])) / G),
        **contact_figures(trace),
        **({} if static_travel_m is None else {"rebound_stop_pct": rebound_stop_pct(trace, static_travel_m)}),
        "lateral_offset_max_m": float(np.max(np.abs(y))),
        "lateral_offset_final_m": float(y[-1]),
        "tyre_force_min_n": [float(np.min(trace.tyre_vertical_force_n[:, i])) for i in range(4)],
        "rack_max_m": float(np.max(np.abs(trace.steering_rack_m))),
        "mean_speed_kmh": float(3.6 * np.mean(trace.velocity_body_mps[:, 0])),
        "duration_s": float(trace.time_s[-1] - trace.time_s[0]),
    }


def quarter_car_summary(result, skip_s: float = RIDE_SETTLE_S) -> dict[str, Any]:
    """Quarter-car metrics: accelerations, travel, tyre deflection, dynamic tyre load."""
    t = result.time_s
    sel = t >= t[0] + skip_s
    fs = float(1.0 / np.median(np.diff(t)))
    a = result.body_accel_mps2[sel]
    return {
        "body_accel_rms": float(rms(a)),
        "weighted_rms_wk": float(weighted_rms(a, "Wk", fs_hz=fs)),
        "weighted_rms_wb": float(weighted_rms(a, "Wb", fs_hz=fs)),
        "suspension_travel_rms_m": float(np.std(result.suspension_travel_m[sel])),
        "tyre_deflection_rms_m": float(np.std(result.tyre_deflection_m[sel])),
        "dynamic_tyre_load_rms_n": float(np.std(result.dynamic_tyre_load_n[sel])),
        "duration_s": float(t[sel][-1] - t[sel][0]),
    }
