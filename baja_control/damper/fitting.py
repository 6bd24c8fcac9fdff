"""Fitting the damper models to time series (seed Ch. 3.2), each to its model's optimum:

- linear in all parameters, exact least squares (:func:`solvers.linear_lsq`): Bingham (given
  sgn v), polynomial (plain and split), BLS;
- linear in all but a few "shape" parameters, variable projection (the linear ones exact for
  every shape, :mod:`solvers`): modified Bingham (b, for each whole-sample delay), Kwok
  (beta, delta), Bouc-Wen (the normalised hysteresis shape), tanh (delta3..delta5); the shape
  is screened on a grid (Bouc-Wen: plus seeded random draws) and bounded trust-region least
  squares runs from the best few candidates.

Every :class:`FitResult` carries an :class:`solvers.OptimiserStatus` (converged, iterations,
message, number of starts, best/worst NRMS of the starts).

Velocity: the seed used a backward difference of the displacement (Ch. 3.1). We default to the
CENTRAL difference (``np.gradient``): same noise gain, second-order accurate and without the
half-sample (1 ms at 500 Hz) lag a backward difference adds, which would otherwise be absorbed
into the hysteresis parameters (and the delay of the modified Bingham model). Offline fitting
does not need causality; ``velocity="backward"`` reproduces the seed's choice.

Time: the regular grid fitted to the stamps (:mod:`timebase`; rounded logger stamps are jitter
within ``PERIOD_TOLERANCE`` of the period and are accepted).

Bad data raise :class:`DataError` naming the problem (and the file line when known): NaN/inf,
non-increasing time, gaps or non-uniform sampling, too few samples, a single current where a
current-dependent model needs several, a current step in a file for a per-level model, data
without excitation (a displacement range below :data:`MIN_STROKE_RANGE_M` or a velocity range
below :data:`MIN_VELOCITY_RANGE_MPS`: every model would "fit" a standing damper with any
parameters), and steps the models cannot follow: a displacement jump implying |v| > 5 m/s, or a
force jump larger than the file's own damper can make (:func:`force_step_bound`).

The force step bound is physics scaled to the file, not a fixed number: between two samples a
damper of the family can change its force by at most what the Bingham model does at a velocity
reversal, its 2 f_c jump, plus c_0 |dv| (f_c and c_0 from a least-squares Bingham fit to the
file, each linear in the current when the file has several), times :data:`FORCE_STEP_MARGIN`,
plus the file's sample-to-sample force noise (:data:`FORCE_NOISE_SIGMAS` robust deviations of
the residual's steps). A file at another rate, or of a larger damper, gets its own bound.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from baja_control.damper import kernels, solvers
from baja_control.damper.metrics import nrms_error_pct, rms_error
from baja_control.damper.models import (
    BinghamModel,
    BLSModel,
    BoucWenModel,
    DamperModel,
    KwokModel,
    ModifiedBinghamModel,
    PolynomialModel,
    TanhModel,
    bls_regressor,
)
from baja_control.damper.models.bingham import delay_series
from baja_control.damper.presets import SEED_BOUC_WEN_COLUMNS, seed_bouc_wen_to_si
from baja_control.damper.timebase import PERIOD_TOLERANCE, regular_grid, where
from baja_control.errors import DataError

MIN_SAMPLES = 50
#: Shortest constant-current piece of a multi-level file the current-dependent models take: they
#: are algebraic in (x, v, a, I) with v and a differentiated over the whole file, so a piece
#: needs no history; 5 samples (10 ms at 500 Hz) leaves out only the samples of a current step.
#: A random-current test switches every 10-120 ms (Dyke 1996): 5 to 60 samples at 500 Hz.
MIN_PIECE_SAMPLES = 5
MAX_VELOCITY_MPS = 5.0  # the RD-8041-1 rig reaches ~1 m/s; beyond 5 m/s a sample-to-sample jump is a step
#: Smallest displacement range [m] a fit accepts as excitation: ten times the 10 um resolution
#: of a damper rig's LVDT (the seed's rig, Ch. 3.1); below it the stroke is sensor noise.
MIN_STROKE_RANGE_M = 1.0e-4
#: Smallest velocity range [m/s] a fit accepts: 1 mm/s, below the velocities at which the MR
#: dampers' yield force develops (the pre-yield region of the Bingham and Bouc-Wen models).
MIN_VELOCITY_RANGE_MPS = 1.0e-3
#: Factor on the Bingham model's largest step (2 f_c + c_0 |dv|): the hysteretic models
#: (Bouc-Wen, modified Bingham) reach the same force swing, never more than this much faster.
FORCE_STEP_MARGIN = 1.5
#: Force noise allowed per step, in robust standard deviations of the Bingham residual's steps.
FORCE_NOISE_SIGMAS = 8.0
CURRENT_STEP_A = 0.1  # a larger sample-to-sample change is a current step
LEVEL_RESOLUTION_A = 0.05  # currents closer than this count as one level

PER_LEVEL_MODELS = ("bingham", "modified_bingham", "bouc_wen", "kwok")
CURRENT_DEPENDENT_MODELS = ("tanh", "polynomial", "polynomial_split", "bls")
MODEL_NAMES = PER_LEVEL_MODELS + CURRENT_DEPENDENT_MODELS

#: File line number of each sample (for messages), or None when unknown.
Lines = np.ndarray | Sequence[int] | None


@dataclass(frozen=True)
class Series:
    """A validated test run: uniform time (the regular grid fitted to the file's stamps; the
    largest |stamp - grid| [s] is ``max_stamp_deviation_s``), SI channels, derived velocity and
    acceleration."""

    time_s: np.ndarray
    displacement_m: np.ndarray
    velocity_mps: np.ndarray
    acceleration_mps2: np.ndarray
    current_a: np.ndarray
    force_n: np.ndarray
    dt_s: float
    name: str = ""
    max_stamp_deviation_s: float = 0.0


def _channel(name: str, value: npt.ArrayLike, n: int | None, label: str, lines: Lines = None) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.ndim != 1:
        raise DataError(f"{label}: {name} has shape {a.shape}; expected 1-D")
    if n is not None and a.size != n:
        raise DataError(f"{label}: {name} has {a.size} samples; expected {n} like time_s")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        at = f" (line {int(lines[i])})" if lines is not None else ""
        raise DataError(
            f"{label}: {name} is {float(a[i])!r} at sample {i}{at} ({int(bad.sum())} bad values); "
            "expected finite numbers"
        )
    return a


def differentiate(t: np.ndarray, y: np.ndarray, method: str = "central") -> np.ndarray:
    if method == "central":
        dy: np.ndarray = np.gradient(y, t)
        return dy
    if method == "backward":
        d = np.empty_like(y)
        d[1:] = np.diff(y) / np.diff(t)
        d[0] = d[1]
        return d
    raise DataError(f"velocity method {method!r}; expected 'central' or 'backward'")


def prepare(
    time_s: npt.ArrayLike,
    displacement_m: npt.ArrayLike,
    current_a: npt.ArrayLike,
    force_n: npt.ArrayLike,
    *,
    velocity: str = "central",
    name: str = "data",
    lines: Lines = None,
    period_tolerance: float = PERIOD_TOLERANCE,
) -> Series:
    """Validate the channels, fit the time base and derive velocity/acceleration (module
    docstring). The returned time is the regular grid fitted to the stamps
    (:func:`timebase.regular_grid`: stamps within ``period_tolerance`` of a period from the grid,
    and periods within twice that of the mean, are accepted as rounding jitter); ``lines``: file
    line number of each sample, for messages."""
    t = _channel("time_s", time_s, None, name, lines)
    if t.size < MIN_SAMPLES:
        raise DataError(f"{name}: {t.size} samples; expected at least {MIN_SAMPLES}")
    if lines is not None and len(lines) != t.size:
        raise DataError(f"{name}: {len(lines)} line numbers for {t.size} samples; expected one per sample")
    x = _channel("displacement_m", displacement_m, t.size, name, lines)
    i = _channel("current_a", current_a, t.size, name, lines)
    f = _channel("force_n", force_n, t.size, name, lines)
    tb = regular_grid(t, name=name, lines=lines, tolerance=period_tolerance)
    t, dt = tb.time_s, tb.period_s
    v = differentiate(t, x, velocity)
    jump = np.abs(np.diff(x)) / dt
    if jump.max() > MAX_VELOCITY_MPS:
        k = int(np.argmax(jump))
        raise DataError(
            f"{where(name, lines, k + 1)}: displacement steps by {x[k + 1] - x[k]:.4g} m between "
            f"t={t[k]:.4g} s and t={t[k + 1]:.4g} s (|v| = {jump[k]:.3g} m/s > {MAX_VELOCITY_MPS} m/s): "
            "a step the damper models cannot follow"
        )
    require_excitation(name, x, v)
    bound = force_step_bound(v, i, f)
    df = np.diff(f)
    over = np.abs(df) - bound
    if over.max() > 0.0:
        k = int(np.argmax(over))
        raise DataError(
            f"{where(name, lines, k + 1)}: force steps by {df[k]:.4g} N between t={t[k]:.4g} s "
            f"and t={t[k + 1]:.4g} s (> {bound[k]:.4g} N, the largest step of this file's damper at "
            f"{1.0 / dt:.4g} Hz: {FORCE_STEP_MARGIN:g} x (2 f_c + c_0 |dv|) of a Bingham fit plus "
            f"{FORCE_NOISE_SIGMAS:g} sigma of noise): a step the damper models cannot follow"
        )
    a = differentiate(t, v, "central")
    return Series(t, x, v, a, i, f, dt, name, tb.max_stamp_deviation_s)


def require_excitation(name: str, x: np.ndarray, v: np.ndarray) -> None:
    """DataError unless the stroke moves: a displacement range of at least
    :data:`MIN_STROKE_RANGE_M` and a velocity range of at least :data:`MIN_VELOCITY_RANGE_MPS`."""
    dx, dv = float(np.ptp(x)), float(np.ptp(v))
    if dx < MIN_STROKE_RANGE_M or dv < MIN_VELOCITY_RANGE_MPS:
        raise DataError(
            f"{name}: no excitation: displacement range {dx:.3g} m, velocity range {dv:.3g} m/s; expected at "
            f"least {MIN_STROKE_RANGE_M:g} m and {MIN_VELOCITY_RANGE_MPS:g} m/s (a damper that does not move "
            "fits any parameters)"
        )


def force_step_bound(v: np.ndarray, current: np.ndarray, f: np.ndarray) -> np.ndarray:
    """The largest force step [N] the file's damper can make between samples k and k+1
    (module docstring): FORCE_STEP_MARGIN x (2 f_c + c_0 |dv|) at the current of the step, from
    a least-squares Bingham fit F = c_0 v + f_c sgn(v) + f_0 (c_0, f_c linear in the current
    when it varies), plus FORCE_NOISE_SIGMAS robust deviations of the residual's steps."""
    sgn = np.sign(v)
    varies = float(np.ptp(current)) > LEVEL_RESOLUTION_A
    cols = [v, sgn, np.ones_like(v)] + ([current * v, current * sgn] if varies else [])
    coef = np.linalg.lstsq(np.column_stack(cols), f, rcond=None)[0]
    c0, fc = coef[0] + 0.0 * current, coef[1] + 0.0 * current
    if varies:
        c0, fc = c0 + coef[3] * current, fc + coef[4] * current
    steps = np.diff(f - np.column_stack(cols) @ coef)
    noise = 1.4826 * float(np.median(np.abs(steps - np.median(steps))))
    peak = np.maximum(np.abs(fc[:-1]), np.abs(fc[1:]))
    slope = np.maximum(np.abs(c0[:-1]), np.abs(c0[1:]))
    return np.asarray(FORCE_STEP_MARGIN * (2.0 * peak + slope * np.abs(np.diff(v))) + FORCE_NOISE_SIGMAS * noise)


