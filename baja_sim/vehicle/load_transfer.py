"""Steady-state lateral load transfer of the model in closed form (linear, flat road).

What a steady corner at lateral acceleration a_y does to the four tyre loads, from the
model's own parameters (no simulation): the textbook split of the overturning moment into

- the geometric part through each axle's roll centre (height h_rc): m_s,axle a_y h_rc / t,
- the elastic part through the springs: K_axle phi / t, with the roll angle
  phi = m_s a_y (h - h_ra) / (K_f + K_r - m_s g e) about the roll axis (height h_ra under
  the CoM), K_axle = k_wheel t^2 / 2 from the wheel rate at rest in series with the tyre
  (no anti-roll bars: the seed's car has none), and e the CoM's sideways shift over the
  contact points per radian of roll: h - h_ra for a linkage whose contact points stay put
  (the swing-arm kinematics), but h - h_wheel for the prismatic slide, whose wheels move
  sideways with the body (the contact point stays under the wheel centre),
- the unsprung masses' own part: 2 m_u a_y h_wheel / t.

Per wheel the outer load rises and the inner load falls by the axle's transfer. Two
thresholds follow per axle: the inner unit tops out (rests on its rebound stop) when its
sprung load falls below the gas preload seen at the wheel (ratio at full droop x preload):
the springs' roll stiffness ends there and the linear estimate with it; the inner tyre
would leave the road when the transfer reaches its static load (linear extrapolation: the
topped-out inner corner is stiffer, so the real split moves towards that axle).
Sign convention: a_y > 0 is a left turn (REP-103), the right wheels are then the outer ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import build_model
from baja_sim.vehicle_params import GRAVITY_MPS2, VehicleParams


@dataclass(frozen=True)
class LoadTransfer:
    """Closed-form steady-state figures; axle pairs are (front, rear), corners FL, FR, RL, RR."""

    static_load_n: np.ndarray  # (4,) tyre loads at rest [N]
    sprung_load_n: np.ndarray  # (4,) sprung part of it [N]
    wheel_preload_n: np.ndarray  # (4,) gas preload at the wheel, ratio at full droop [N]
    wheel_rate_npm: np.ndarray  # (2,) spring wheel rate at rest [N/m]
    roll_stiffness_nm_per_rad: np.ndarray  # (2,) springs in series with the tyres [N m/rad]
    roll_axis_height_m: float  # under the CoM [m]
    roll_gradient_rad_per_g: float  # [rad per g]
    transfer_n_per_g: np.ndarray  # (2,) per wheel, outer up / inner down [N per g]
    total_transfer_n_per_g: float  # sum of both axles' per-wheel transfer [N per g]

    @property
    def rear_share(self) -> float:
        """Share of the lateral load transfer the rear axle carries [1]."""
        return float(self.transfer_n_per_g[1] / self.total_transfer_n_per_g)

    @property
    def top_out_g(self) -> np.ndarray:
        """(2,) lateral acceleration at which the inner unit reaches its rebound stop [g]."""
        return (self.sprung_load_n[[0, 2]] - self.wheel_preload_n[[0, 2]]) / self.transfer_n_per_g

    @property
    def lift_off_g(self) -> np.ndarray:
        """(2,) lateral acceleration at which the inner tyre would leave the road, linear [g]."""
        return self.static_load_n[[0, 2]] / self.transfer_n_per_g

    def loads_n(self, ay_g: float) -> np.ndarray:
        """(4,) tyre loads in a steady corner at ``ay_g`` [g] (linear, no top-out) [N]."""
        d = ay_g * self.transfer_n_per_g
        return self.static_load_n + np.array([-d[0], d[0], -d[1], d[1]])


def _wheel_rate(model, i: int, step_m: float = 1e-5) -> tuple[float, float]:
    """(spring wheel rate [N/m], sprung wheel load [N]) of corner ``i`` at rest."""
    P = model.P

    def wheel_force(s: float) -> float:
        ru, xu, _, _ = K.installation(i, s, P)
        return ru * K.gas_spring_force(
            xu, P[K.P_FPRE + i], P[K.P_L0 + i], P[K.P_NPOLY], P[K.P_KRB], P[K.P_KBS], P[K.P_XON], P[K.P_STROKE]
        )

    s = float(model.static_travel_m[i])
    return (wheel_force(s + step_m) - wheel_force(s - step_m)) / (2.0 * step_m), wheel_force(s)


def steady_load_transfer(params: VehicleParams) -> LoadTransfer:
    """The closed-form figures of :class:`LoadTransfer` for ``params``."""
    m = build_model(params)
    P = m.P
    g = GRAVITY_MPS2
    ms, h = params.mass.sprung_mass_kg, params.mass.cg_height_m
    a, b = float(P[K.P_HX]), float(-P[K.P_HX + 2])  # CoM behind the front / ahead of the rear axle
    L = a + b
    tracks = (2.0 * float(P[K.P_HY]), 2.0 * float(P[K.P_HY + 2]))
    kt = float(P[K.P_KT])
    rates, sprung = zip(*(_wheel_rate(m, i) for i in range(4)))
    k_wheel = np.array([rates[0], rates[2]])
    k_series = k_wheel * kt / (k_wheel + kt)
    K_roll = k_series * np.array(tracks) ** 2 / 2.0
    if P[K.P_KINTAB] > 0.5:  # hard points: the static kinematic roll centres of the tables
        h_rc = np.array([P[K.P_RCSTAT], P[K.P_RCSTAT + 2]])
    else:
        h_rc = np.array([params.suspension.roll_centre_height_front_m, params.suspension.roll_centre_height_rear_m])
    h_ra = float(h_rc[0] + (h_rc[1] - h_rc[0]) * a / L)
    arm = h - h_ra
    ms_axle = ms * np.array([b, a]) / L
    mu = np.array([P[K.P_MU], P[K.P_MU + 2]])
    h_wheel = P[K.P_R0] - m.static_corner_load_n[[0, 2]] / kt
    prismatic = P[K.P_KINTAB] < 0.5 and not (np.any(P[K.P_KTH : K.P_KTH + 4]) or np.any(P[K.P_SLANT : K.P_SLANT + 4]))
    shift = h - float(np.dot(ms_axle, h_wheel) / ms) if prismatic else arm
    phi = ms * g * arm / (K_roll.sum() - ms * g * shift)  # per g
    transfer = (K_roll * phi + ms_axle * g * h_rc + 2.0 * mu * g * h_wheel) / np.array(tracks)
    preload = np.array([K.installation(i, 0.0, P)[0] * P[K.P_FPRE + i] for i in range(4)])
    return LoadTransfer(
        static_load_n=m.static_corner_load_n.copy(),
        sprung_load_n=np.array(sprung),
        wheel_preload_n=preload,
        wheel_rate_npm=k_wheel,
        roll_stiffness_nm_per_rad=K_roll,
        roll_axis_height_m=h_ra,
        roll_gradient_rad_per_g=float(phi),
        transfer_n_per_g=transfer,
        total_transfer_n_per_g=float(transfer.sum()),
    )


def describe(lt: LoadTransfer, ay_g: float = 0.85) -> str:
    """A few lines of the figures (for reports and the command line)."""
    f = lt
    return "\n".join(
        [
            (
                f"static loads FL/FR/RL/RR {np.round(f.static_load_n).astype(int).tolist()} N, sprung "
                f"{np.round(f.sprung_load_n).astype(int).tolist()} N, preload at the wheel "
                f"{np.round(f.wheel_preload_n).astype(int).tolist()} N"
            ),
            (
                f"wheel rates front/rear {f.wheel_rate_npm[0] / 1e3:.2f}/{f.wheel_rate_npm[1] / 1e3:.2f} N/mm, "
                "roll stiffness "
                f"{f.roll_stiffness_nm_per_rad[0]:.0f}/{f.roll_stiffness_nm_per_rad[1]:.0f} N m/rad (rear share of the "
                f"transfer {f.rear_share:.2f}), roll axis {f.roll_axis_height_m:.3f} m, roll "
                f"{math.degrees(f.roll_gradient_rad_per_g):.1f} deg/g"
            ),
            (
                f"transfer per wheel front/rear {f.transfer_n_per_g[0]:.0f}/{f.transfer_n_per_g[1]:.0f} N/g; "
                f"at {ay_g:g} g "
                f"{ay_g * f.transfer_n_per_g[0]:.0f}/{ay_g * f.transfer_n_per_g[1]:.0f} N"
            ),
            (
                f"inner unit tops out at {f.top_out_g[0]:.2f}/{f.top_out_g[1]:.2f} g, inner tyre lifts (linear) at "
                f"{f.lift_off_g[0]:.2f}/{f.lift_off_g[1]:.2f} g; the rear lifts at {ay_g:g} g "
                "only with a rear share of "
                f"{f.static_load_n[2] / (ay_g * f.total_transfer_n_per_g):.2f}"
            ),
        ]
    )
