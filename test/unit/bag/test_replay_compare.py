"""Regression comparison of recorded vs replayed commands, and the 'what was commanded' figures."""

from __future__ import annotations

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer

from baja_control.recording.typestore import typestore
from baja_sim.bag.replay import commanded, compare_commands, first_command_ns

CUR, DEM = "baja_msgs/msg/DamperCurrentCommand", "baja_msgs/msg/DamperForceDemand"


def _write(path, currents, forces, strategies):
    store = typestore()
    T, H = store.types["builtin_interfaces/msg/Time"], store.types["std_msgs/msg/Header"]
    cur_t, dem_t = store.types[CUR], store.types[DEM]
    w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    cc = w.add_connection("/control/damper_current", CUR, typestore=store)
    cd = w.add_connection("/control/force_demand", DEM, typestore=store)
    z4 = np.zeros(4)
    for k, (c, f, s) in enumerate(zip(currents, forces, strategies)):
        h = H(stamp=T(sec=0, nanosec=10_000_000 * (k + 1)), frame_id="base_link")
        cur = cur_t(
            header=h,
            current_a=np.asarray(c, float),
            deliverable_force_n=z4,
            saturated_high=np.asarray(c) >= 2.0,
            saturated_low=np.asarray(c) <= 0.0,
            limited=np.zeros(4, bool),
            current_limit_a=np.full(4, 2.0),
            failsafe_state=0,
        )
        dem = dem_t(
            header=h,
            vertical_force_n=z4,
            axial_force_n=z4,
            mr_axial_force_n=np.asarray(f, float),
            damper_velocity_mps=z4,
            damper_stroke_m=z4,
            damper_accel_mps2=z4,
            control_mode=3,
            strategy_state=s,
            gain_nspm=0.0,
            bias=0.0,
        )
        w.write(cd, 10_000_000 * (k + 1), store.serialize_cdr(dem, DEM))
        w.write(cc, 10_000_000 * (k + 1), store.serialize_cdr(cur, CUR))
    w.close()
    return path


@pytest.fixture
def data():
    rng = np.random.default_rng(3)
    cur = np.clip(rng.uniform(-0.5, 2.5, (50, 4)), 0.0, 2.0)
    force = rng.normal(0, 300, (50, 4))
    strat = [1] * 20 + [2] * 10 + [1] * 20
    return cur, force, strat


def test_identical_commands_are_reproduced(tmp_path, data):
    a = _write(tmp_path / "a", *data)
    b = _write(tmp_path / "b", *data)
    r = compare_commands(a, b)
    assert r["reproduced"] and r["current"]["common"] == 50 and r["current"]["max_abs_diff"] == 0.0
    assert first_command_ns(a) == 10_000_000


def test_a_difference_is_measured_and_located(tmp_path, data):
    cur, force, strat = data
    a = _write(tmp_path / "a", cur, force, strat)
    cur2 = cur.copy()
    cur2[17, 2] += 0.25 if cur2[17, 2] < 1.5 else -0.25
    b = _write(tmp_path / "b", cur2, force, strat)
    r = compare_commands(a, b, tolerance_a=1e-6)
    assert not r["reproduced"] and r["force_demand"]["within_tolerance"]
    assert r["current"]["max_abs_diff"] == pytest.approx(0.25)
    assert r["current"]["worst_stamp_s"] == pytest.approx(0.18)
    early = compare_commands(a, b, until_ns=150_000_000)  # only stamps before the change
    assert early["reproduced"] and early["current"]["common"] == 14


def test_commanded_figures(tmp_path, data):
    cur, force, strat = data
    bag = _write(tmp_path / "a", cur, force, strat)
    stamps = {10_000_000 * (k + 1) for k in range(50)}
    r = commanded(bag, stamps)
    np.testing.assert_allclose(r["mean_current_a"], cur.mean(axis=0))
    np.testing.assert_allclose(r["saturated_high_pct"], 100 * (cur >= 2.0).mean(axis=0))
    np.testing.assert_allclose(r["saturated_low_pct"], 100 * (cur <= 0.0).mean(axis=0))
    assert r["mode_switches"] == 2 and r["commands"] == 50