def require_constant_current(series: Series, model: str) -> float:
    di = np.abs(np.diff(series.current_a))
    if di.max() > CURRENT_STEP_A:
        k = int(np.argmax(di))
        raise DataError(
            f"{series.name}: current steps from {series.current_a[k]:.3g} A to {series.current_a[k + 1]:.3g} A "
            f"at t={series.time_s[k + 1]:.4g} s; model {model!r} is per current level: give one file per level"
        )
    return max(0.0, float(np.mean(series.current_a)))


def current_levels(series_list: Sequence[Series]) -> np.ndarray:
    cur = np.concatenate([s.current_a for s in series_list])
    return np.unique(np.round(cur / LEVEL_RESOLUTION_A)) * LEVEL_RESOLUTION_A


def require_several_currents(series_list: Sequence[Series], model: str) -> None:
    lv = current_levels(series_list)
    if lv.size < 2:
        raise DataError(
            f"model {model!r} is current dependent and needs data at two or more currents; "
            f"got a single current level ({lv[0]:.3g} A)"
        )


@dataclass(frozen=True)
class FitResult:
    model: DamperModel
    parameters: dict[str, Any]
    rms_n: float
    nrms_pct: float
    predicted_n: np.ndarray
    optimiser: solvers.OptimiserStatus | None = None


