"""The car-side control chain: built from the vehicle description alone, warm-up leaves no trace."""

from __future__ import annotations

import numpy as np

from baja_control.damper_controller import DamperDemand
from baja_control.graph.chain import build_chain
from baja_control.sensing import SensorFrame
from baja_control.vehicle import VehicleDescription, control_geometry


def _frames(n: int, seed: int = 3) -> list[SensorFrame]:
    rng = np.random.default_rng(seed)
    g = 9.80665
    out = []
    for k in range(n):
        out.append(
            SensorFrame(
                time_s=0.01 * k,
                body_accel_mps2=np.tile([0.0, 0.0, g], (3, 1)) + rng.normal(0, 2, (3, 3)),
                wheel_accel_mps2=g + rng.normal(0, 20, 4),
                damper_pot_m=rng.normal(0, 0.01, 4),
                rack_pot_m=0.0,
                gyro_radps=rng.normal(0, 0.2, 3),
                imu_euler_rad=rng.normal(0, 0.02, 3),
                imu_rate_radps=rng.normal(0, 0.2, 3),
                imu_accel_mps2=np.array([0.0, 0.0, g]),
            )
        )
    return out


def _run(chain, frames) -> np.ndarray:
    out = []
    for f in frames:
        est = chain.estimator.step(f)
        cmd = chain.system.step(est)
        dc = chain.damper.step(
            DamperDemand(f.time_s, f.time_s, cmd.mr_force_axial_n, est.damper_velocity_mps, est.damper_accel_mps2)
        )
        out.append(np.concatenate([cmd.mr_force_axial_n, dc.current_a]))
    return np.array(out)


def test_warm_up_leaves_the_chain_as_a_fresh_one():
    frames = _frames(200)
    fresh = _run(build_chain(VehicleDescription()), frames)
    warmed = build_chain(VehicleDescription())
    warmed.warm_up()
    assert np.any(fresh[:, 4:] > 0.0)  # the law commands currents on this input
    np.testing.assert_array_equal(_run(warmed, frames), fresh)
    assert warmed.damper.steps == len(frames)


def test_chain_geometry_follows_the_vehicle_description():
    v = VehicleDescription()
    geo = control_geometry(v)
    a = v.mass.cg_from_front_pivot_m - v.geometry.front_axle_from_front_pivot_m
    np.testing.assert_allclose(
        geo.corner_positions_m[:, 0], [a, a, a - v.geometry.wheelbase_m, a - v.geometry.wheelbase_m]
    )
    np.testing.assert_allclose(
        geo.corner_positions_m[:2, 1], [v.geometry.track_front_m / 2, -v.geometry.track_front_m / 2]
    )
    _, _, rm_f, rm_r = v.installation.ratios()
    np.testing.assert_allclose(geo.damper_ratio, [rm_f, rm_f, rm_r, rm_r])
    chain = build_chain(v)
    assert chain.damper.rating == v.mr_damper  # the coil limits come from the vehicle file's mr_damper group
