"""The tyre's vertical damping from a damping ratio (drop test), the large-slip guard, slip
relaxation, and the drive: a power- and torque-limited torque source behind the driver's
PI speed controller beside the prescribed axle speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim import maneuvers as M
from baja_sim.tyre.pac89 import IDX_GUARD, pac89_forces
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import build_model, relaxation_length_m
from baja_sim.vehicle.runner import drive_figures, simulate_detailed
from baja_sim.vehicle_params import VehicleParams


def _ratio_car(zeta: float = 0.07) -> VehicleParams:
    p = VehicleParams()
    return p.replace(tyre=p.tyre.replace(vertical_damping_from="damping_ratio", vertical_damping_ratio=zeta))


def _drop(m: float, kt: float, ct: float, ramp: float, h0: float = 0.05, t_end: float = 2.0):
    """A mass dropped from ``h0`` onto the kernel's tyre force law (pendulum drop test, seed
    Ch. 4.2.4): the apex heights of its rebounds [m]. Semi-implicit Euler at 10 us."""
    g = 9.81
    dt = 1.0e-5
    z, v = h0, 0.0  # height of the mass above first contact (deflection = -z)
    apex = []
    prev_v = v
    for _ in range(int(t_end / dt)):
        f = K.tyre_normal_force(-z, v * -1.0, kt, ct, ramp)
        v += (f / m - g) * dt
        z += v * dt
        if prev_v > 0.0 >= v and z > 0.0:
            apex.append(z)
        prev_v = v
    return np.array(apex)


def _ring(m: float, kt: float, ct: float, ramp: float, dz0: float = 5.0e-4, t_end: float = 0.5):
    """A mass resting on the kernel's tyre force law, displaced by ``dz0`` and released
    (never lifting off): the peaks of its deflection about the static one [m]."""
    g = 9.81
    dt = 1.0e-5
    x_s = m * g / kt
    x, v = x_s + dz0, 0.0  # deflection [m] and its rate [m/s]
    peaks = []
    prev_v = v
    for _ in range(int(t_end / dt)):
        f = K.tyre_normal_force(x, v, kt, ct, ramp)
        v += (m * g - f) / m * dt
        x += v * dt
        if prev_v > 0.0 >= v:
            peaks.append(x - x_s)
        prev_v = v
    return np.array(peaks)


@pytest.mark.parametrize("zeta", [0.05, 0.07, 0.1])
def test_the_wheel_on_its_tyre_rings_with_the_configured_damping_ratio(zeta):
    """Seed eq. 50-51: the logarithmic decrement of successive amplitudes of the free
    oscillation is 2 pi zeta / sqrt(1 - zeta^2) (closed form for the linear tyre)."""
    p = _ratio_car(zeta)
    P = build_model(p).P
    mu = p.mass.unsprung_mass_front_kg
    peaks = _ring(mu, P[K.P_KT], P[K.P_CT], 0.0)
    assert len(peaks) >= 4
    dec = np.log(peaks[:-1] / peaks[1:])
    expected = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta * zeta)
    assert np.all(np.abs(dec[:3] / expected - 1.0) < 0.01)


@pytest.mark.parametrize("zeta", [0.05, 0.07, 0.1])
def test_drop_test_rebounds_for_several_oscillations(zeta):
    """The seed's drop test (Ch. 4.2.4): the tyre dropped rebounds for several oscillations.
    Its rebound heights fall by about the square of the restitution exp(-zeta pi /
    sqrt(1 - zeta^2)); the tyre cannot pull on the road, so it leaves the ground while
    still deflected and loses somewhat more (the damping ratio read from the heights by
    eq. 50-51 lies 0-30 % above the configured one)."""
    p = _ratio_car(zeta)
    P = build_model(p).P
    apex = _drop(p.mass.unsprung_mass_front_kg, P[K.P_KT], P[K.P_CT], 0.0)
    assert len(apex) >= 3
    dec = math.log(apex[0] / apex[1])  # the heights fall by e^2 per rebound: one full decrement
    zeta_read = dec / math.sqrt(4.0 * math.pi**2 + dec**2)
    assert zeta <= zeta_read <= 1.3 * zeta


def test_the_property_files_damping_is_overdamped_on_wheel_hop():
    p = VehicleParams()
    P = build_model(p).P
    zeta = P[K.P_CT] / (2.0 * math.sqrt(P[K.P_KT] * p.mass.unsprung_mass_front_kg))
    assert 1.4 < zeta < 1.7  # the 3.1 N s/mm of the .tir: no rebound at all
    apex = _drop(p.mass.unsprung_mass_front_kg, P[K.P_KT], P[K.P_CT], 0.0)
    assert len(apex) == 0
    P2 = build_model(_ratio_car(0.07)).P
    assert P2[K.P_CT] == pytest.approx(2 * 0.07 * math.sqrt(P[K.P_KT] * 12.0))


def test_large_slip_guard_keeps_the_drive_force_from_reversing():
    p = VehicleParams()
    p = p.replace(tyre=p.tyre.replace(large_slip_guard=True))
    m = build_model(p)
    assert m.tyre[IDX_GUARD] == 1.0
    fz = float(m.static_corner_load_n[2])
    kappa = np.linspace(0.0, 3.0, 301)
    fx = np.asarray(pac89_forces(m.tyre, fz, kappa, 0.0)[0])
    peak = int(np.argmax(fx))
    assert np.all(fx[peak:] > 0.5 * fx[peak])  # held near the peak, positive at 300 % slip
    off = build_model(p.replace(tyre=p.tyre.replace(large_slip_guard=False)))
    fx_off = np.asarray(pac89_forces(off.tyre, fz, kappa, 0.0)[0])
    assert np.min(fx_off[kappa > 1.1]) < 0.0  # the fit's artefact the guard removes


def test_relaxation_length_is_cornering_stiffness_over_lateral_stiffness():
    p = VehicleParams()
    m = build_model(p)
    fz = float(np.mean(m.static_corner_load_n))
    d = 1e-3
    c_alpha = float(np.asarray(pac89_forces(m.tyre, fz, 0.0, d)[1] - pac89_forces(m.tyre, fz, 0.0, -d)[1])) / (2 * d)
    assert relaxation_length_m(_props(p), m.tyre, fz) == pytest.approx(abs(c_alpha) / 150e3, rel=1e-3)
    assert 0.05 < m.P[K.P_SIGY] < 0.5


def _props(p: VehicleParams):
    from baja_control.params.paths import resolve_config
    from baja_sim.tyre import load_tir

    return load_tir(resolve_config(p.tyre.property_file, "tyre.property_file"))


def test_relaxation_lags_the_lateral_force_by_sigma_over_speed():
    """A small step steer (0.6 deg, the linear range) on the flat: with relaxation the front
    lateral force builds up with the time constant sigma / V (first order), without it at once."""
    p = VehicleParams()
    v = 25.0 / 3.6

    def run(relax: bool):
        q = p.replace(tyre=p.tyre.replace(relaxation=relax))
        sc = M.Scenario(
            "step", 0.6, M.constant(v), rack_m=lambda t: 0.0005 * (np.asarray(t) >= 0.2), output_rate_hz=1000.0
        )
        tr, _ = simulate_detailed(sc, q)
        return tr.time_s, tr.tyre_lateral_force_n[:, 0], build_model(q).P[K.P_SIGY]

    t, fy0, _ = run(False)
    _, fy1, sigma = run(True)
    tau = sigma / v
    base = fy0[int(np.searchsorted(t, 0.19))]
    # 2 ms after the step the unrelaxed force has jumped, the relaxed one has covered about
    # 1 - exp(-2 ms / tau) of that jump
    k = int(np.searchsorted(t, 0.2 + 0.002))
    frac = (fy1[k] - base) / (fy0[k] - base)
    expected = 1.0 - math.exp(-0.002 / tau)
    assert 0.5 * expected < frac < 1.6 * expected
    # five time constants later the two agree again (the car's own response dominates)
    k5 = int(np.searchsorted(t, 0.2 + 5 * tau))
    assert abs(fy1[k5] - fy0[k5]) < 0.3 * abs(fy0[k5] - base)


def _torque(p: VehicleParams | None = None) -> VehicleParams:
    p = p or VehicleParams()
    return p.replace(drive=p.drive.replace(mode="torque"))


def test_torque_source_holds_steady_speed_against_the_rolling_resistance():
    p = _torque()
    v = 25.0 / 3.6
    tr, aux = simulate_detailed(M.ride("flat", 25.0, 10.0, output_rate_hz=100.0), p)
    tail = slice(len(tr.time_s) // 2, None)
    assert np.max(np.abs(tr.velocity_body_mps[tail, 0] - v)) < 0.01
    # the drive force at the rear radius balances the rolling resistance of all four tyres
    # (the .tir's ROLLING_RESISTANCE x the tyre loads), the car's only resistance
    props = _props(p)
    rr = props.rolling_resistance * np.sum(tr.tyre_vertical_force_n[tail], axis=1)
    assert np.mean(aux[tail, K.A_DRIVE_F]) == pytest.approx(np.mean(rr), rel=0.05)


def test_power_never_exceeds_the_engine_and_the_torque_source_is_power_limited():
    """A step in the target speed from 15 to 40 km/h: full power until the speed is reached,
    never above 7.5 kW (times the driveline efficiency) at the axle."""
    p = _torque()
    sc = M.Scenario(
        "accelerate",
        12.0,
        lambda t: np.where(np.asarray(t) < 1.0, 15.0 / 3.6, 40.0 / 3.6),
        output_rate_hz=200.0,
    )
    tr, aux = simulate_detailed(sc, p)
    power = aux[:, K.A_DRIVE_P]
    limit = p.drive.engine_power_w * p.drive.driveline_efficiency
    assert np.max(power) <= limit * (1.0 + 1e-9)
    assert np.max(power) <= 7500.0
    assert np.max(power) > 0.95 * limit  # it does use the power
    assert np.max(aux[:, K.A_DRIVE_T]) <= p.drive.max_axle_torque_nm * (1 + 1e-9)
    # the car reaches the target, but no sooner than the power allows: the kinetic energy
    # gained by then is at most the limit x the time under power
    v = tr.velocity_body_mps[:, 0]
    k = int(np.argmax(v >= 39.0 / 3.6))
    assert v[k] >= 39.0 / 3.6
    gained = 0.5 * p.total_mass_kg * (v[k] ** 2 - (15.0 / 3.6) ** 2)
    assert tr.time_s[k] - 1.0 >= gained / limit
    figs = drive_figures("torque", aux)
    assert figs["drive_power_max_w"] == pytest.approx(float(np.max(power)))


def test_lane_change_both_drive_modes():
    """The seed's single lane change with the prescribed axle speed and with the torque
    source: the same path within a few per cent; the prescribed speed takes more drive
    force than the engine could give at 25 km/h (eta P / v), the torque source never does."""
    p = VehicleParams()
    v = 25.0 / 3.6
    out = {}
    for mode in ("prescribed_speed", "torque"):
        q = p.replace(drive=p.drive.replace(mode=mode))
        tr, aux = simulate_detailed(M.single_lane_change(25.0), q)
        out[mode] = (tr, drive_figures(mode, aux))
    (t0, f0), (t1, f1) = out["prescribed_speed"], out["torque"]
    yaw0 = np.max(np.abs(t0.angular_velocity_body_radps[:, 2]))
    yaw1 = np.max(np.abs(t1.angular_velocity_body_radps[:, 2]))
    assert yaw1 == pytest.approx(yaw0, rel=0.1)
    assert t1.position_m[-1, 1] == pytest.approx(t0.position_m[-1, 1], rel=0.1)
    limit = p.drive.engine_power_w * p.drive.driveline_efficiency
    assert f1["drive_power_max_w"] <= limit * (1 + 1e-9)
    assert f0["drive_mode"] == "prescribed_speed" and f1["drive_mode"] == "torque"
    assert f0["drive_force_max_n"] > f1["drive_force_max_n"]
    assert np.min(t1.velocity_body_mps[:, 0]) > 0.9 * v


def test_run_summary_reports_the_drive():
    from baja_sim.api import HandlingSpec, run_handling

    res = run_handling(HandlingSpec(maneuver="single_lane_change", speed_kmh=25.0), _torque())
    for key in ("drive_mode", "drive_force_max_n", "drive_power_max_w", "drive_power_mean_w"):
        assert key in res.summary
    assert res.summary["drive_mode"] == "torque"