def selector_of(model: PolynomialModel, s: Series) -> np.ndarray | None:
    if model.split == "acceleration":
        return s.acceleration_mps2
    if model.split == "displacement":
        return s.displacement_m
    return None


def predict(model: DamperModel, series: Series | Sequence[Series]) -> np.ndarray:
    """Model force along one series or a concatenation (history restarts per series)."""
    if not isinstance(series, Series):
        return np.concatenate([predict(model, s) for s in series])
    s = series
    if isinstance(model, BinghamModel):
        return model.force(s.velocity_mps)
    if isinstance(model, ModifiedBinghamModel):
        return model.simulate(s.time_s, s.velocity_mps)
    if isinstance(model, BoucWenModel):
        return model.simulate(s.time_s, s.displacement_m, s.velocity_mps, s.current_a)[0]
    if isinstance(model, KwokModel):
        return model.force(s.displacement_m, s.velocity_mps)
    if isinstance(model, TanhModel):
        return model.force(s.velocity_mps, s.current_a)
    if isinstance(model, PolynomialModel):
        return model.force(s.velocity_mps, s.current_a, selector_of(model, s))
    if isinstance(model, BLSModel):
        return model.force(s.displacement_m, s.velocity_mps, s.current_a)
    raise DataError(f"predict: unknown model type {type(model).__name__}")


def evaluate(model: DamperModel, series: Series | Sequence[Series]) -> tuple[float, float, np.ndarray]:
    """(RMS [N], NRMS [%], predicted force) of ``model`` on one series or a list."""
    pred = predict(model, series)
    meas = series.force_n if isinstance(series, Series) else np.concatenate([s.force_n for s in series])
    return rms_error(pred, meas), nrms_error_pct(pred, meas), pred


def rms_error_vs(model: DamperModel, series: Series | Sequence[Series], reference_n: npt.ArrayLike) -> float:
    """RMS [N] of the model force against another reference (e.g. the noise-free truth)."""
    return rms_error(predict(model, series), np.asarray(reference_n, float))


def _result(
    model: DamperModel, series: Series | Sequence[Series], status: solvers.OptimiserStatus | None = None
) -> FitResult:
    rms, nrms, pred = evaluate(model, series)
    return FitResult(model, model.to_mapping(), rms, nrms, pred, status)


def _concat(series_list: Sequence[Series], attr: str) -> np.ndarray:
    return np.concatenate([getattr(s, attr) for s in series_list])


def _as_list(series: Series | Sequence[Series]) -> list[Series]:
    return [series] if isinstance(series, Series) else list(series)


