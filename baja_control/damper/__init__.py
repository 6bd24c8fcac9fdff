"""MR damper models of the seed's Ch. 2.6.3 / 3 (LORD RD-8041-1), fitted from data, with inverses.

Conventions (whole package, public API in SI):
- displacement ``x`` [m] and velocity ``v`` [m/s] positive in EXTENSION;
- force ``F`` [N] positive in TENSION (resists extension), so the accumulator
  offset F0 (seed about -140 N) is negative, as printed in the seed;
- current ``I`` [A], clamped to [0, I_max] (I_max = 2.0 A, seed Ch. 3.1, 5.2.3).
- Arrays: time is axis 0; any trailing axes (e.g. 4 corners [FL, FR, RL, RR]) broadcast.
- The seed fitted Bouc-Wen in mm and mm/s (c in N s/mm, k in N/mm, Ch. 3.2.2). Presets keep
  the seed's numbers and units; :func:`baja_control.damper.presets.bouc_wen_table_si`
  converts: c, k x1000; A, beta, gamma x1000 [1/m]; alpha [N], n [-], F0 [N] unchanged;
  z is the same dimensionless variable in both unit systems.

Fast API for the damper controller (per 100 Hz cycle, 4 corners, numpy float arrays of
shape (4,) or scalars)::

    from baja_control.damper import seed_polynomial_model, seed_off_state_model
    poly = seed_polynomial_model()          # Table 3-14 (Random #1, split by accel. sign)
    i_a = poly.current_for_force(force_n, velocity_mps, selector)   # eq. 21, clamped [0, I_max]
    f_n = poly.force(velocity_mps, current_a, selector)             # eq. 20
    # selector: sign of the piston ACCELERATION (Table 3-14: >= 0 -> "positive" set)
    # (for a displacement-split model, Table 3-13, the sign of the displacement).
    off = seed_off_state_model()            # Kwok at 0 A, FITTED BY US (see presets)
    f0 = off.force(displacement_m, velocity_mps)
    cmd = CurrentCommand(poly, off)         # the seed's Ch. 5.2.3 logic in one call:
    i_a, f_n = cmd(force_demand_n, velocity_mps, selector, displacement_m)
    #   demand == 0 -> I = 0 and F = off-state Kwok force; otherwise eq. 21 clamped and
    #   F = polynomial force at the clamped current (the deliverable force).
    # Speed: when all four arguments are float64 1-D arrays of one shape (e.g. (4,)), cmd() and
    # poly.current_and_force() run one numba kernel (a few us per 4-corner call; see
    # bench/bench_damper.py); other inputs (scalars, lists, N-D) take the numpy path, same results.

CAUTION (details in ``presets.POLYNOMIAL_VALIDITY``): the seed's Table 3-14 polynomial has
dF/dI of the wrong sign for |v| > ~0.17 m/s in one of its sets (``poly.authority(v, sel)``
returns dF/dI); eq. 21 + clamping still gives the current whose model force is closest to the
demand. Inverse of the BLS model (eq. 41): ``BLSModel.current_for_force(force, x, v, v_prev,
v_prev2, i_prev, i_prev2)``; its seed parameters assume 500 Hz history samples. Tanh inverse
(eq. 17): ``TanhModel.current_for_force(force, v)`` (no seed parameters: fit them).

Models (``baja_control.damper.models``): ``BinghamModel`` (eq. 9), ``ModifiedBinghamModel``
(eq. 36 with a velocity delay), ``BoucWenModel`` (eq. 10-11, per level and current-
interpolated), ``KwokModel`` (eq. 14-15), ``TanhModel`` (eq. 16-17), ``PolynomialModel``
(eq. 18-21, plain or split), ``BLSModel`` (eq. 37-41); recursive identification in
``models.recursive`` (LMS eq. 28-29, LMS with calculated feedback eq. 42, Projection eq. 30,
RLS eq. 31-33). Presets (Tables 3-2..3-16) in ``presets``; fitting in ``fitting`` (each model
to its optimum: exact least squares / variable projection in ``solvers``; the time base of a
file, a regular grid fitted to its stamps, in ``timebase``);
metrics (eq. 34-35) in ``metrics``; numba kernels of the interpolated Bouc-Wen for jitted
simulators in ``kernels``. The Table 3-1 test program, the synthetic laboratory reference
damper and the model comparison are desk side (:mod:`baja_sim.damper_lab`).
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "CurrentCommand",
    "seed_off_state_model",
    "seed_polynomial_model",
]


def __getattr__(name: str) -> Any:  # lazy: keep ``import baja_control.damper.kernels`` light
    if name in ("seed_polynomial_model", "seed_off_state_model"):
        from baja_control.damper import presets

        return getattr(presets, name)
    if name == "CurrentCommand":
        from baja_control.damper.inverse import CurrentCommand

        return CurrentCommand
    raise AttributeError(name)
