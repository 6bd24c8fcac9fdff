"""Synthetic rigid-body motion with exact kinematics (independent of the simulator)."""

import math

import numpy as np
import pytest

from baja_sim.sensors import default_geometry


def _rot(roll, pitch):
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    return ry @ rx


def synthetic_samples(duration_s=20.0, dt=0.01, seed=0, geometry=None):
    """Heave, roll and pitch as random-phase multisines (0.8-6 Hz body, 8-14 Hz wheels).

    Returns (samples, truth) where samples are VehicleTrace.sample-like dicts and
    truth holds body corner vertical velocity (N, 4), wheel vertical velocity and
    damper velocity.
    """
    geo = geometry or default_geometry()
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration_s, dt)

    def multisine(freqs, amp_v):  # returns position, velocity, acceleration with velocity amplitude amp_v
        ph = rng.uniform(0, 2 * np.pi, len(freqs))
        w = 2 * np.pi * np.asarray(freqs)[:, None]
        arg = w * t[None, :] + ph[:, None]
        return ((amp_v / w) * np.sin(arg)).sum(0), (amp_v * np.cos(arg)).sum(0), (-amp_v * w * np.sin(arg)).sum(0)

    z, zd, zdd = multisine([0.9, 1.7, 2.6, 4.1], 0.06)
    ph, phd, phdd = multisine([1.1, 2.3, 3.7], 0.08)
    th, thd, thdd = multisine([1.3, 2.9, 5.3], 0.06)
    wheel = [multisine([8.3, 10.1, 12.7], 0.12) for _ in range(4)]
    samples, truth = [], {"zs": [], "zu": [], "xmr": []}
    for k in range(len(t)):
        roll, pitch = ph[k], th[k]
        R = _rot(roll, pitch)
        # body rates for ZYX with yaw fixed: omega = (roll', pitch' cos roll, -pitch' sin roll)
        om = np.array([phd[k], thd[k] * math.cos(roll), -thd[k] * math.sin(roll)])
        al = np.array(
            [
                phdd[k],
                thdd[k] * math.cos(roll) - thd[k] * phd[k] * math.sin(roll),
                -thdd[k] * math.sin(roll) - thd[k] * phd[k] * math.cos(roll),
            ]
        )
        acc_body = R.T @ np.array([0.0, 0.0, zdd[k]])
        zs_c = zd[k] + (R @ np.cross(om, geo.corner_positions_m).T)[2]
        zu = np.array([w[1][k] for w in wheel])
        zu_acc = np.array([w[2][k] for w in wheel])
        # stroke position: ratio times (body corner height - wheel height), positions from the same formulas
        zc_pos = z[k] + (R @ geo.corner_positions_m.T)[2] - geo.corner_positions_m[:, 2]
        stroke = geo.damper_ratio * (zc_pos - np.array([w[0][k] for w in wheel]))
        samples.append(
            dict(
                time_s=np.array(t[k]),
                accel_body_mps2=acc_body,
                angular_velocity_body_radps=om,
                angular_accel_body_radps2=al,
                euler_rad=np.array([roll, pitch, 0.0]),
                wheel_vertical_accel_mps2=zu_acc,
                damper_stroke_m=stroke,
                steering_rack_m=np.array(0.0),
                body_vertical_velocity_corner_mps=zs_c,
                wheel_vertical_velocity_mps=zu,
                damper_velocity_mps=geo.damper_ratio * (zs_c - zu),
                velocity_body_mps=np.zeros(3),
            )
        )
        truth["zs"].append(zs_c)
        truth["zu"].append(zu)
        truth["xmr"].append(geo.damper_ratio * (zs_c - zu))
    return samples, {k: np.asarray(v) for k, v in truth.items()}


@pytest.fixture(scope="module")
def synthetic():
    return synthetic_samples()