# ------------------------------------------------------------------------- per-level models
#: lower bound of a free linear parameter. The sign bounds used below (Fc, c, alpha >= 0) are
#: those the model types require (Params lo=0), and the bounded optimum is exact too
#: (solvers.linear_lsq). No upper bounds: a larger damper must fit as well.
_NO_BOUND = -np.inf


def fit_bingham(series: Series) -> FitResult:
    """Eq. 9 is linear in (Fc, c, F0) given sgn(v): exact least squares on the regressor
    [sgn v, v, 1] (with Fc, c >= 0, which the unconstrained optimum meets on damper data)."""
    require_constant_current(series, "bingham")
    v, f = series.velocity_mps, series.force_n
    phi = bingham_regressor(v)
    th = solvers.linear_lsq(phi, f, lo=(0.0, 0.0, _NO_BOUND))
    status = solvers.closed_form_status(phi @ th - f, f, "linear least squares on [sgn v, v, 1]")
    return _result(BinghamModel(fc_n=float(th[0]), c_ns_per_m=float(th[1]), f0_n=float(th[2])), series, status)


def bingham_regressor(v: np.ndarray) -> np.ndarray:
    """Columns of eq. 9 for (Fc, c, F0)."""
    return np.column_stack([np.sign(v), v, np.ones_like(v)])


#: search range of the modified Bingham form factor b [s/m]: 0.1 s/m is a linear damper over
#: any test velocity (b v << 1), 1e4 s/m a step at 0.1 mm/s
MOD_BINGHAM_B_RANGE = (0.1, 1e4)


def modified_bingham_regressor(v_delayed: np.ndarray, b_s_per_m: float) -> np.ndarray:
    """Columns of eq. 36 for (Fc, c, F0) at form factor b."""
    return np.column_stack([(2.0 / np.pi) * np.arctan(b_s_per_m * v_delayed), v_delayed, np.ones_like(v_delayed)])


def fit_modified_bingham(series: Series, max_delay_s: float = 0.02) -> FitResult:
    """Eq. 36 for each whole-sample delay 0..max_delay_s; the best RMS wins (Ch. 3.2.1).
    Per delay, variable projection: (Fc, c, F0) exact for every b (Fc, c >= 0), log10 b screened
    on 25 points of MOD_BINGHAM_B_RANGE and refined by bounded least squares from the best 2."""
    if not max_delay_s >= 0.0:
        raise DataError(f"fit_modified_bingham: max_delay_s {max_delay_s!r}; expected a delay >= 0 s")
    require_constant_current(series, "modified_bingham")
    f = series.force_n
    lo, hi = np.log10(MOD_BINGHAM_B_RANGE[0]), np.log10(MOD_BINGHAM_B_RANGE[1])
    grid = np.linspace(lo, hi, 25)[:, None]
    best: tuple[float, int, solvers.SearchResult] | None = None
    evaluations = 0
    n_delays = int(round(max_delay_s / series.dt_s)) + 1
    for k in range(n_delays):
        vd = delay_series(series.velocity_mps, float(k))

        def resid(q: np.ndarray, vd: np.ndarray = vd) -> np.ndarray:
            phi = modified_bingham_regressor(vd, 10.0 ** q[0])
            r: np.ndarray = phi @ solvers.linear_lsq(phi, f, lo=(0.0, 0.0, _NO_BOUND)) - f
            return r

        sr = solvers.multistart(resid, grid, [lo], [hi], f, n_starts=2, method_name="variable projection on log10 b")
        evaluations += sr.status.evaluations
        cost = float(np.sum(resid(sr.q) ** 2))
        if best is None or cost < best[0]:
            best = (cost, k, sr)
    assert best is not None  # invariant: max_delay_s >= 0 was checked, so the loop ran at least once
    _, k, sr = best
    b = 10.0 ** float(sr.q[0])
    vd = delay_series(series.velocity_mps, float(k))
    phi = modified_bingham_regressor(vd, b)
    th = solvers.linear_lsq(phi, f, lo=(0.0, 0.0, _NO_BOUND))
    model = ModifiedBinghamModel(
        fc_n=float(th[0]), b_s_per_m=b, c_ns_per_m=float(th[1]), f0_n=float(th[2]), delay_s=float(k * series.dt_s)
    )
    status = replace(
        sr.status, evaluations=evaluations, method=f"{n_delays} whole-sample delays, each: {sr.status.method}"
    )
    return _result(model, series, status)


def kwok_regressor(x: np.ndarray, v: np.ndarray, beta_s_per_m: float, delta: float) -> np.ndarray:
    """Columns of eq. 14 for (c, k, alpha, F0) at (beta, delta)."""
    return np.column_stack([v, x, np.tanh(beta_s_per_m * v + delta * np.sign(x)), np.ones_like(v)])


#: Kwok search box: log10 beta [s/m] (beta as MOD_BINGHAM_B_RANGE), delta [-] (tanh(5) = 0.9999)
KWOK_LOG10_BETA = (-1.0, 4.0)
KWOK_DELTA = (-5.0, 5.0)


