"""Moments of inertia from spring-pivot oscillations (seed Ch. 4.2.2, eq. 44-53).

The body pivots about an axis O and a spring of stiffness k acting at lever
arm L_force holds it; a push sets it oscillating. Per run:

1. the trace (spring deflection, pivot angle or angular rate) gives the damped
   period tau_d and the logarithmic decrement delta = ln(A1/A2) (eq. 50), here
   per cycle from a damped-sinusoid fit to all cycles, which is the eq. 50
   value averaged over the trace rather than from two peaks only;
2. damping ratio zeta = delta / sqrt(delta^2 + (2 pi)^2). The seed prints
   eq. 51 as delta^2 / sqrt(...): that is an extraction/typing error (for
   small delta the ratio must tend to delta / (2 pi), and delta^2 would not);
   Appendix A's zeta (~6e-4) cannot tell them apart because it gives no delta;
3. undamped period tau = sqrt(1 - zeta^2) tau_d (eq. 52);
4. I_O = tau^2 k L_force^2 / (2 pi)^2 (eq. 49);
5. I_axis = I_O - I_components - M d_axis^2 (eq. 53, parallel axis less fixture).

Several runs are averaged and their spread reported, as in Appendix A. When
a run file has a spring-force column, k is fitted for that run (Appendix A
lists a k per run); otherwise the metadata value is used.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from scipy.optimize import least_squares

from baja_control.errors import DataError
from baja_sim.identify.io import BenchTable, check_time

TWO_PI = 2.0 * math.pi
AXES = ("roll", "pitch", "yaw")
#: Trace columns accepted, in order of preference.
SIGNAL_COLUMNS = ("deflection_m", "angle_rad", "angular_rate_radps")
MIN_CYCLES = 3
MIN_FIT_R2 = 0.8


def damping_ratio_from_log_decrement(delta: float) -> float:
    """zeta from the logarithmic decrement per cycle (standard form of seed eq. 51)."""
    return delta / math.sqrt(delta * delta + TWO_PI * TWO_PI)


def damping_ratio_as_printed(delta: float) -> float:
    """Seed eq. 51 exactly as printed (delta squared); kept only to document the difference."""
    return delta * delta / math.sqrt(delta * delta + TWO_PI * TWO_PI)


@dataclass(frozen=True)
class PivotGeometry:
    """Pivot-rig geometry for one axis.

    lever_arm_m: L_force, pivot to spring line of action [m];
    axis_distance_m: d_axis, pivot axis to the parallel axis through the CoM [m];
    fixture_inertia_kgm2: I_components, added parts about the pivot axis [kg m^2];
    mass_kg: M_Baja, the oscillating sprung mass with driver and equipment [kg].
    """

    lever_arm_m: float
    axis_distance_m: float
    fixture_inertia_kgm2: float
    mass_kg: float

    def check(self, origin: str) -> None:
        for name in ("lever_arm_m", "mass_kg"):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0.0:
                raise DataError(f"{origin}: {name} = {value!r}; expected a finite value > 0")
        for name in ("axis_distance_m", "fixture_inertia_kgm2"):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0.0:
                raise DataError(f"{origin}: {name} = {value!r}; expected a finite value >= 0")


@dataclass(frozen=True)
class Oscillation:
    """Damped free oscillation parameters of one trace."""

    damped_period_s: float
    log_decrement: float
    amplitude: float  # first-cycle amplitude in the trace's unit
    offset: float
    fit_r2: float
    cycles: float  # number of periods in the fitted window


@dataclass(frozen=True)
class RunResult:
    """One pivot run; SI units."""

    source: str
    spring_stiffness_n_per_m: float
    damped_period_s: float
    damped_omega_radps: float
    log_decrement: float
    damping_ratio: float
    undamped_period_s: float
    undamped_omega_radps: float
    inertia_pivot_kgm2: float
    inertia_axis_kgm2: float
    fit_r2: float
    cycles: float


@dataclass(frozen=True)
class InertiaResult:
    """Runs of one axis averaged (seed Appendix A)."""

    axis: str
    geometry: PivotGeometry
    runs: tuple[RunResult, ...]

    def _values(self, name: str) -> np.ndarray:
        return np.array([getattr(r, name) for r in self.runs])

    @property
    def inertia_kgm2(self) -> float:
        return float(np.mean(self._values("inertia_axis_kgm2")))

    @property
    def inertia_std_kgm2(self) -> float:
        v = self._values("inertia_axis_kgm2")
        return float(np.std(v, ddof=1)) if v.size > 1 else 0.0

    @property
    def inertia_pivot_kgm2(self) -> float:
        return float(np.mean(self._values("inertia_pivot_kgm2")))

    def summary(self) -> dict[str, object]:
        ia = self._values("inertia_axis_kgm2")
        return {
            "axis": self.axis,
            "runs": len(self.runs),
            "inertia_kgm2": self.inertia_kgm2,
            "inertia_std_kgm2": self.inertia_std_kgm2,
            "inertia_sem_kgm2": self.inertia_std_kgm2 / math.sqrt(len(self.runs)),
            "inertia_min_kgm2": float(ia.min()),
            "inertia_max_kgm2": float(ia.max()),
            "inertia_pivot_kgm2": self.inertia_pivot_kgm2,
            "spring_stiffness_n_per_m": float(np.mean(self._values("spring_stiffness_n_per_m"))),
            "damped_period_s": float(np.mean(self._values("damped_period_s"))),
            "damping_ratio": float(np.mean(self._values("damping_ratio"))),
            "geometry": {
                "lever_arm_m": self.geometry.lever_arm_m,
                "axis_distance_m": self.geometry.axis_distance_m,
                "fixture_inertia_kgm2": self.geometry.fixture_inertia_kgm2,
                "mass_kg": self.geometry.mass_kg,
            },
            "per_run": [
                {
                    "source": r.source,
                    "inertia_pivot_kgm2": r.inertia_pivot_kgm2,
                    "inertia_axis_kgm2": r.inertia_axis_kgm2,
                    "damped_period_s": r.damped_period_s,
                    "damped_omega_radps": r.damped_omega_radps,
                    "undamped_period_s": r.undamped_period_s,
                    "damping_ratio": r.damping_ratio,
                    "log_decrement": r.log_decrement,
                    "spring_stiffness_n_per_m": r.spring_stiffness_n_per_m,
                    "fit_r2": r.fit_r2,
                }
                for r in self.runs
            ],
        }


def _upward_crossings(t: np.ndarray, y: np.ndarray, threshold: float) -> np.ndarray:
    """Times of upward zero crossings of y, linearly interpolated [s].

    A crossing counts only when y goes from below -threshold to above
    +threshold (hysteresis), so sensor noise near zero does not add crossings.
    """
    state = np.where(y > threshold, 1, np.where(y < -threshold, -1, 0))
    idx = np.flatnonzero(state)
    seq = state[idx]
    rises = np.flatnonzero((seq[:-1] == -1) & (seq[1:] == 1))
    times = []
    for r in rises:
        lo, hi = idx[r], idx[r + 1]
        seg = y[lo : hi + 1]
        j = lo + int(np.flatnonzero((seg[:-1] < 0.0) & (seg[1:] >= 0.0))[-1])
        times.append(t[j] - y[j] * (t[j + 1] - t[j]) / (y[j + 1] - y[j]))
    return np.array(times)


def _linear_part(t: np.ndarray, y: np.ndarray, sigma: float, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Best (p, q, c) of y = exp(-sigma t)(p cos wt + q sin wt) + c, and the residual."""
    e = np.exp(-sigma * t)
    basis = np.column_stack([e * np.cos(omega * t), e * np.sin(omega * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return coef, basis @ coef - y


def fit_oscillation(t: np.ndarray, y: np.ndarray, source: str = "<trace>") -> Oscillation:
    """Damped period and log decrement of a free-decay trace.

    Zero crossings give the first guess and the "clear oscillation" checks
    (at least MIN_CYCLES regular periods); a damped-sinusoid least-squares fit
    (frequency and decay nonlinear, amplitude/phase/offset linear) refines it.
    """
    check_time(source, t, min_samples=20)
    if not np.all(np.isfinite(y)):
        raise DataError(f"{source}: oscillation trace contains NaN or inf; expected finite numbers")
    t = t - t[0]
    yc = y - np.mean(y)
    scale = float(np.max(np.abs(yc)))
    if scale == 0.0:
        raise DataError(f"{source}: trace is constant; no clear oscillation")
    ups = _upward_crossings(t, yc, 0.05 * scale)
    if ups.size < MIN_CYCLES + 1:
        raise DataError(
            f"{source}: {max(ups.size - 1, 0)} full cycle(s) found; no clear oscillation "
            f"(expected at least {MIN_CYCLES} cycles of free decay)"
        )
    periods = np.diff(ups)
    spread = float(np.std(periods) / np.mean(periods))
    if spread > 0.15:
        raise DataError(
            f"{source}: zero-crossing periods vary by {100 * spread:.0f} % (std/mean); no clear "
            "oscillation (expected a regular free decay; trim the excitation with fit_start_s)"
        )
    omega0 = TWO_PI / float(np.median(periods))
    # Decay guess from the first and last cycle peaks (eq. 50 over many cycles).
    cycle_peaks = [np.max(yc[(t >= a) & (t < b)]) for a, b in pairwise(ups)]
    peaks = np.array([p for p in cycle_peaks if p > 0.0])
    sigma0 = 0.0
    if peaks.size >= 2:
        sigma0 = max(math.log(peaks[0] / peaks[-1]) / ((peaks.size - 1) * TWO_PI / omega0), 0.0)

    def residual(x: np.ndarray) -> np.ndarray:
        return _linear_part(t, yc, x[0], x[1])[1] / scale

    fit = least_squares(
        residual,
        x0=[sigma0, omega0],
        bounds=([-0.5 * omega0, 0.5 * omega0], [omega0, 2.0 * omega0]),
        x_scale=[omega0 * 0.01 + 1e-6, omega0],
        method="trf",
    )
    sigma, omega = float(fit.x[0]), float(fit.x[1])
    coef, res = _linear_part(t, yc, sigma, omega)
    r2 = 1.0 - float(np.sum(res**2) / np.sum((yc - np.mean(yc)) ** 2))
    if r2 < MIN_FIT_R2:
        raise DataError(
            f"{source}: damped-sinusoid fit explains {100 * r2:.0f} % of the trace variance; "
            f"no clear oscillation (expected >= {100 * MIN_FIT_R2:.0f} %)"
        )
    if sigma < 0.0:
        raise DataError(
            f"{source}: amplitude grows (decay rate {sigma:.4g} 1/s); expected a free, decaying "
            "oscillation (log decrement >= 0)"
        )
    period = TWO_PI / omega
    return Oscillation(
        damped_period_s=period,
        log_decrement=sigma * period,
        amplitude=float(math.hypot(coef[0], coef[1])),
        offset=float(coef[2] + np.mean(y)),
        fit_r2=r2,
        cycles=float(t[-1] / period),
    )


def inertia_from_period(
    damped_period_s: float, damping_ratio: float, stiffness_n_per_m: float, geom: PivotGeometry
) -> tuple[float, float, float]:
    """(undamped period [s], I about pivot, I about CoM axis [kg m^2]) by eq. 52, 49, 53."""
    if not 0.0 <= damping_ratio < 1.0:
        raise DataError(f"damping ratio {damping_ratio!r}; expected 0 <= zeta < 1 (under-damped oscillation)")
    if not (damped_period_s > 0.0 and stiffness_n_per_m > 0.0):
        raise DataError(f"damped period {damped_period_s!r} s, stiffness {stiffness_n_per_m!r} N/m; expected both > 0")
    tau = math.sqrt(1.0 - damping_ratio**2) * damped_period_s
    i_pivot = tau**2 * stiffness_n_per_m * geom.lever_arm_m**2 / TWO_PI**2
    i_axis = i_pivot - geom.fixture_inertia_kgm2 - geom.mass_kg * geom.axis_distance_m**2
    return tau, i_pivot, i_axis


def spring_stiffness(deflection_m: np.ndarray, force_n: np.ndarray, source: str) -> float:
    """k from the run's own force/deflection samples: slope of a straight-line fit [N/m]."""
    span = float(np.ptp(deflection_m))
    if span <= 0.0:
        raise DataError(f"{source}: deflection_m does not vary; cannot fit the spring stiffness")
    slope = float(np.polyfit(deflection_m, force_n, 1)[0])
    if slope <= 0.0:
        raise DataError(
            f"{source}: spring force falls with deflection (slope {slope:.4g} N/m); expected "
            "force and deflection of the same sign convention (k > 0)"
        )
    return slope


def run_trace(table: BenchTable) -> tuple[str, np.ndarray, np.ndarray, np.ndarray]:
    """(signal column name, time, signal, window mask) of a run file.

    The window is ``fit_start_s`` .. ``fit_end_s`` from the metadata (default:
    the whole record), to cut off the push that starts the oscillation.
    """
    t = table.column("time_s")
    check_time(table.path, t, min_samples=20)
    name = next((c for c in SIGNAL_COLUMNS if table.has(c)), None)
    if name is None:
        raise DataError(f"{table.path}: no oscillation column; expected one of {list(SIGNAL_COLUMNS)}")
    start = table.number("fit_start_s", float(t[0]))
    end = table.number("fit_end_s", float(t[-1]))
    return name, t, table.column(name), (t >= start) & (t <= end)


def identify_run(table: BenchTable, geom: PivotGeometry) -> RunResult:
    """One run file -> RunResult (see module docstring for the steps)."""
    name, t, y, window = run_trace(table)
    if table.has("spring_force_n"):
        if name != "deflection_m":
            raise DataError(f"{table.path}: spring_force_n needs the deflection_m column to fit k")
        k = spring_stiffness(y[window], table.column("spring_force_n")[window], table.path)
    else:
        k = table.number("spring_stiffness_n_per_m")
        if k <= 0.0:
            raise DataError(f"{table.path}: spring_stiffness_n_per_m = {k!r}; expected > 0 N/m")
    osc = fit_oscillation(t[window], y[window], table.path)
    zeta = damping_ratio_from_log_decrement(osc.log_decrement)
    tau, i_pivot, i_axis = inertia_from_period(osc.damped_period_s, zeta, k, geom)
    return RunResult(
        source=table.path,
        spring_stiffness_n_per_m=k,
        damped_period_s=osc.damped_period_s,
        damped_omega_radps=TWO_PI / osc.damped_period_s,
        log_decrement=osc.log_decrement,
        damping_ratio=zeta,
        undamped_period_s=tau,
        undamped_omega_radps=TWO_PI / tau,
        inertia_pivot_kgm2=i_pivot,
        inertia_axis_kgm2=i_axis,
        fit_r2=osc.fit_r2,
        cycles=osc.cycles,
    )


def geometry_from_table(table: BenchTable) -> PivotGeometry:
    geom = PivotGeometry(
        lever_arm_m=table.number("lever_arm_m"),
        axis_distance_m=table.number("axis_distance_m"),
        fixture_inertia_kgm2=table.number("fixture_inertia_kgm2", 0.0),
        mass_kg=table.number("mass_kg"),
    )
    geom.check(table.path)
    return geom


def identify_inertia(tables: Sequence[BenchTable]) -> InertiaResult:
    """Average the runs of one axis; all files must name the same axis and geometry."""
    if not tables:
        raise DataError("inertia: no run files given; expected one CSV per run")
    axis = tables[0].text("axis")
    if axis not in AXES:
        raise DataError(f"{tables[0].path}: axis = {axis!r}; expected one of {list(AXES)}")
    geom = geometry_from_table(tables[0])
    for tab in tables[1:]:
        other_axis, other = tab.text("axis"), geometry_from_table(tab)
        if other_axis != axis or other != geom:
            raise DataError(
                f"{tab.path}: axis/geometry ({other_axis}, {other}) differ from {tables[0].path} "
                f"({axis}, {geom}); expected runs of one axis on one rig"
            )
    runs = tuple(identify_run(tab, geom) for tab in tables)
    return InertiaResult(axis=axis, geometry=geom, runs=runs)
