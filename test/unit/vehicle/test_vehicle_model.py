"""12-DOF model: statics, linearised frequencies, energy, cornering, lift-off, determinism,
the controller hook, the batch runner and the Bouc-Wen plant wiring."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh

from baja_sim import maneuvers as M
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle import simulate, simulate_batch
from baja_sim.vehicle.model import RoadArrays, build_model, initial_state, outputs
from baja_sim.vehicle_params import GRAVITY_MPS2, PassiveDamperParams, VehicleParams

G = GRAVITY_MPS2
FLAT = RoadArrays.flat()


def _undamped_vertical_model():
    """Model with passive, tyre damping and tyre horizontal forces removed."""
    p = VehicleParams(passive_damper=PassiveDamperParams(c_fac=0.0))
    m = build_model(p)
    m.P[K.P_CT] = 0.0
    m.P[K.P_TYREH] = 0.0
    return p, m


def _run(m, x, seconds, h=0.0005):
    n = int(round(seconds / h))
    out_t = np.zeros(n + 1)
    out_x = np.zeros((n + 1, K.N_STATE))
    out_aux = np.zeros((n + 1, K.N_AUX))
    rack = np.zeros(n + 1)
    spin = np.zeros(n + 1)
    K.integrate(
        x,
        np.zeros(8),
        0.0,
        n + 1,
        h,
        1,
        m.P,
        m.damper_v,
        m.damper_f,
        m.tyre,
        FLAT.z,
        FLAT.s0,
        FLAT.ds,
        m.bw_levels,
        m.bw_table,
        rack,
        spin,
        np.zeros(4),
        0,
        np.zeros(2),
        0.0,
        1.0,
        1.0,
        out_t,
        out_x,
        out_aux,
        0,
    )
    return out_t, out_x, out_aux


def test_static_equilibrium_loads_and_split() -> None:
    p, m = _undamped_vertical_model()
    x = initial_state(m, 0.0)
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    fz = aux[K.A_FZ : K.A_FZ + 4]
    total = p.total_mass_kg * G
    assert fz.sum() == pytest.approx(total, rel=1e-9)
    # front/rear split of the sprung weight from the CoM position (moments about the front axle)
    a = p.mass.cg_from_front_pivot_m - p.geometry.front_axle_from_front_pivot_m
    rear_sprung = p.mass.sprung_mass_kg * G * a / p.geometry.wheelbase_m
    rear = fz[2] + fz[3] - 2 * p.mass.unsprung_mass_rear_kg * G
    assert rear == pytest.approx(rear_sprung, rel=1e-9)
    assert fz[0] == pytest.approx(fz[1]) and fz[2] == pytest.approx(fz[3])
    dx = np.empty(K.N_STATE)
    K.derivatives(
        0.0,
        x,
        np.zeros(6),
        m.P,
        m.damper_v,
        m.damper_f,
        m.tyre,
        FLAT.z,
        FLAT.s0,
        FLAT.ds,
        np.zeros(8),
        m.bw_levels,
        m.bw_table,
        dx,
        np.zeros(K.N_AUX),
        False,
    )
    assert np.max(np.abs(dx[6:20])) < 1e-9  # no acceleration at rest
    # CoM at the seed's height
    assert x[2] == pytest.approx(p.mass.cg_height_m)


def _linear_vertical(p, m):
    """Independent 7-DOF linearisation: q = [z, roll, pitch, s1..s4] (s relative travel)."""
    ms = p.mass.sprung_mass_kg
    mu = m.P[K.P_MU : K.P_MU + 4]
    hx, hy = m.P[K.P_HX : K.P_HX + 4], m.P[K.P_HY : K.P_HY + 4]
    ru = m.P[K.P_RU : K.P_RU + 4]
    area = math.pi * (p.spring.piston_diameter_m / 2) ** 2
    fpre = np.array([p.spring.precharge_front_pa] * 2 + [p.spring.precharge_rear_pa] * 2) * area
    l0 = np.array([p.spring.gas_column_front_m] * 2 + [p.spring.gas_column_rear_m] * 2)
    n = p.spring.polytropic_exponent
    xs = ru * m.static_travel_m
    f = fpre * (l0 / (l0 - xs)) ** n
    kw = ru**2 * n * f / (l0 - xs)  # wheel rate = ratio^2 dF/dx
    kt = m.P[K.P_KT]
    Mm = np.zeros((7, 7))
    Kk = np.zeros((7, 7))
    Mm[0, 0], Mm[1, 1], Mm[2, 2] = ms, p.mass.roll_inertia_kgm2, p.mass.pitch_inertia_kgm2
    for i in range(4):
        # wheel absolute vertical = z + y roll - x pitch + s_i
        e = np.zeros(7)
        e[0], e[1], e[2], e[3 + i] = 1.0, hy[i], -hx[i], 1.0
        Mm += mu[i] * np.outer(e, e)
        Kk += kt * np.outer(e, e)
        Kk[3 + i, 3 + i] += kw[i]
    # Geometric stiffness: with no horizontal tyre forces the CoM cannot move sideways or
    # fore-aft, so the body rotates about it; the wheel centres sit z_i below the CoM, hence
    # the tyre contact points (vertically below the centres) shift by -z_i * angle and the
    # static tyre loads give a second-order potential sum((Fz_i - m_i g) z_i) angle^2 / 2
    # (tyre spring: Fz_i z_i, wheel weight: -m_i g z_i) in roll and in pitch.
    zc = m.P[K.P_HZ : K.P_HZ + 4] + m.static_travel_m
    geo = np.sum((m.static_corner_load_n - mu * G) * zc)
    Kk[1, 1] += geo
    Kk[2, 2] += geo
    w2, vec = eigh(Kk, Mm)
    return np.sqrt(w2) / (2 * np.pi), vec


def _frequency(t, y):
    y = y - y.mean()
    s = np.signbit(y)
    idx = np.nonzero(s[1:] != s[:-1])[0]
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return (len(tc) - 1) / 2.0 / (tc[-1] - tc[0])


@pytest.mark.parametrize("mode", [0, 1, 2])
def test_small_amplitude_body_frequencies_match_linearised_model(mode: int) -> None:
    p, m = _undamped_vertical_model()
    freqs, vec = _linear_vertical(p, m)
    v = vec[:, mode]
    # body-dominated low modes: scale to 3 mm / 3 mrad peak
    v = v / np.max(np.abs(v[:3])) * 0.003
    x = initial_state(m, 0.0)
    x[2] += v[0]
    x[3] += v[1]
    x[4] += v[2]
    x[12:16] += v[3:7]
    t, X, _ = _run(m, x, 6.0)
    coord = [X[:, 2], X[:, 3], X[:, 4]][int(np.argmax(np.abs(v[:3]) / [1.0, 1.0, 1.0]))]
    assert freqs[mode] < 3.0  # a body mode
    assert _frequency(t, coord) == pytest.approx(freqs[mode], rel=0.02)


def _energy(m, p, X):
    ms = p.mass.sprung_mass_kg
    I = np.array([p.mass.roll_inertia_kgm2, p.mass.pitch_inertia_kgm2, p.mass.yaw_inertia_kgm2])
    mu = m.P[K.P_MU : K.P_MU + 4]
    hx, hy, hz = m.P[K.P_HX : K.P_HX + 4], m.P[K.P_HY : K.P_HY + 4], m.P[K.P_HZ : K.P_HZ + 4]
    ru = m.P[K.P_RU : K.P_RU + 4]
    area = math.pi * (p.spring.piston_diameter_m / 2) ** 2
    fpre = np.array([p.spring.precharge_front_pa] * 2 + [p.spring.precharge_rear_pa] * 2) * area
    l0 = np.array([p.spring.gas_column_front_m] * 2 + [p.spring.gas_column_rear_m] * 2)
    kt, r0 = m.P[K.P_KT], m.P[K.P_R0]
    out = []
    for x in X:
        A = np.empty((3, 3))
        K._rot(x[3], x[4], x[5], A)
        v, w = x[6:9], x[9:12]
        e = 0.5 * ms * v @ v + 0.5 * np.sum(I * w * w) + ms * G * x[2]
        for i in range(4):
            rho = np.array([hx[i], hy[i], hz[i] + x[12 + i]])
            vc = v + np.cross(w, rho) + np.array([0, 0, x[16 + i]])
            zc = x[2] + (A @ rho)[2]
            xu = ru[i] * x[12 + i]
            assert 0.0 <= xu < p.spring.bump_stop_onset_m
            e += 0.5 * mu[i] * vc @ vc + mu[i] * G * zc
            e += fpre[i] * l0[i] * math.log(l0[i] / (l0[i] - xu))  # isothermal gas (n = 1)
            d = r0 - zc
            e += 0.5 * kt * d * d if d > 0 else 0.0
        out.append(e)
    return np.array(out)


def test_free_vibration_conserves_energy_without_damping() -> None:
    p, m = _undamped_vertical_model()
    assert p.spring.polytropic_exponent == 1.0
    x = initial_state(m, 0.0)
    x[2] += 0.01
    x[3] += 0.01  # roll
    x[4] -= 0.008  # pitch
    x[12] += 0.005
    _t, X, _ = _run(m, x, 3.0)
    E = _energy(m, p, X[::20])
    swing = 0.5 * 3000.0 * 0.01  # order of the oscillation energy [J]
    assert np.ptp(E) < 1e-3 * swing
    # and it does oscillate (not a trivial constant state)
    assert np.ptp(X[:, 2]) > 0.01


def test_energy_decays_with_damping() -> None:
    p = VehicleParams()
    m = build_model(p)
    m.P[K.P_TYREH] = 0.0
    x = initial_state(m, 0.0)
    x[2] += 0.02
    _, X, _ = _run(m, x, 3.0)
    assert np.ptp(X[-1000:, 2]) < 0.1 * np.ptp(X[:1000, 2])


def test_steady_state_cornering_lateral_acceleration_is_v2_over_r() -> None:
    v = 15.0 / 3.6
    sc = M.Scenario("circle", duration_s=10.0, speed_mps=M.constant(v), rack_m=M.constant(0.006), output_rate_hz=100.0)
    tr = simulate(sc)
    sel = tr.time_s > 6.0
    xy = tr.position_m[sel, :2]
    # least-squares circle through the CoM path
    A = np.column_stack([2 * xy[:, 0], 2 * xy[:, 1], np.ones(len(xy))])
    bvec = (xy**2).sum(1)
    cx, cy, c = np.linalg.lstsq(A, bvec, rcond=None)[0]
    R = math.sqrt(c + cx**2 + cy**2)
    speed = np.hypot(tr.velocity_body_mps[sel, 0], tr.velocity_body_mps[sel, 1]).mean()
    ay = tr.accel_body_mps2[sel, 1].mean()
    assert 3.0 < R < 100.0
    assert ay == pytest.approx(speed**2 / R, rel=0.03)
    assert ay > 0  # left rack -> left turn -> acceleration to +y


def test_lift_off_gives_zero_tyre_force_and_free_fall() -> None:
    p = VehicleParams()
    m = build_model(p)
    x = initial_state(m, 5.0)
    x[2] += 0.3  # whole car 0.3 m above the road
    aux = outputs(0.0, x, np.array([0.0, 5.0 / 0.26, 0, 0, 0, 0]), (m, FLAT))
    assert np.all(aux[K.A_FZ : K.A_FZ + 4] == 0.0)
    assert np.all(aux[K.A_FX : K.A_FX + 4] == 0.0) and np.all(aux[K.A_FY : K.A_FY + 4] == 0.0)
    assert np.all(aux[K.A_CONTACT : K.A_CONTACT + 4] == 0.0)
    # with no external force but gravity the whole car's centre of mass falls at g
    # (the body alone does not at first: its springs still push it up)
    total = p.mass.sprung_mass_kg * aux[K.A_ACC + 2] + np.sum(m.P[K.P_MU : K.P_MU + 4] * aux[K.A_WACC : K.A_WACC + 4])
    assert total == pytest.approx(-p.total_mass_kg * G, rel=1e-9)


def test_one_wheel_off_the_ground_carries_nothing() -> None:
    m = build_model(VehicleParams())
    x = initial_state(m, 0.0)
    x[3] = 0.2  # roll right side down 0.2 rad: left wheels rise off the ground
    aux = outputs(0.0, x, np.zeros(6), (m, FLAT))
    fz = aux[K.A_FZ : K.A_FZ + 4]
    assert fz[0] == 0.0 and fz[2] == 0.0 and fz[1] > 0.0 and fz[3] > 0.0


def test_runs_are_deterministic_for_a_seed() -> None:
    a = simulate(M.ride("iso8608:D", 20.0, 1.0, seed=3, output_rate_hz=200.0))
    b = simulate(M.ride("iso8608:D", 20.0, 1.0, seed=3, output_rate_hz=200.0))
    c = simulate(M.ride("iso8608:D", 20.0, 1.0, seed=4, output_rate_hz=200.0))
    assert np.array_equal(a.accel_body_mps2, b.accel_body_mps2)
    assert not np.array_equal(a.accel_body_mps2, c.accel_body_mps2)


class _StepController:
    period_s = 0.01

    def __init__(self, force: float) -> None:
        self.force = force
        self.calls: list[float] = []
        self.keys: set[str] = set()

    def step(self, sample):
        self.calls.append(float(sample["time_s"]))
        self.keys = set(sample)
        return [self.force] * 4 if sample["time_s"] >= 0.1 - 1e-9 else [0.0] * 4


def test_controller_hook_samples_at_period_and_acts_one_period_later() -> None:
    ctl = _StepController(300.0)
    sc = M.ride("flat", 20.0, 0.3, output_rate_hz=1000.0)
    tr = simulate(sc, controller=ctl)
    assert len(ctl.calls) == 31
    assert np.allclose(np.diff(ctl.calls), 0.01)
    assert {"damper_velocity_mps", "body_vertical_velocity_corner_mps", "wheel_vertical_velocity_mps"} <= ctl.keys
    f = tr.mr_damper_force_n[:, 0]
    t = tr.time_s
    assert np.all(f[t < 0.11 - 1e-9] == 0.0)  # commanded at 0.10 s, effective at 0.11 s
    assert np.all(f[t >= 0.11 - 1e-9] == 300.0)
    # tension in the MR dampers pulls the body down relative to the wheels: travel decreases
    assert tr.wheel_travel_m[-1, 0] > tr.wheel_travel_m[100, 0]


def test_batch_equals_single_runs() -> None:
    sc = M.ride("iso8608:C", 20.0, 0.5, seed=1, output_rate_hz=200.0)
    ps = [VehicleParams(passive_damper=PassiveDamperParams(c_fac=c)) for c in (0.2, 1.0)]
    batch = simulate_batch(sc, ps)
    for p, tb in zip(ps, batch):
        ts = simulate(sc, p)
        assert np.allclose(tb.accel_body_mps2, ts.accel_body_mps2, atol=1e-9)
    assert not np.allclose(batch[0].accel_body_mps2, batch[1].accel_body_mps2)


def test_bouc_wen_plant_at_rest_gives_the_accumulator_force() -> None:
    from baja_control.damper.presets import bouc_wen_table_si

    _levels, table = bouc_wen_table_si("table_3_7")
    sc = M.ride("flat", 20.0, 0.2, output_rate_hz=1000.0)
    tr = simulate(sc, plant="bouc_wen")
    # at t = 0: x = 0, v = 0, z = 0, I = 0 -> F = F0 of the 0 A row (seed about -140 N)
    assert tr.mr_damper_force_n[0, 0] == pytest.approx(table[0, 7], abs=1e-6)
    assert np.all(np.isfinite(tr.mr_damper_force_n))