def fit_kwok(series: Series, n_starts: int = 3) -> FitResult:
    """Eq. 14-15 by variable projection: (c, k, alpha, F0) exact for each (beta, delta)
    (c, alpha >= 0); (log10 beta, delta) screened on a 16 x 11 grid and refined by bounded least
    squares from the ``n_starts`` best."""
    require_constant_current(series, "kwok")
    x, v, f = series.displacement_m, series.velocity_mps, series.force_n
    lin_lo = (0.0, _NO_BOUND, 0.0, _NO_BOUND)

    def resid(q: np.ndarray) -> np.ndarray:
        phi = kwok_regressor(x, v, 10.0 ** q[0], q[1])
        r: np.ndarray = phi @ solvers.linear_lsq(phi, f, lo=lin_lo) - f
        return r

    lb, db = np.linspace(*KWOK_LOG10_BETA, 16), np.linspace(-1.0, 1.0, 11)
    grid = np.array([(a, b) for a in lb for b in db])
    lo, hi = np.array([KWOK_LOG10_BETA[0], KWOK_DELTA[0]]), np.array([KWOK_LOG10_BETA[1], KWOK_DELTA[1]])
    sr = solvers.multistart(
        resid,
        grid,
        lo,
        hi,
        f,
        n_starts=n_starts,
        x_scale=[0.3, 0.3],
        method_name="variable projection on (log10 beta, delta)",
    )
    beta, delta = 10.0 ** float(sr.q[0]), float(sr.q[1])
    th = solvers.linear_lsq(kwok_regressor(x, v, beta, delta), f, lo=lin_lo)
    model = KwokModel(
        c_ns_per_m=float(th[0]),
        k_n_per_m=float(th[1]),
        alpha_n=float(th[2]),
        beta_s_per_m=beta,
        delta=delta,
        f0_n=float(th[3]),
    )
    return _result(model, series, sr.status)


def bouc_wen_from_seed_units(p: npt.ArrayLike, current_a: float) -> BoucWenModel:
    t = seed_bouc_wen_to_si(np.asarray(p, float)[None, :])[0]
    names = ("c_ns_per_m", "k_n_per_m", "alpha_n", "a_per_m", "beta_per_m", "gamma_per_m", "n", "f0_n")
    return BoucWenModel(levels_a=(float(current_a),), **{nm: (float(t[j]),) for j, nm in enumerate(names)})


def bouc_wen_invariants(model: BoucWenModel, level: int = 0) -> dict[str, float]:
    """Identifiable combinations of one Bouc-Wen level. Scaling z -> s z with alpha -> alpha/s,
    A -> s A, beta, gamma -> s^(1-n) beta, gamma leaves F unchanged, so only c, k, n, F0,
    beta/gamma and alpha (A/(beta+gamma))^(1/n) (the post-yield hysteretic force) are unique."""
    c, k, al, a, b, g, n, f0 = model.table()[1][level]
    return {
        "c_ns_per_m": c,
        "k_n_per_m": k,
        "n": n,
        "f0_n": f0,
        "beta_over_gamma": b / g if g else np.inf,
        "alpha_zmax_n": al * (a / (b + g)) ** (1.0 / n),
    }


#: Bouc-Wen shape search box, z normalised to |z| <= 1 (A = 1/x_y, beta + gamma = A, see
#: fit_bouc_wen): log10 of the yield displacement x_y [m] from 0.02 mm (a 30th of the 0.6 mm a
#: sample travels at 0.3 m/s and 500 Hz: sharper loops are steps to the data) to 50 mm (beyond
#: the stroke: no yield), the exponent n up to 20, and r = beta/(beta + gamma) searched as
#: u = log10(1 - r) in [-2, 2], i.e. r in [-99, 0.99]: gamma = (1 - r) A stays > 0 (gamma = 0
#: is the marginal case of BoucWenModel.z_bound) and beta < 0 is allowed besides the seed's
#: beta > 0, down to beta = -0.99 gamma, where the unloading branch starts 2 (1 - r) = 200x
#: steeper than the loading one (a real damper test fits r = -8, beta = -0.89 gamma, best:
#: docs/real_damper_check.md); the log scale gives the steep shapes the same search
#: resolution as the seed's. |z| stays <= 1 for every r < 1 (loading: dz/dx = A (1 - |z|^n);
#: unloading: dz/dx = A + (gamma - beta) |z|^n >= A (1 - |z|^n) >= 0 as gamma >= 0)
BOUC_WEN_LOG10_XY_M = (np.log10(2e-5), np.log10(0.05))
BOUC_WEN_N = (1.0, 20.0)
BOUC_WEN_LOG10_1_MINUS_R = (-2.0, 2.0)
#: linear parameters (c, k, alpha, F0): c, alpha >= 0 (the seed's bounds), k and F0 free
_BW_LIN_LO = (0.0, -np.inf, 0.0, -np.inf)
_LEVEL0 = np.array([0.0])


def bouc_wen_shape_z(series: Series, q: npt.ArrayLike) -> np.ndarray:
    """z along the series (z0 = 0) for the normalised shape q = (log10 x_y [m], n,
    log10(1 - r)): A = 1/x_y [1/m], beta = r A, gamma = (1 - r) A, so |z| settles at 1 after
    yield."""
    q = np.asarray(q, np.float64)
    a = 10.0 ** -float(q[0])
    one_minus_r = 10.0 ** float(q[2])
    row = np.array([[0.0, 0.0, 1.0, a, (1.0 - one_minus_r) * a, one_minus_r * a, float(q[1]), 0.0]])
    return kernels.bw_simulate(
        series.displacement_m, series.velocity_mps, np.zeros_like(series.velocity_mps), series.dt_s, _LEVEL0, row, 0.0
    )[0]


