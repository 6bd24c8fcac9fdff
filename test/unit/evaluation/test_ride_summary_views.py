"""ride_summary on views of the kept samples (one contiguous copy per channel, the tail as a
slice) gives the figures of the plain per-corner form: the same bits, except the VDV (y**4
as two squares) to within a few ulp; on the full trace and on a kernel ChannelTrace, and
when the kept samples are not a tail of the record."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from baja_sim.api import ControlChoice, control_settings, load_vehicle
from baja_sim.evaluation import ride_summary
from baja_sim.evaluation.summaries import contact_figures, seed_lowpass
from baja_sim.maneuvers import ride
from baja_sim.metrics.comfort import rms, weighted_rms
from baja_sim.metrics.weighting import apply_weighting
from baja_sim.studies.batch_control import RIDE_SUMMARY_FIELDS, BatchControl, simulate_controlled_batch


def per_corner_summary(trace, skip_s: float = 1.0) -> dict:
    """Every figure from a boolean-mask copy per corner and statistic (the straightforward form)."""
    fs = float(1.0 / np.median(np.diff(trace.time_s)))
    sel = trace.time_s >= trace.time_s[0] + skip_s
    az = trace.accel_body_mps2[sel, 2]
    wb, _ = apply_weighting(az, "Wb", fs_hz=fs)
    wb_rms = rms(wb)
    return {
        "weighted_rms_wb": float(wb_rms),
        "weighted_rms_wk": float(weighted_rms(az, "Wk", fs_hz=fs)),
        "vdv_wb": float((np.sum(wb**4) / fs) ** 0.25),
        "crest_factor_wb": float(np.max(np.abs(wb)) / wb_rms),
        "unweighted_rms": float(rms(az)),
        "wheel_rms": [float(rms(trace.wheel_vertical_accel_mps2[sel, i])) for i in range(4)],
        "wheel_rms_lp20hz": (
            lp := [float(np.std(w)) for w in seed_lowpass(trace.wheel_vertical_accel_mps2[sel], fs).T]
        ),
        "wheel_rms_lp20hz_axle": [(lp[0] + lp[1]) / 2.0, (lp[2] + lp[3]) / 2.0],
        "weighted_rms_wb_lp20hz": float(weighted_rms(seed_lowpass(az, fs), "Wb", fs_hz=fs)),
        **contact_figures(trace, sel),
        "tyre_force_min_n": [float(np.min(trace.tyre_vertical_force_n[sel, i])) for i in range(4)],
        "tyre_force_max_n": [float(np.max(trace.tyre_vertical_force_n[sel, i])) for i in range(4)],
        "suspension_travel_rms_m": [float(np.std(trace.wheel_travel_m[sel, i])) for i in range(4)],
        "suspension_travel_min_m": [float(np.min(trace.wheel_travel_m[sel, i])) for i in range(4)],
        "suspension_travel_max_m": [float(np.max(trace.wheel_travel_m[sel, i])) for i in range(4)],
        "damper_stroke_rms_m": [float(np.std(trace.damper_stroke_m[sel, i])) for i in range(4)],
        "pitch_rms_deg": float(np.degrees(np.std(trace.euler_rad[sel, 1]))),
        "roll_rms_deg": float(np.degrees(np.std(trace.euler_rad[sel, 0]))),
        "pitch_rate_rms_deg_s": float(np.degrees(rms(trace.angular_velocity_body_radps[sel, 1]))),
        "roll_rate_rms_deg_s": float(np.degrees(rms(trace.angular_velocity_body_radps[sel, 0]))),
        "mean_speed_kmh": float(3.6 * np.mean(trace.velocity_body_mps[sel, 0])),
        "lateral_drift_m": float(trace.position_m[-1, 1] - trace.position_m[0, 1]),
        "duration_s": float(trace.time_s[sel][-1] - trace.time_s[sel][0]),
        "sample_rate_hz": fs,
    }


@pytest.fixture(scope="module")
def runs():
    vp = load_vehicle(c_fac=0.2)
    bc = BatchControl.from_settings(control_settings(ControlChoice("skyhook", 2500.0, estimator="truth")))
    sc = ride("belgian_block", 25.0, 3.0)
    full = simulate_controlled_batch(sc, [vp], [bc])[0]
    part = simulate_controlled_batch(sc, [vp], [bc], fields=RIDE_SUMMARY_FIELDS)[0]
    return full, part


def _assert_same(got: dict, ref: dict) -> None:
    assert got.keys() == ref.keys()
    for k, v in ref.items():
        if k == "vdv_wb":
            assert got[k] == pytest.approx(v, rel=1e-14, abs=0.0)
        else:
            assert got[k] == v, k


def test_views_give_the_per_corner_figures(runs):
    full, part = runs
    ref = per_corner_summary(full)
    assert ref["weighted_rms_wb"] > 0.0 and min(ref["suspension_travel_rms_m"]) > 0.0
    _assert_same(ride_summary(full), ref)
    _assert_same(ride_summary(part), ref)
    _assert_same(ride_summary(full, skip_s=0.5), per_corner_summary(full, skip_s=0.5))


def test_kept_samples_that_are_not_a_tail(runs):
    full, _ = runs
    t = full.time_s.copy()
    t[-40:-30] = 0.2  # a few late samples stamped before the skipped second (a clock step in a log)
    tr = replace(full, time_s=t)
    ref = per_corner_summary(tr)
    assert ref["wheel_rms"] != per_corner_summary(full)["wheel_rms"]  # the 10 samples are left out
    _assert_same(ride_summary(tr), ref)
