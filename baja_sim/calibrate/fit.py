"""Fit the parameter table to the targets: global search, local polish, uncertainty.

Objective: chi^2 = sum_i ((model_i - value_i) / sigma_i)^2 over the targets, in the unit
cube of the parameter table (0 = lo, 1 = hi of each row). A candidate the model cannot
build or run (no static position, non-finite results) or that breaks a constraint (not
buildable, not drivable: :mod:`baja_sim.calibrate.experiments`) scores :data:`PENALTY`
x (1 + its excess over the limits), so the unbuildable ones still rank by distance.

1. Global: :func:`scipy.optimize.differential_evolution`, vectorised (a whole generation
   is one batch of kernel runs), started from a Sobol population that includes the base
   set, deferred updating (the vectorised form), fixed seed: repeatable.
2. Local: :func:`scipy.optimize.least_squares` (trust-region reflective, bounds = the
   cube) from the best candidate, with a forward-difference Jacobian evaluated as one batch.
3. Uncertainty, both from evaluations the fit already made or a few more:

   - the Jacobian J of the normalised residuals at the optimum (central differences,
     step ``jac_step`` of the range): the Gauss-Newton posterior sd sqrt(diag (J^T J +
     12 I)^-1) in range units, where 12 I is the precision of the uniform prior over the
     plausible range (sd 1/sqrt(12) of the range), so a parameter the data do not touch
     keeps its prior sd instead of an infinite one; the flat directions = right singular
     vectors of J with singular value below 1 (moving along them across the whole
     plausible range changes chi^2 by less than 1), and per parameter the share of its
     axis that lies in that flat subspace;
   - the ensemble of good fits: every evaluated candidate with chi^2 <= chi^2_min +
     Delta, Delta = the 68 % quantile of chi^2 with as many degrees of freedom as fitted
     parameters (the joint 68 % region of a Gaussian likelihood), its per-parameter range.

   A parameter is *undetermined* when the data narrow its prior sd by less than 20 %
   (posterior / prior sd >= 0.8), *weak* from 0.4 to 0.8, else *determined*.
4. The identified set: the lowest chi^2 found, with as many undetermined parameters set
   back to their base values (the stated assumptions) as can be together for a chi^2 cost
   of at most 1 (cheapest first); the data cannot tell those values apart, so the fit
   does not move them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from baja_control.errors import BajaError, ConfigError
from baja_sim.calibrate.experiments import Experiments, ExperimentSettings
from baja_sim.calibrate.space import ParameterSpace
from baja_sim.calibrate.targets import Target

if TYPE_CHECKING:
    from baja_sim.vehicle_params import VehicleParams

PENALTY = 1.0e6
#: Normalised residual given to each target of a candidate that cannot be run.
PENALTY_RESIDUAL = 1.0e3
#: Precision of the uniform prior over a parameter's range, in unit-cube coordinates.
PRIOR_PRECISION = 12.0
UNDETERMINED_RATIO = 0.8
WEAK_RATIO = 0.4


@dataclass(frozen=True)
class FitOptions:
    popsize: int = 4  # scipy's multiplier: population = popsize x number of parameters
    maxiter: int = 12
    polish_nfev: int = 8
    jac_step: float = 0.05
    seed: int = 0
    ensemble_members: int = 8
    tol: float = 1e-3

    @classmethod
    def quick(cls) -> FitOptions:
        return cls(popsize=2, maxiter=2, polish_nfev=2, ensemble_members=3)


@dataclass(eq=False)  # identity: arrays inside
class Evaluation:
    u: np.ndarray
    chi2: float
    residuals: np.ndarray  # normalised, per target (PENALTY_RESIDUAL where infeasible)
    model: np.ndarray  # model value per target (nan where infeasible)
    feasible: bool
    problems: tuple[str, ...] = ()  # why an infeasible candidate was rejected (one line each)


class Problem:
    """Targets x parameter space x experiments; every evaluation is kept in ``history``."""

    def __init__(
        self,
        space: ParameterSpace,
        targets: Sequence[Target],
        settings: ExperimentSettings,
        progress: Callable[[str], None] | None = None,
    ) -> None:
        self.space = space
        self.targets = tuple(targets)
        ride_keys = [t.metric_key for t in self.targets if t.experiment.startswith("ride")]
        self.experiments = Experiments({t.experiment for t in self.targets}, settings, ride_keys, base=space.base)
        self.value = np.array([t.value for t in self.targets])
        self.sigma = np.array([t.sigma for t in self.targets])
        self.history: list[Evaluation] = []
        self.progress = progress or (lambda s: None)

    def evaluate(self, U: np.ndarray) -> list[Evaluation]:
        U = np.clip(np.atleast_2d(np.asarray(U, float)), 0.0, 1.0)
        params: list[VehicleParams | None] = []
        for u in U:
            try:
                params.append(self.space.params_unit(u))
            except BajaError:  # a derived key pushed a leaf out of its limits
                params.append(None)
        outcomes = self.experiments.evaluate_checked(params)
        out = []
        for u, o in zip(U, outcomes):
            s = o.summaries
            model = np.full(len(self.targets), np.nan)
            if s is not None:
                for k, t in enumerate(self.targets):
                    try:
                        model[k] = t.pick(s[t.experiment])
                    except (KeyError, IndexError, TypeError):
                        raise ConfigError(
                            f"target '{t.name}': metric {t.metric!r} is not in the {t.experiment} summary; "
                            f"expected one of {sorted(s[t.experiment])}"
                        ) from None
            feasible = bool(np.all(np.isfinite(model)))
            r = (model - self.value) / self.sigma if feasible else np.full(len(self.targets), PENALTY_RESIDUAL)
            # a rejected candidate ranks by how far it is from acceptable (the optimiser's
            # direction back into the feasible set); every feasible one ranks before it
            chi2 = float(np.sum(r * r)) if feasible else PENALTY * (1.0 + o.excess)
            problems = tuple(o.problems) if o.problems else (() if feasible else ("a figure is not finite",))
            out.append(Evaluation(u.copy(), chi2, r, model, feasible, problems))
        self.history += out
        return out

    # ---------------------------------------------------------------- optimisers

    def global_search(self, opts: FitOptions, u0: np.ndarray) -> Any:
        from scipy.optimize import differential_evolution

        n = len(self.space)
        gen = [0]

        def fun(X: np.ndarray) -> np.ndarray:  # X: (n, S) -- vectorised DE
            ev = self.evaluate(X.T)
            gen[0] += 1
            best = min(e.chi2 for e in self.history)
            self.progress(f"calibrate: batch {gen[0]}: {X.shape[1]} candidates, best chi^2 so far {best:.3f}")
            return np.array([e.chi2 for e in ev])

        # scipy-stubs type the objective and the bounds narrower than scipy accepts: a vectorised
        # objective (X: (n, S) -> (S,)) and a list of (lo, hi) pairs are documented inputs.
        return differential_evolution(
            fun,  # type: ignore[arg-type]
            [(0.0, 1.0)] * n,  # type: ignore[arg-type]
            popsize=opts.popsize,
            maxiter=opts.maxiter,
            tol=opts.tol,
            seed=opts.seed,
            init="sobol" if opts.popsize * n >= 4 else "latinhypercube",
            x0=np.clip(u0, 0, 1),
            polish=False,
            vectorized=True,
            updating="deferred",
        )

    def jacobian(self, u: np.ndarray, step: float, central: bool = True) -> tuple[np.ndarray, Evaluation]:
        """d(normalised residual)/d(unit coordinate) at ``u`` (one batch); and the centre evaluation."""
        n = len(u)
        pts = [u.copy()]
        steps = np.empty(n)
        for j in range(n):
            h = step if u[j] + step <= 1.0 else -step
            if central:
                lo, hi = max(0.0, u[j] - step), min(1.0, u[j] + step)
                a, b = u.copy(), u.copy()
                a[j], b[j] = lo, hi
                pts += [a, b]
                steps[j] = hi - lo
            else:
                a = u.copy()
                a[j] += h
                pts.append(a)
                steps[j] = h
        ev = self.evaluate(np.array(pts))
        J = np.empty((len(self.targets), n))
        for j in range(n):
            if central:
                a_, b_ = ev[1 + 2 * j], ev[1 + 2 * j + 1]
                if a_.feasible and b_.feasible:
                    J[:, j] = (b_.residuals - a_.residuals) / steps[j]
                elif b_.feasible or a_.feasible:  # a constraint on one side: the other side's difference
                    side, h = (b_, b_.u[j] - u[j]) if b_.feasible else (a_, a_.u[j] - u[j])
                    J[:, j] = (side.residuals - ev[0].residuals) / h if h != 0 else 0.0
                else:  # constrained on both sides within the step: no slope the data can show
                    J[:, j] = 0.0
            else:
                J[:, j] = (ev[1 + j].residuals - ev[0].residuals) / steps[j]
        return J, ev[0]

    def polish(self, u0: np.ndarray, opts: FitOptions) -> Any:
        from scipy.optimize import least_squares

        cache: dict[bytes, np.ndarray] = {}

        def res(u):
            key = np.asarray(u, float).tobytes()
            if key not in cache:
                cache[key] = self.evaluate(u[None, :])[0].residuals
            return cache[key]

        def jac(u):
            J, e0 = self.jacobian(np.asarray(u, float), 0.02, central=False)
            cache[np.asarray(u, float).tobytes()] = e0.residuals
            return J

        return least_squares(
            res,
            np.clip(u0, 1e-9, 1 - 1e-9),
            jac=jac,
            bounds=(0.0, 1.0),
            method="trf",
            max_nfev=opts.polish_nfev,
            x_scale=1.0,
        )


@dataclass
class FitResult:
    space: ParameterSpace
    targets: tuple[Target, ...]
    best: Evaluation
    base: Evaluation
    jacobian: np.ndarray
    ensemble: list[Evaluation]
    members: list[Evaluation]
    delta_chi2: float
    optimiser: dict[str, Any] = field(default_factory=dict)
    n_evaluations: int = 0
    kept_at_base: list[str] = field(default_factory=list)

    def best_values(self) -> np.ndarray:
        return self.space.values(self.best.u)

    def gauss_newton_sd(self) -> np.ndarray:
        """Posterior 1-sigma per parameter in unit-cube coordinates (uniform prior over the range)."""
        A = self.jacobian.T @ self.jacobian + PRIOR_PRECISION * np.eye(self.jacobian.shape[1])
        return np.sqrt(np.diag(np.linalg.inv(A)))

    def _svd(self):
        _, s, Vt = np.linalg.svd(self.jacobian, full_matrices=True)
        sv = np.zeros(Vt.shape[0])
        sv[: len(s)] = s
        return sv, Vt

    def flat_share(self, threshold: float = 1.0) -> np.ndarray:
        """Per parameter: squared length of its axis inside the flat subspace (0..1)."""
        sv, Vt = self._svd()
        flat = Vt[sv < threshold]
        return np.sum(flat * flat, axis=0) if len(flat) else np.zeros(Vt.shape[1])

    def flat_directions(self, threshold: float = 1.0, loading: float = 0.3) -> list[dict[str, Any]]:
        """Right singular vectors of J with singular value below ``threshold`` (a basis of the
        flat subspace: where several are exactly 0 the basis is not unique)."""
        sv, Vt = self._svd()
        out = []
        for k in range(len(sv)):
            if sv[k] < threshold:
                v = Vt[k] * (1.0 if Vt[k][np.argmax(np.abs(Vt[k]))] > 0 else -1.0)
                comp = {
                    self.space.names[j]: round(float(v[j]), 3) for j in np.argsort(-np.abs(v)) if abs(v[j]) >= loading
                }
                out.append({"singular_value": float(sv[k]), "combination": comp})
        return out

    def parameter_table(self) -> list[dict[str, Any]]:
        sd = self.gauss_newton_sd()
        prior_sd = 1.0 / np.sqrt(PRIOR_PRECISION)
        share = self.flat_share()
        ens = np.array([e.u for e in self.ensemble]) if self.ensemble else self.best.u[None, :]
        best = self.best_values()
        base_u = self.base.u
        rows = []
        for j, p in enumerate(self.space.parameters):
            span = p.hi - p.lo
            ratio = sd[j] / prior_sd
            verdict = (
                "undetermined" if ratio >= UNDETERMINED_RATIO else ("weak" if ratio >= WEAK_RATIO else "determined")
            )
            vals = p.lo + ens[:, j] * span
            rows.append(
                {
                    "key": p.key,
                    "unit": p.unit,
                    "lo": p.lo,
                    "hi": p.hi,
                    "source": p.source,
                    "base": float(p.value(base_u[j])),
                    "identified": float(best[j]),
                    "sd": float(sd[j] * span),
                    "sd_over_prior": float(ratio),
                    "flat_share": float(share[j]),
                    "ensemble_min": float(vals.min()),
                    "ensemble_median": float(np.median(vals)),
                    "ensemble_max": float(vals.max()),
                    "ensemble_range_fraction": float((vals.max() - vals.min()) / span),
                    "verdict": verdict,
                }
            )
        return rows

    def target_table(self, ev: Evaluation | None = None) -> list[dict[str, Any]]:
        ev = ev or self.best
        ens = np.array([e.model for e in self.ensemble]) if self.ensemble else ev.model[None, :]
        rows = []
        for k, t in enumerate(self.targets):
            rows.append(
                {
                    "name": t.name,
                    "experiment": t.experiment,
                    "metric": t.metric,
                    "unit": t.unit,
                    "measured": t.value,
                    "sigma": t.sigma,
                    "base_model": float(self.base.model[k]),
                    "model": float(ev.model[k]),
                    "residual": float(ev.model[k] - t.value),
                    "normalised": float(ev.residuals[k]),
                    "ensemble_min": float(np.nanmin(ens[:, k])),
                    "ensemble_max": float(np.nanmax(ens[:, k])),
                    "source": t.source,
                }
            )
        return rows

    def summary(self) -> dict[str, Any]:
        return {
            "chi2": self.best.chi2,
            "chi2_base": self.base.chi2,
            "n_targets": len(self.targets),
            "n_parameters": len(self.space),
            "n_evaluations": self.n_evaluations,
            "ensemble_size": len(self.ensemble),
            "ensemble_delta_chi2": self.delta_chi2,
            "optimiser": self.optimiser,
            "targets": self.target_table(),
            "parameters": self.parameter_table(),
            "flat_directions": self.flat_directions(),
            "undetermined": [r["key"] for r in self.parameter_table() if r["verdict"] == "undetermined"],
            "kept_at_base": list(self.kept_at_base),
        }


def _spread_members(ensemble: list[Evaluation], best: Evaluation, n: int) -> list[Evaluation]:
    """``best`` plus up to n-1 good fits chosen farthest apart in the unit cube (greedy)."""
    chosen = [best]
    pool = [e for e in ensemble if e is not best]
    while pool and len(chosen) < n:
        d = [min(float(np.linalg.norm(e.u - c.u)) for c in chosen) for e in pool]
        k = int(np.argmax(d))
        if d[k] <= 1e-9:
            break
        chosen.append(pool.pop(k))
    return chosen


def _keep_at_base(prob: Problem, best: Evaluation, u_base: np.ndarray, und: list[int]) -> tuple[Evaluation, list[str]]:
    """Set undetermined parameters back to base: single resets ranked by their chi^2 cost,
    then the longest prefix of that ranking whose joint reset costs at most 1 (two batches)."""
    if not und:
        return best, []
    singles = []
    for j in und:
        u = best.u.copy()
        u[j] = u_base[j]
        singles.append(u)
    ev = prob.evaluate(np.array(singles))
    order = [und[k] for k in np.argsort([e.chi2 for e in ev]) if ev[k].feasible]
    prefixes = []
    for n in range(1, len(order) + 1):
        u = best.u.copy()
        u[order[:n]] = u_base[order[:n]]
        prefixes.append(u)
    if not prefixes:
        return best, []
    ev = prob.evaluate(np.array(prefixes))
    ok = [n for n, e in enumerate(ev, 1) if e.feasible and e.chi2 <= best.chi2 + 1.0]
    if not ok:
        return best, []
    n = max(ok)
    return ev[n - 1], [prob.space.names[j] for j in order[:n]]


def calibrate(
    space: ParameterSpace,
    targets: Sequence[Target],
    settings: ExperimentSettings,
    opts: FitOptions,
    progress: Callable[[str], None] | None = None,
) -> FitResult:
    """Run the whole identification (see module doc)."""
    from scipy.stats import chi2 as chi2_dist

    prob = Problem(space, targets, settings, progress)
    u_base = np.clip(np.array([p.unit_coordinate(v) for p, v in zip(space.parameters, space.base_values())]), 0, 1)
    base = prob.evaluate(u_base[None, :])[0]
    if not base.feasible:
        if base.chi2 >= PENALTY * 101.0:  # the model cannot build or run it at all
            raise ConfigError(
                "calibrate: the base vehicle parameters cannot be simulated: "
                + (base.problems[0] if base.problems else "non-finite results")
                + "; check config/vehicle.yaml"
            )
        prob.progress("calibrate: note: the base car breaks a constraint (" + "; ".join(base.problems) + "); searching")
    de = prob.global_search(opts, u_base)
    best = min(prob.history, key=lambda e: e.chi2)
    ls = prob.polish(best.u, opts)
    best = min(prob.history, key=lambda e: e.chi2)
    J, _centre = prob.jacobian(best.u, opts.jac_step, central=True)
    best = min(prob.history, key=lambda e: e.chi2)
    delta = float(chi2_dist.ppf(0.68, df=len(space)))
    ensemble = [e for e in prob.history if e.feasible and e.chi2 <= best.chi2 + delta]
    # What the data cannot see stays the stated assumption (see module doc, 4.).
    probe = FitResult(space, tuple(targets), best, base, J, ensemble, [], delta)
    und = [j for j, r in enumerate(probe.parameter_table()) if r["verdict"] == "undetermined"]
    if not best.feasible:
        raise ConfigError(
            f"calibrate: no candidate of {len(prob.history)} met the constraints; the nearest breaks: "
            + "; ".join(best.problems)
        )
    best_found = best
    best, kept = _keep_at_base(prob, best, u_base, und)
    if kept:
        ensemble.append(best)
    members = _spread_members(ensemble, best, opts.ensemble_members)
    optimiser = {
        "global": {
            "method": "scipy.optimize.differential_evolution (vectorised, deferred updating, Sobol init)",
            "popsize": opts.popsize,
            "maxiter": opts.maxiter,
            "seed": opts.seed,
            "nit": int(de.nit),
            "batches": int(de.nfev),
            "success": bool(de.success),
            "message": str(de.message),
            "chi2": float(de.fun),
        },
        "local": {
            "method": "scipy.optimize.least_squares (trf, bounds = plausible ranges)",
            "nfev": int(ls.nfev),
            "status": int(ls.status),
            "message": str(ls.message),
            "chi2": float(2.0 * ls.cost),
        },
        "lowest_chi2_found": float(best_found.chi2),
        "identified": (
            "lowest chi^2 found with undetermined parameters back at their base values: " + ", ".join(kept) + " "
            f"(chi^2 {best.chi2:.3f} vs {best_found.chi2:.3f})"
            if kept
            else "lowest chi^2 found"
        ),
    }
    return FitResult(space, tuple(targets), best, base, J, ensemble, members, delta, optimiser, len(prob.history), kept)