def bouc_wen_regressor(series: Series, q: npt.ArrayLike) -> np.ndarray:
    """Columns of eq. 10 for (c, k, alpha, F0) at shape q (:func:`bouc_wen_shape_z`)."""
    v, x = series.velocity_mps, series.displacement_m
    return np.column_stack([v, x, bouc_wen_shape_z(series, q), np.ones_like(v)])


def _bouc_wen_shape_of(p_seed: npt.ArrayLike) -> np.ndarray:
    """Seed-unit 8-vector (SEED_BOUC_WEN_COLUMNS) -> normalised shape (log10 x_y, n, log10(1 - r))."""
    _c, _k, _al, g, b, n, a, _f0 = np.asarray(p_seed, float)
    zmax = (a / (b + g)) ** (1.0 / n)
    return np.array([np.log10(zmax / (a * 1e3)), n, np.log10(g / (b + g))])


def bouc_wen_candidates(n_random: int, seed: int) -> np.ndarray:
    """Screening candidates (log10 x_y, n, log10(1 - r)): a 5 x 4 x 4 grid (x_y 0.05..5 mm,
    n 1..8, r -4, -0.5, 0.5, 0.9) and ``n_random`` uniform draws in the search box with n <= 10
    and r >= -9 (numpy Generator ``seed``); the local searches may leave those limits."""
    grid = [
        (lx, n, np.log10(1.0 - r))
        for lx in np.linspace(np.log10(5e-5), np.log10(5e-3), 5)
        for n in (1.0, 2.0, 4.0, 8.0)
        for r in (-4.0, -0.5, 0.5, 0.9)
    ]
    rng = np.random.default_rng(seed)
    lo = np.array([BOUC_WEN_LOG10_XY_M[0], BOUC_WEN_N[0], BOUC_WEN_LOG10_1_MINUS_R[0]])
    # random n <= 10 and r >= -9: steeper shapes are rare and costly (substeps grow with 1 - 2 r)
    hi = np.array([BOUC_WEN_LOG10_XY_M[1], 10.0, 1.0])
    rand = lo + (hi - lo) * rng.random((int(n_random), 3))
    return np.vstack([np.array(grid), rand]) if n_random else np.array(grid)


def fit_bouc_wen(
    series: Series,
    x0: npt.ArrayLike | None = None,
    progress: bool = False,
    max_nfev: int = 200,
    a_per_mm: float = 10.0,
    n_starts: int = 4,
    n_random: int = 20,
    seed: int = 0,
) -> FitResult:
    """Eq. 10-11 on one current level by variable projection: F is linear in (c, k, alpha, F0)
    given z, and z depends only on the shape (A, beta, gamma, n). Because of the z-scaling
    redundancy (:func:`bouc_wen_invariants`) the search normalises |z| <= 1 and varies
    q = (log10 x_y, n, log10(1 - r)) (:func:`bouc_wen_shape_z`); (c, k, alpha, F0) are exact for each q
    (c, alpha >= 0). Candidates (:func:`bouc_wen_candidates`, plus ``x0`` if given: a full
    8-vector in SEED_BOUC_WEN_COLUMNS order) are screened and bounded least squares ('trf')
    runs from the ``n_starts`` best. The result is reported with A fixed at ``a_per_mm``
    [1/mm] (any A gives the same forces)."""
    level = require_constant_current(series, "bouc_wen")
    f = series.force_n
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc=f"bouc_wen fit {series.name}", unit="sim", file=sys.stderr, leave=False)

    def resid(q: np.ndarray) -> np.ndarray:
        if bar is not None:
            bar.update(1)
        phi = bouc_wen_regressor(series, q)
        r: np.ndarray = phi @ solvers.linear_lsq(phi, f, lo=_BW_LIN_LO) - f
        return r

    cands = bouc_wen_candidates(n_random, seed)
    if x0 is not None:
        cands = np.vstack([_bouc_wen_shape_of(x0), cands])
    lo = np.array([BOUC_WEN_LOG10_XY_M[0], BOUC_WEN_N[0], BOUC_WEN_LOG10_1_MINUS_R[0]])
    hi = np.array([BOUC_WEN_LOG10_XY_M[1], BOUC_WEN_N[1], BOUC_WEN_LOG10_1_MINUS_R[1]])
    sr = solvers.multistart(
        resid,
        cands,
        lo,
        hi,
        f,
        n_starts=n_starts,
        max_nfev=max_nfev,
        x_scale=[0.2, 0.5, 0.1],
        method_name="variable projection on the normalised shape (log10 x_y, n, log10(1 - r))",
        seed=seed if n_random else None,
    )
    if bar is not None:
        bar.close()
    c, k, alpha, f0 = solvers.linear_lsq(bouc_wen_regressor(series, sr.q), f, lo=_BW_LIN_LO)
    xy, n, r = 10.0 ** float(sr.q[0]), float(sr.q[1]), 1.0 - 10.0 ** float(sr.q[2])
    a_si = a_per_mm * 1e3
    s = a_si * xy  # z_reported = s z_normalised
    bg = a_si / s**n
    p = np.array([c / 1e3, k / 1e3, alpha / s, (1.0 - r) * bg / 1e3, r * bg / 1e3, n, a_per_mm, f0])
    model = bouc_wen_from_seed_units(p, level)
    out = _result(model, series, sr.status)
    params = dict(out.parameters)
    params["seed_units"] = dict(zip(SEED_BOUC_WEN_COLUMNS, map(float, p)))
    return replace(out, parameters=params)


