"""Solvers behind the damper fits: exact linear least squares, variable projection and a
screened multi-start local search, with a status record of what the optimiser did.

Most damper models are linear in most of their parameters once a few "shape" parameters q are
fixed: F = Phi(q) theta (Bingham: Phi = [sgn v, v, 1] with no q at all; modified Bingham:
q = b; Kwok: q = (beta, delta); Bouc-Wen: q = the hysteresis shape, theta = (c, k, alpha, F0)).
Variable projection (Golub & Pereyra 1973) solves theta exactly for every q and searches only
q on the projected residual r(q) = F - Phi(q) theta*(q); the minimum over q is the minimum of
the full problem, the search space is smaller and no starting value is needed for theta.

Linear parameters may carry sign bounds (a damping coefficient cannot be negative). The
unconstrained solution (numpy.linalg.lstsq, SVD) is used when it satisfies them; otherwise
the bounded problem is solved by scipy's bounded-variable least squares, which is exact too
(the problem is convex).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares, lsq_linear

from baja_control.errors import DataError


@dataclass(frozen=True)
class OptimiserStatus:
    """What the optimiser did for one fit (``to_mapping`` goes into the CLI JSON).

    ``method``: the algorithm; ``converged``: the best start ended on a tolerance (not on the
    evaluation limit), always True for a closed form; ``iterations``: Jacobian evaluations
    (trust-region iterations) of the best start, 0 for a closed form; ``evaluations``: all
    model evaluations of the fit (screening included); ``n_starts``: local searches run (1 for
    a closed form); ``best_nrms_pct`` / ``worst_nrms_pct``: NRMS [%] (seed eq. 35) at the end
    of the best and the worst local search (equal for a closed form: a spread says the problem
    has several local minima); ``seed``: of the random starts (None if there were none)."""

    method: str
    converged: bool
    iterations: int
    evaluations: int
    message: str
    n_starts: int
    best_nrms_pct: float
    worst_nrms_pct: float
    seed: int | None = None

    def to_mapping(self) -> dict[str, object]:
        return asdict(self)


def nrms_pct_of(residual: np.ndarray, force_n: np.ndarray) -> float:
    """NRMS [%] (seed eq. 35) of a residual vector against the measured force."""
    return float(np.sqrt(np.mean(residual**2)) / np.max(np.abs(force_n)) * 100.0)


def linear_lsq(
    phi: np.ndarray, f: np.ndarray, lo: Sequence[float] | None = None, hi: Sequence[float] | None = None
) -> np.ndarray:
    """argmin_theta ||phi theta - f||_2 subject to lo <= theta <= hi (-inf/inf: free).

    Columns are scaled to unit norm first (v ~ 0.1 m/s beside a column of ones); the
    unconstrained SVD solution is returned when it satisfies the bounds, else the bounded
    problem is solved exactly with scipy ``lsq_linear`` (method 'bvls')."""
    phi = np.asarray(phi, float)
    m = phi.shape[1]
    lo_a = np.full(m, -np.inf) if lo is None else np.asarray(lo, float)
    hi_a = np.full(m, np.inf) if hi is None else np.asarray(hi, float)
    scale = np.linalg.norm(phi, axis=0)
    scale = np.where(scale > 0.0, scale, 1.0)
    ps = phi / scale
    theta: np.ndarray = np.linalg.lstsq(ps, f, rcond=None)[0] / scale
    if np.all(theta >= lo_a) and np.all(theta <= hi_a):
        return theta
    res = lsq_linear(ps, f, bounds=(lo_a * scale, hi_a * scale), method="bvls")
    theta_b: np.ndarray = res.x / scale
    return theta_b


def closed_form_status(residual: np.ndarray, f: np.ndarray, method: str) -> OptimiserStatus:
    nrms = nrms_pct_of(residual, f)
    return OptimiserStatus(
        method=method,
        converged=True,
        iterations=0,
        evaluations=1,
        message="closed form: exact linear least squares",
        n_starts=1,
        best_nrms_pct=nrms,
        worst_nrms_pct=nrms,
    )


@dataclass(frozen=True)
class SearchResult:
    q: np.ndarray  # best nonlinear parameters
    status: OptimiserStatus


def multistart(
    residual: Callable[[np.ndarray], np.ndarray],
    candidates: npt.ArrayLike,
    lo: npt.ArrayLike,
    hi: npt.ArrayLike,
    f: np.ndarray,
    *,
    n_starts: int = 4,
    max_nfev: int = 200,
    x_scale: Sequence[float] | None = None,
    method_name: str = "",
    seed: int | None = None,
) -> SearchResult:
    """Screen every candidate q (rows of ``candidates``) by its residual, then run a bounded
    trust-region least squares ('trf') from the ``n_starts`` best; the lowest cost wins.

    ``residual(q)`` returns the (projected) residual vector; ``f`` is the measured force (for
    the NRMS figures). Candidates outside [lo, hi] are clipped inside."""
    lo_a = np.asarray(lo, np.float64)
    hi_a = np.asarray(hi, np.float64)
    span = hi_a - lo_a
    cands = np.clip(np.atleast_2d(np.asarray(candidates, float)), lo_a + 1e-9 * span, hi_a - 1e-9 * span)
    evals = 0
    costs = []
    for q in cands:
        r = residual(q)
        evals += 1
        costs.append(float(r @ r) if np.all(np.isfinite(r)) else np.inf)
    order = [j for j in np.argsort(costs) if np.isfinite(costs[j])][: max(1, n_starts)]
    if not order:
        raise DataError(
            f"{method_name or 'fit'}: the model gives no finite force at any of {len(cands)} "
            "candidate parameter sets; expected finite data within the damper models' range"
        )
    runs = []
    for j in order:
        res = least_squares(
            residual,
            cands[j],
            bounds=(lo_a, hi_a),
            method="trf",
            max_nfev=max_nfev,
            x_scale=x_scale if x_scale is not None else 1.0,
        )
        evals += res.nfev + res.njev * cands.shape[1]
        runs.append(res)
    best = min(runs, key=lambda r: r.cost)
    nrms = [nrms_pct_of(r.fun, f) for r in runs]
    name = method_name or "variable projection"
    status = OptimiserStatus(
        method=(
            f"{name}: {len(cands)} screened candidates, "
            f"bounded trust-region least squares (trf) from the best {len(runs)}"
        ),
        converged=bool(best.status > 0),
        iterations=int(best.njev or 0),
        evaluations=int(evals),
        message=str(best.message),
        n_starts=len(runs),
        best_nrms_pct=min(nrms),
        worst_nrms_pct=max(nrms),
        seed=seed,
    )
    return SearchResult(q=np.asarray(best.x, float), status=status)
