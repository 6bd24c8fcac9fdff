"""Seed Appendix A, Table A-2 (pitch): the geometry it implies and its nine runs reproduced.

The table gives per run k, omega_d (2 decimals), zeta, and the outputs I_O and
I_pitch; it gives neither L_force, d_axis nor I_components. Inverting eq. 49
on run 1 gives L_force = 1.5143 m; I_O - I_pitch is 132.88 kg m^2 in every
run, which is I_components + M d_axis^2 (eq. 53). With the pivot at the
tilt-test pivot R, d_axis = sqrt(b^2 + h^2) = 0.7211 m (Table 4-1), so
M d^2 = 130.87 and I_components = 2.01 kg m^2. Runs 2-9 and the average are
then computed by the project code from their own k, omega_d, zeta.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baja_sim.identify.inertia import PivotGeometry, inertia_from_period

M_BAJA = 251.71  # Table 4-1
B_COM, H_COM = 0.6096, 0.3851  # Table 4-1
I_O = np.array([223.73, 222.73, 222.55, 223.23, 223.23, 223.50, 223.96, 224.52, 223.75])
I_PITCH = np.array([90.85, 89.85, 89.67, 90.35, 90.35, 90.62, 91.08, 91.63, 90.87])
OMEGA_D = np.array([12.40, 12.48, 12.46, 12.40, 12.40, 12.42, 12.37, 12.34, 12.34])
ZETA = np.array([0.00069, 0.00064, 0.00050, 0.00064, 0.00056, 0.00038, 0.00063, 0.00064, 0.00061])
TAU_N = np.array([0.51, 0.50, 0.50, 0.51, 0.51, 0.51, 0.51, 0.51, 0.51])
K = np.array([15000, 15131, 15069, 14966, 14966, 15041, 14945, 14905, 14854], dtype=float)
AVERAGE_I_O, AVERAGE_I_PITCH, AVERAGE_K = 223.47, 90.58, 14986.33
#: omega_d is printed to 0.005 rad/s: I ~ 1/omega^2 carries 2 * 0.005 / 12.3 = 0.08 % (0.18 kg m^2).
ROUNDING_KGM2 = 2 * 0.005 / 12.34 * 224.52 + 0.01


def implied_geometry() -> PivotGeometry:
    """L_force and I_components from run 1 only (eq. 49 and 53 inverted)."""
    tau_n = math.sqrt(1 - ZETA[0] ** 2) * 2 * math.pi / OMEGA_D[0]
    lever = math.sqrt(I_O[0] * (2 * math.pi) ** 2 / (tau_n**2 * K[0]))
    d_axis = math.hypot(B_COM, H_COM)
    fixture = (I_O[0] - I_PITCH[0]) - M_BAJA * d_axis**2
    return PivotGeometry(lever, d_axis, fixture, M_BAJA)


def test_implied_geometry():
    g = implied_geometry()
    assert g.lever_arm_m == pytest.approx(1.5144, abs=0.0005)
    assert g.axis_distance_m == pytest.approx(0.72105, abs=1e-5)
    assert g.fixture_inertia_kgm2 == pytest.approx(2.01, abs=0.02)
    assert float(np.mean(K)) == pytest.approx(AVERAGE_K, abs=0.005)


def test_runs_2_to_9_and_average_reproduced():
    g = implied_geometry()
    got = np.array([inertia_from_period(2 * math.pi / w, z, k, g) for w, z, k in zip(OMEGA_D, ZETA, K)])
    tau_n, i_o, i_pitch = got[:, 0], got[:, 1], got[:, 2]
    np.testing.assert_allclose(i_o[1:], I_O[1:], atol=ROUNDING_KGM2)
    np.testing.assert_allclose(i_pitch[1:], I_PITCH[1:], atol=ROUNDING_KGM2)
    np.testing.assert_array_equal(np.round(tau_n, 2), TAU_N)  # printed to 2 decimals
    assert float(np.mean(i_o)) == pytest.approx(AVERAGE_I_O, abs=0.06)
    assert float(np.mean(i_pitch)) == pytest.approx(AVERAGE_I_PITCH, abs=0.06)


def test_damping_this_small_does_not_change_the_period():
    # Appendix A: omega_d = omega_n to the printed digits, so eq. 52 changes I by < 1e-6.
    tau_d = 2 * math.pi / 12.40
    g = implied_geometry()
    assert inertia_from_period(tau_d, 0.00069, 15000.0, g)[1] == pytest.approx(
        inertia_from_period(tau_d, 0.0, 15000.0, g)[1], rel=1e-6
    )
