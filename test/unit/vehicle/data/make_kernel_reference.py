"""Write kernel_reference.npz: state and aux traces of the 12-DOF kernel on three short runs.

test_kernel_reference.py compares the current kernel against this file (1e-9), so a change of
the kernel's arithmetic that is meant to keep the physics shows up as a failure. Regenerate
(only when the physics is meant to change, and say why in the commit) with

    PYTHONPATH=<tree> python test/unit/vehicle/data/make_kernel_reference.py

The runs are defined in :func:`runs` (shared with the test).
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np

OUT = Path(__file__).with_name("kernel_reference.npz")


class ConstantCurrent:
    """Constant coil current on all four corners (exercises the Bouc-Wen plant path)."""

    period_s = 0.01
    latency_s = 0.01

    def step(self, sample):
        return [0.8, 1.2, 0.4, 1.6]


def runs(params=None):
    """{name: VehicleTrace} of the reference runs (50 Hz output)."""
    from baja_sim import maneuvers as M
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle_params import SuspensionKinematicsParams, VehicleParams

    # the prismatic special case of the suspension kinematics, spelled out (the reference is
    # the prismatic kernel: whatever the defaults become, these runs must reproduce it)
    prismatic = SuspensionKinematicsParams(
        kinematics_model="swing_arm",
        roll_centre_height_front_m=0.0,
        roll_centre_height_rear_m=0.0,
        camber_gain_front_deg_per_m=0.0,
        camber_gain_rear_deg_per_m=0.0,
        unit_ratio_gradient_front_per_m=0.0,
        unit_ratio_gradient_rear_per_m=0.0,
        mr_ratio_gradient_front_per_m=0.0,
        mr_ratio_gradient_rear_per_m=0.0,
    )
    # and the tyre as the reference was written: the .tir's vertical damping, steady-state
    # slip, the PAC89 fit as printed (the defaults are now a damping ratio, relaxation and
    # the large-slip guard; the wheelbase and steering arm as then)
    from baja_control.vehicle import GeometryParams
    from baja_sim.vehicle_params import SteeringParams, TyreParams

    tyre = TyreParams(vertical_damping_from="property_file", relaxation=False, large_slip_guard=False)
    params = params or VehicleParams(
        suspension=prismatic,
        tyre=tyre,
        geometry=GeometryParams(wheelbase_m=1.6),
        steering=SteeringParams(steering_arm_m=0.052),
    )
    # the road pinned to the spec the reference was written with (the default road may change)
    ride = M.ride("belgian_block:mirror,rigid_disc", 25.0, 2.0, output_rate_hz=50.0)
    slc = M.single_lane_change(25.0, start_s=0.2, duration_s=2.0, output_rate_hz=50.0)
    bump = M.bump_test(15.0, duration_s=2.0, output_rate_hz=50.0)
    bump = dataclasses.replace(bump, road=dataclasses.replace(bump.road, contact="rigid_disc"))
    return {
        "ride": simulate(ride, params),
        "lane_change_bouc_wen": simulate(slc, params, controller=ConstantCurrent(), plant="bouc_wen"),
        "bump": simulate(bump, params),
    }


FIELDS = (
    "position_m",
    "euler_rad",
    "velocity_body_mps",
    "angular_velocity_body_radps",
    "accel_body_mps2",
    "wheel_travel_m",
    "wheel_vertical_accel_mps2",
    "tyre_vertical_force_n",
    "tyre_lateral_force_n",
    "tyre_longitudinal_force_n",
    "mr_damper_force_n",
    "wheel_spin_radps",
    "damper_stroke_m",
)


def main() -> None:
    data = {}
    for name, tr in runs().items():
        for f in FIELDS:
            data[f"{name}/{f}"] = np.asarray(getattr(tr, f), dtype=np.float64)
    np.savez_compressed(OUT, **data)
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes, {len(data)} arrays)", file=sys.stderr)


if __name__ == "__main__":
    main()
