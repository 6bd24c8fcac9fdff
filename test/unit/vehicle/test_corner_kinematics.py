"""The derivatives' fused per-corner kinematics against the four functions it stands for:
the same bits for the swing-arm and the hard-point models, over and beyond the travel."""

from __future__ import annotations

import numpy as np
import pytest

from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import VehicleParams


@pytest.mark.parametrize("model", ["swing_arm", "hard_points"])
def test_corner_kinematics_equals_the_separate_functions(model):
    p = VehicleParams()
    p = p.replace(suspension=p.suspension.replace(kinematics_model=model))
    P = build_model(p).P
    for i in range(4):
        for s in np.linspace(-0.05, 0.30, 701):  # beyond both ends of the tables (extrapolated)
            fused = K.corner_kinematics(i, s, P)
            separate = (
                *K.wheel_point(i, s, P),
                K.swing_rate(i, s, P),
                K.bump_steer(i, s, P),
                *K.installation(i, s, P),
            )
            assert fused == separate, (model, i, s)
