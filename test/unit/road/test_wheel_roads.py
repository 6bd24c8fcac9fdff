"""Tandem-cam contact per axle: one effective track per wheel from each axle's static load,
and the vehicle kernel reading row i of a (4, N) road for corner i."""

from __future__ import annotations

import numpy as np
import pytest

from baja_control.errors import ModelInputError
from baja_sim.road import bump_road
from baja_sim.road.contact import effective_profile, wheel_roads
from baja_sim.road.tandem_cam import TandemCamParams, static_contact_length, tandem_cam_track

R0, KZ = 0.267, 80_000.0  # config/baja_razr.tir: unloaded radius [m], vertical stiffness [N/m]
FRONT_N, REAR_N = 882.0, 588.0  # static tyre loads per axle, base car at 1.6 m wheelbase [N]


@pytest.fixture(scope="module")
def road():
    # a short sharp bump on the left track only: the cams' spacing shows in its effective shape
    return bump_road(0.03, 0.05, "rectangle", (2.0,), 4.0, 0.005, tracks="left")


def test_rows_are_each_axles_effective_tracks(road):
    z = wheel_roads(road, R0, KZ, (FRONT_N, REAR_N))
    assert z.shape == (4, road.n_samples) and z.flags.c_contiguous
    for rows, load in (((0, 1), FRONT_N), ((2, 3), REAR_N)):
        eff = effective_profile(road, R0, KZ, load)
        np.testing.assert_array_equal(z[rows[0]], eff.z_left_m)
        np.testing.assert_array_equal(z[rows[1]], eff.z_right_m)
    # independently: the tandem cams for the rear's contact length, l_s = 0.8 x 2a(Fz)
    two_a = 2.0 * np.sqrt(2.0 * R0 * (REAR_N / KZ) - (REAR_N / KZ) ** 2)
    assert static_contact_length(R0, KZ, REAR_N) == pytest.approx(two_a)
    w, _ = tandem_cam_track(road.z_left_m, road.ds_m, TandemCamParams(unloaded_radius_m=R0, contact_length_m=two_a))
    np.testing.assert_allclose(z[2], w, atol=1e-15)
    # the heavier front axle's longer contact spreads the bump further: wider plateau of half height
    half = 0.5 * z[0].max()
    assert np.sum(z[0] > half) != np.sum(z[2] > half)
    assert not np.array_equal(z[0], z[2])


def test_equal_loads_and_the_rigid_disc_give_equal_axles(road):
    z = wheel_roads(road, R0, KZ, (700.0, 700.0))
    np.testing.assert_array_equal(z[:2], z[2:])
    disc = wheel_roads(road, R0, KZ, (FRONT_N, REAR_N), contact="rigid_disc")
    np.testing.assert_array_equal(disc[:2], disc[2:])


@pytest.mark.parametrize("loads", [(900.0,), (900.0, -1.0), (np.nan, 500.0)])
def test_bad_loads(road, loads):
    with pytest.raises(ModelInputError, match="axle_loads_n"):
        wheel_roads(road, R0, KZ, loads)


def test_kernel_reads_one_row_per_corner():
    """A (4, N) road whose rows repeat a (2, N) one gives the same derivatives; raising one
    row raises the road height under that corner only, and its tyre force by k_z x 1 cm."""
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle.model import RoadArrays, build_model, f, initial_state, outputs
    from baja_sim.vehicle_params import VehicleParams

    model = build_model(VehicleParams())
    two = np.zeros((2, 200))
    x = initial_state(model, 5.0, 0.0)
    u = np.zeros(K.N_INPUT)
    base = RoadArrays(two, -1.0, 0.01)
    np.testing.assert_array_equal(
        f(0.0, x, u, (model, base)), f(0.0, x, u, (model, RoadArrays(np.vstack([two, two]), -1.0, 0.01)))
    )
    aux0 = outputs(0.0, x, u, (model, base))
    kt = float(model.P[K.P_KT])
    for corner in range(4):
        four = np.zeros((4, 200))
        four[corner] += 0.01
        aux = outputs(0.0, x, u, (model, RoadArrays(four, -1.0, 0.01)))
        dz = aux[K.A_ZROAD : K.A_ZROAD + 4] - aux0[K.A_ZROAD : K.A_ZROAD + 4]
        np.testing.assert_allclose(dz, 0.01 * (np.arange(4) == corner), atol=1e-12)
        dfz = aux[K.A_FZ : K.A_FZ + 4] - aux0[K.A_FZ : K.A_FZ + 4]
        assert dfz[corner] == pytest.approx(kt * 0.01, rel=0.05)  # plus the damping ramp's share
        assert np.all(np.abs(np.delete(dfz, corner)) < 1e-9)