# ------------------------------------------------------------------- current-dependent models
#: tanh shape search box: log10 delta3 [s/m] (as MOD_BINGHAM_B_RANGE), delta4 [s/m], delta5 [-]
TANH_LOG10_D3 = (-1.0, 4.0)
TANH_D4 = (-100.0, 100.0)
TANH_D5 = (-5.0, 5.0)


def tanh_regressor(v: np.ndarray, i: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Columns of eq. 16 for (delta1, delta2) at shape q = (log10 delta3, delta4, delta5)."""
    s = np.tanh(10.0 ** q[0] * v) + q[1] * v + q[2]
    return np.column_stack([i * s, s])


def _tanh_candidates(v: np.ndarray, i: np.ndarray, f: np.ndarray) -> np.ndarray:
    """For each delta3 of a 16-point log grid: (delta4, delta5) from the best rank-1 factor of
    the unconstrained linear fit F ~ (a1 I + b1) tanh + (a2 I + b2) v + (a3 I + b3), whose
    coefficient matrix is [delta1; delta2] [1, delta4, delta5] for an exact tanh model."""
    out = []
    for l3 in np.linspace(*TANH_LOG10_D3, 16):
        t = np.tanh(10.0**l3 * v)
        cols = np.column_stack([i * t, i * v, i, t, v, np.ones_like(v)])
        m = np.linalg.lstsq(cols, f, rcond=None)[0].reshape(2, 3)
        w = np.linalg.svd(m)[2][0]
        d4, d5 = (w[1] / w[0], w[2] / w[0]) if abs(w[0]) > 1e-12 else (0.0, 0.0)
        out += [(l3, d4, d5), (l3, 0.0, 0.0)]
    return np.array(out)


def fit_tanh(series: Series | Sequence[Series], n_starts: int = 4) -> FitResult:
    """Eq. 16 on concatenated runs by variable projection: linear in (delta1, delta2) given the
    shape (delta3, delta4, delta5); candidates from :func:`_tanh_candidates`, bounded least
    squares from the ``n_starts`` best."""
    sl = _as_list(series)
    require_several_currents(sl, "tanh")
    v, i, f = _concat(sl, "velocity_mps"), _concat(sl, "current_a"), _concat(sl, "force_n")

    def resid(q: np.ndarray) -> np.ndarray:
        phi = tanh_regressor(v, i, q)
        r: np.ndarray = phi @ solvers.linear_lsq(phi, f) - f
        return r

    lo = np.array([TANH_LOG10_D3[0], TANH_D4[0], TANH_D5[0]])
    hi = np.array([TANH_LOG10_D3[1], TANH_D4[1], TANH_D5[1]])
    sr = solvers.multistart(
        resid,
        _tanh_candidates(v, i, f),
        lo,
        hi,
        f,
        n_starts=n_starts,
        x_scale=[0.2, 1.0, 0.1],
        method_name="variable projection on (log10 delta3, delta4, delta5)",
    )
    d1, d2 = solvers.linear_lsq(tanh_regressor(v, i, sr.q), f)
    model = TanhModel(
        delta1_n_per_a=float(d1),
        delta2_n=float(d2),
        delta3_s_per_m=10.0 ** float(sr.q[0]),
        delta4_s_per_m=float(sr.q[1]),
        delta5=float(sr.q[2]),
    )
    return _result(model, sl, sr.status)


def _poly_design(v: np.ndarray, i: np.ndarray, order: int) -> np.ndarray:
    pw = v[:, None] ** np.arange(order + 1)
    return np.hstack([pw, pw * i[:, None]])


def fit_polynomial(series: Series | Sequence[Series], order: int = 7, split: str = "none") -> FitResult:
    """Eq. 20 by linear least squares on concatenated runs; ``split`` 'acceleration' or
    'displacement' fits one set per sign (selector >= 0: positive set)."""
    sl = _as_list(series)
    require_several_currents(sl, "polynomial_split" if split != "none" else "polynomial")
    if order < 1:
        raise DataError(f"polynomial order {order}; expected >= 1")
    v, i, f = _concat(sl, "velocity_mps"), _concat(sl, "current_a"), _concat(sl, "force_n")
    if split == "none":
        design = _poly_design(v, i, order)
        coef = solvers.linear_lsq(design, f)
        model = PolynomialModel(b_pos=tuple(coef[: order + 1]), c_pos=tuple(coef[order + 1 :]))
        return _result(
            model, sl, solvers.closed_form_status(design @ coef - f, f, "linear least squares on [v^j, I v^j]")
        )
    sel = _concat(sl, "acceleration_mps2" if split == "acceleration" else "displacement_m")
    sets = []
    resid = np.empty_like(f)
    for mask in (sel >= 0, sel < 0):
        if mask.sum() < 2 * (order + 1):
            raise DataError(
                f"polynomial_split: only {int(mask.sum())} samples with one {split} sign; "
                f"expected at least {2 * (order + 1)}"
            )
        design = _poly_design(v[mask], i[mask], order)
        sets.append(solvers.linear_lsq(design, f[mask]))
        resid[mask] = design @ sets[-1] - f[mask]
    (p, n) = sets
    model = PolynomialModel(
        b_pos=tuple(p[: order + 1]),
        c_pos=tuple(p[order + 1 :]),
        b_neg=tuple(n[: order + 1]),
        c_neg=tuple(n[order + 1 :]),
        split=split,
    )
    status = solvers.closed_form_status(resid, f, f"linear least squares on [v^j, I v^j] per {split} sign")
    return _result(model, sl, status)


def fit_missing_coefficient(
    model: PolynomialModel, series: Series | Sequence[Series], set_name: str, kind: str, index: int
) -> float:
    """Least-squares value of ONE coefficient of a split polynomial with all others fixed, e.g.
    the c_3 of Table 3-13's negative-displacement set that the seed does not print. Returns the
    value FITTED BY US to ``series`` (label it so); ``set_name`` 'pos'|'neg', ``kind`` 'b'|'c'."""
    sl = _as_list(series)
    if model.split == "none" or set_name not in ("pos", "neg") or kind not in ("b", "c"):
        raise DataError(
            f"fit_missing_coefficient: split={model.split!r}, set {set_name!r}, kind {kind!r}; "
            "expected a split model, set 'pos'|'neg', kind 'b'|'c'"
        )
    v, i, f = _concat(sl, "velocity_mps"), _concat(sl, "current_a"), _concat(sl, "force_n")
    sel = _concat(sl, "acceleration_mps2" if model.split == "acceleration" else "displacement_m")
    mask = sel >= 0 if set_name == "pos" else sel < 0
    field_name = f"{kind}_{set_name}"
    coeffs = list(getattr(model, field_name))
    coeffs[index] = 0.0
    base = model.replace(**{field_name: tuple(coeffs)})
    resid = f[mask] - base.force(v[mask], i[mask], sel[mask])
    reg = v[mask] ** index * (i[mask] if kind == "c" else 1.0)
    if mask.sum() < MIN_SAMPLES or not np.any(reg):
        raise DataError(
            f"fit_missing_coefficient: {int(mask.sum())} samples in the {set_name} set; expected >= {MIN_SAMPLES}"
        )
    return float(reg @ resid / (reg @ reg))


def bls_rows(series_list: Sequence[Series]) -> tuple[np.ndarray, np.ndarray]:
    """Stacked eq. 37 regressor rows and forces, the first two rows of each run dropped
    (no history yet, seed Ch. 2.6.3.2.2)."""
    phis, fs = [], []
    for s in series_list:
        phis.append(bls_regressor(s.displacement_m, s.velocity_mps, s.current_a)[2:])
        fs.append(s.force_n[2:])
    return np.vstack(phis), np.concatenate(fs)


def fit_bls(series: Series | Sequence[Series]) -> FitResult:
    sl = _as_list(series)
    require_several_currents(sl, "bls")
    phi, f = bls_rows(sl)
    theta = solvers.linear_lsq(phi, f)
    status = solvers.closed_form_status(phi @ theta - f, f, "linear least squares on the eq. 37 regressor")
    return _result(BLSModel(theta=tuple(float(t) for t in theta)), sl, status)


def fit_model(name: str, series: Series | Sequence[Series], progress: bool = False, **kw: Any) -> FitResult:
    """Fit model ``name`` (MODEL_NAMES) to one series or, for current-dependent models, a list."""
    sl = _as_list(series)
    if name in PER_LEVEL_MODELS:
        if len(sl) != 1:
            raise DataError(f"model {name!r} is per current level; expected one series, got {len(sl)}")
        s = sl[0]
        if name == "bingham":
            return fit_bingham(s)
        if name == "modified_bingham":
            return fit_modified_bingham(s, **kw)
        if name == "kwok":
            return fit_kwok(s)
        return fit_bouc_wen(s, progress=progress, **kw)
    if name == "tanh":
        return fit_tanh(sl)
    if name == "polynomial":
        return fit_polynomial(sl, **{"order": 7, **kw})
    if name == "polynomial_split":
        return fit_polynomial(sl, **{"order": 7, "split": "acceleration", **kw})
    if name == "bls":
        return fit_bls(sl)
    raise DataError(f"model {name!r}; expected one of {', '.join(MODEL_NAMES)}")


def split_by_current(s: Series, min_samples: int = MIN_SAMPLES) -> list[Series]:
    """Cut one series with current steps into constant-current pieces (>= ``min_samples`` each;
    :data:`MIN_PIECE_SAMPLES` for the algebraic current-dependent models, whose velocity and
    acceleration come from the whole series)."""
    cuts = np.flatnonzero(np.abs(np.diff(s.current_a)) > CURRENT_STEP_A) + 1
    out = []
    for a, b in zip(np.r_[0, cuts], np.r_[cuts, s.time_s.size]):
        if b - a >= min_samples:
            out.append(
                Series(
                    s.time_s[a:b],
                    s.displacement_m[a:b],
                    s.velocity_mps[a:b],
                    s.acceleration_mps2[a:b],
                    s.current_a[a:b],
                    s.force_n[a:b],
                    s.dt_s,
                    f"{s.name}[{a}:{b}]",
                    s.max_stamp_deviation_s,
                )
            )
    return out
