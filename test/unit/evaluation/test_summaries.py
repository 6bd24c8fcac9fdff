"""Ride/handling summaries on synthetic traces with known answers."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from baja_control.errors import DataError
from baja_sim.evaluation import handling_summary, ride_summary
from baja_sim.evaluation.summaries import axle_means, contact_loss_pct, rebound_stop_pct, stop_contacts
from baja_sim.metrics.weighting import weighting_gain
from baja_sim.state import VehicleTrace


def synthetic_trace(n: int = 20000, fs: float = 1000.0) -> VehicleTrace:
    t = np.arange(n) / fs
    z3 = np.zeros((n, 3))
    z4 = np.zeros((n, 4))
    acc = z3.copy()
    acc[:, 2] = 1.5 * np.sin(2 * np.pi * 4.0 * t)
    acc[:, 1] = 0.5 * 9.80665 * np.sin(2 * np.pi * 0.5 * t)
    contact = np.ones((n, 4), bool)
    contact[: n // 4, 3] = False
    fz = np.where(contact, 600.0, 0.0)
    fz[n // 4 : n // 4 + n // 10, 3] = 5.0  # touching the road, nearly unloaded: 10 % more
    w = z3.copy()
    w[:, 2] = np.radians(30.0) * np.sin(2 * np.pi * 0.5 * t)
    wheel = z4.copy()
    wheel[:, 0] = 20.0 * np.sin(2 * np.pi * 11.0 * t)
    pos = z3.copy()
    pos[:, 1] = 3.0 * np.sin(np.pi * t / t[-1])
    return VehicleTrace(
        time_s=t,
        position_m=pos,
        euler_rad=z3,
        velocity_body_mps=z3,
        angular_velocity_body_radps=w,
        accel_body_mps2=acc,
        angular_accel_body_radps2=z3,
        wheel_travel_m=z4,
        wheel_vertical_velocity_mps=z4,
        wheel_vertical_accel_mps2=wheel,
        damper_stroke_m=z4,
        damper_velocity_mps=z4,
        mr_damper_force_n=z4,
        passive_damper_force_n=z4,
        spring_force_n=z4,
        tyre_vertical_force_n=fz,
        tyre_lateral_force_n=z4,
        tyre_longitudinal_force_n=z4,
        in_contact=contact,
        road_height_m=z4,
        steering_rack_m=np.zeros(n),
        road_wheel_angle_rad=z4,
        wheel_spin_radps=z4,
        distance_m=np.zeros(n),
    )


def test_ride_summary_of_a_sine_uses_the_weighting_gain() -> None:
    s = ride_summary(synthetic_trace(), skip_s=1.0)
    assert s["unweighted_rms"] == pytest.approx(1.5 / np.sqrt(2), rel=1e-3)
    assert s["weighted_rms_wb"] == pytest.approx(1.5 / np.sqrt(2) * float(weighting_gain("Wb", 4.0)), rel=0.02)
    assert s["weighted_rms_wk"] == pytest.approx(1.5 / np.sqrt(2) * float(weighting_gain("Wk", 4.0)), rel=0.02)
    assert s["wheel_rms"][0] == pytest.approx(20.0 / np.sqrt(2), rel=1e-3)
    assert s["wheel_rms"][1] == 0.0
    # 20 Hz zero-phase Butterworth: the 11 Hz sine passes with |H(11 Hz)|^2
    from scipy import signal

    sos = signal.butter(4, 20.0, fs=1000.0, output="sos")
    _, h = signal.sosfreqz(sos, worN=[11.0], fs=1000.0)
    assert s["wheel_rms_lp20hz"][0] == pytest.approx(20.0 / np.sqrt(2) * abs(h[0]) ** 2, rel=0.01)


def test_handling_summary_peaks() -> None:
    s = handling_summary(synthetic_trace())
    assert s["yaw_rate_max_deg_s"] == pytest.approx(30.0, rel=1e-3)
    assert s["lateral_accel_max_g"] == pytest.approx(0.5, rel=1e-3)
    assert s["lateral_offset_max_m"] == pytest.approx(3.0, rel=1e-3)
    # contact loss counts the unloaded tyre (Fz < 10 N), separation only the lifted one
    assert s["contact_loss_pct"][3] == pytest.approx(35.0)
    assert s["separation_pct"][3] == pytest.approx(25.0)
    assert s["contact_loss_pct"][0] == 0.0 and s["separation_pct"][0] == 0.0
    assert s["contact_loss_threshold_n"] == 10.0


def test_ride_summary_reports_separation_and_unloaded_contact_loss() -> None:
    s = ride_summary(synthetic_trace(), skip_s=0.0)
    assert s["contact_loss_pct"][3] == pytest.approx(35.0)
    assert s["separation_pct"][3] == pytest.approx(25.0)


def test_contact_loss_and_stop_counting() -> None:
    c = np.ones((10, 4), bool)
    c[2:5, 1] = False
    assert contact_loss_pct(c)[1] == pytest.approx(30.0)
    x = np.zeros((10, 4))
    x[[1, 2, 6], 0] = 0.17  # two separate entries into the bump stop
    x[3, 2] = -0.01
    st = stop_contacts(x, 0.16)
    assert st["bump_stop_contacts"] == [2, 0, 0, 0]
    assert st["rebound_stop_contacts"] == [0, 0, 1, 0]


def test_rebound_stop_share_counts_the_samples_at_or_beyond_full_droop():
    tr = synthetic_trace(n=1000)
    s_stat = np.array([0.09, 0.09, 0.13, 0.13])
    travel = np.zeros((1000, 4))
    travel[:230, 2] = -0.13  # RL exactly at full extension for 23 % of the run
    travel[230:330, 2] = -0.1299  # just above the stop: not counted
    travel[:100, 3] = -0.14  # RR beyond it (rebound stop compressed) for 10 %
    travel[:, 0] = -0.05  # FL extended but far from its stop
    tr = dataclasses.replace(tr, wheel_travel_m=travel)
    assert rebound_stop_pct(tr, s_stat) == pytest.approx([0.0, 0.0, 23.0, 10.0])
    assert rebound_stop_pct(tr, s_stat, slice(100, None))[3] == 0.0
    hs = handling_summary(tr, static_travel_m=s_stat)
    assert hs["rebound_stop_pct"] == pytest.approx([0.0, 0.0, 23.0, 10.0])
    assert "rebound_stop_pct" not in handling_summary(tr)  # without the static travel it is not known
    with pytest.raises(DataError, match="static_travel_m"):
        rebound_stop_pct(tr, [0.1, 0.1, 0.1])


def test_axle_means_of_wheel_figures():
    assert axle_means([18.7, 25.4, 27.9, 27.6]) == pytest.approx([22.05, 27.75])
    with pytest.raises(DataError, match="expected 4"):
        axle_means([1.0, 2.0])
    s = ride_summary(synthetic_trace(), skip_s=0.0)
    assert s["wheel_rms_lp20hz_axle"] == pytest.approx(axle_means(s["wheel_rms_lp20hz"]))
