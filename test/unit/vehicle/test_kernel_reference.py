"""The kernel against a stored reference trace (data/kernel_reference.npz).

The reference was written by data/make_kernel_reference.py (three 2 s runs: Belgian block
ride, lane change with the Bouc-Wen plant at constant currents, bump test). First written
from the kernel before its restructuring into small helpers (commit afb38f2, which the
restructured kernel 3aec1a6 reproduces); regenerated with the physics fixes of the next
commit (front wheels spinning on their axles without the extra Fx R pitch moment, rolling
resistance on the wheel spin, tyre damping ramp, zero-slip offsets faded at standstill),
which move it legitimately. The runs use the prismatic special case of the suspension
kinematics (roll centres on the ground, no camber gain, constant installation ratios), so
this is also the regression test of that special case. Regenerate only where a physics change is intended and say so
in the commit. Any change of the arithmetic beyond 1e-9 (relative to max(1, |value|))
fails here.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).with_name("data")


def _maker():
    spec = importlib.util.spec_from_file_location("make_kernel_reference", DATA / "make_kernel_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def current():
    mk = _maker()
    return mk, mk.runs()


def test_kernel_reproduces_the_reference_trace(current) -> None:
    mk, traces = current
    ref = np.load(DATA / "kernel_reference.npz")
    assert set(ref.files) == {f"{n}/{f}" for n in traces for f in mk.FIELDS}
    for name, tr in traces.items():
        for f in mk.FIELDS:
            a = np.asarray(getattr(tr, f), dtype=np.float64)
            b = ref[f"{name}/{f}"]
            assert a.shape == b.shape, f"{name}/{f}"
            err = np.max(np.abs(a - b) / np.maximum(1.0, np.abs(b)))
            assert err <= 1e-9, f"{name}/{f}: relative difference {err:.3g}"


def test_reference_trace_is_sensitive_to_the_physics() -> None:
    """A 1 % change of the tyre stiffness must move the stored figures by far more than 1e-9
    (so the comparison above can fail)."""
    import dataclasses

    from baja_sim import maneuvers as M
    from baja_sim.vehicle import kernel as K
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import VehicleParams

    p = VehicleParams()
    m = build_model(p)
    P = m.P.copy()
    P[K.P_KT] *= 1.01
    m2 = dataclasses.replace(m, P=P)
    tr = simulate(M.ride("belgian_block", 25.0, 2.0, output_rate_hz=50.0), p, model=m2)
    ref = np.load(DATA / "kernel_reference.npz")
    b = ref["ride/tyre_vertical_force_n"]
    assert np.max(np.abs(tr.tyre_vertical_force_n - b)) > 1.0
