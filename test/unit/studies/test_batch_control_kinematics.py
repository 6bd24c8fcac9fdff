"""The batched closed loop's state-only kinematics (control_kinematics) give the same
control inputs as the full derivative evaluation, on the prismatic slides and on swing arms."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.studies.batch_control import control_kinematics
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import RoadArrays, build_model, initial_state
from baja_sim.vehicle_params import SuspensionKinematicsParams, VehicleParams

SWING = SuspensionKinematicsParams(
    roll_centre_height_front_m=0.15,
    roll_centre_height_rear_m=0.25,
    camber_gain_front_deg_per_m=30.0,
    camber_gain_rear_deg_per_m=15.0,
    mr_ratio_gradient_front_per_m=0.7,
    mr_ratio_gradient_rear_per_m=-0.4,
)


@pytest.mark.parametrize("kin", [SuspensionKinematicsParams(), SWING])
def test_control_kinematics_equal_the_derivative_outputs(kin) -> None:
    m = build_model(VehicleParams(suspension=kin))
    flat = RoadArrays.flat()
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = initial_state(m, 6.0)
        x[3:6] += rng.normal(0, 0.03, 3)
        x[6:12] += rng.normal(0, 0.3, 6)
        x[12:16] += rng.normal(0, 0.01, 4)
        x[16:20] = rng.normal(0, 0.5, 4)
        full = np.zeros(K.N_AUX)
        K.derivatives(
            0.0,
            x,
            np.zeros(6),
            m.P,
            m.damper_v,
            m.damper_f,
            m.tyre,
            flat.z,
            flat.s0,
            flat.ds,
            np.zeros(8),
            m.bw_levels,
            m.bw_table,
            np.empty(K.N_STATE),
            full,
            True,
        )
        part = np.zeros(K.N_AUX)
        control_kinematics(x, m.P, np.empty((3, 3)), part)
        for a in (K.A_WVEL, K.A_SVEL, K.A_BODYVZ):
            np.testing.assert_array_equal(part[a : a + 4], full[a : a + 4])
