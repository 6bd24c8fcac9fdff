"""Hydro-pneumatic spring-damper unit characterisation (seed Ch. 4.2.3, Fig. 4-14 to 4-19).

Rig data: displacement and axial force of the unit in the actuator (1 kHz in
the seed), one file per excitation: very slow strokes (0.01 Hz, x_dot ~ 0)
and sinusoids of 0.08 m amplitude at 0.01-2 Hz.

Sign conventions (project = seed): displacement x positive in EXTENSION,
x = 0 fully extended against the rebound stop, compression negative; force
positive in TENSION, so the gas spring's push is negative ("compressive
forces are negative", seed Ch. 4.2.3.2) and the damper force has the sign of
the velocity.

Spring curve: in the slowest file, samples are split into compression
(v < 0) and rebound (v > 0) branches, each averaged in displacement bins;
the spring force is the mean of the two branches and half their difference
is the hysteresis (seal friction, residual damping), which belongs to the
damper (seed). The preload at x = 0 is checked against P * A (eq. 57-58).

Damper curve: in every file the spring force at the sample's displacement is
subtracted (the seed subtracted the static force at half compression, which
equals it at the peak-velocity instant of a sinusoid centred there); the
damper force at each file's peak extension and peak compression velocity
gives one point each (seed: "force magnitudes at the peak velocities"); the
slow files give the friction near zero velocity. Beyond the highest measured
velocity the curve is extended linearly through the top points and those
points are flagged ``extrapolated``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from scipy.signal import savgol_filter

from baja_control.errors import DataError
from baja_sim.identify.io import BenchTable, check_time

#: Samples within this fraction of a file's peak speed are averaged for its curve point.
PEAK_BAND = 0.97
#: Relative preload mismatch beyond which the check fails.
PRELOAD_TOL = 0.10


@dataclass(frozen=True)
class RigTrace:
    """One rig file: time [s], displacement [m], force [N] and derived velocity [m/s]."""

    source: str
    t: np.ndarray
    x: np.ndarray
    f: np.ndarray
    v: np.ndarray

    @property
    def peak_speed_mps(self) -> float:
        return float(np.max(np.abs(self.v)))


@dataclass(frozen=True)
class SpringCurve:
    displacement_m: np.ndarray
    force_n: np.ndarray  # mean of compression and rebound branches
    compression_force_n: np.ndarray
    rebound_force_n: np.ndarray
    source: str

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Spring force at x, linear inside and linearly extended outside the table [N]."""
        xs, fs = self.displacement_m, self.force_n
        out = np.interp(x, xs, fs)
        lo_slope = (fs[1] - fs[0]) / (xs[1] - xs[0])
        hi_slope = (fs[-1] - fs[-2]) / (xs[-1] - xs[-2])
        out = np.where(x < xs[0], fs[0] + lo_slope * (x - xs[0]), out)
        return np.where(x > xs[-1], fs[-1] + hi_slope * (x - xs[-1]), out)


@dataclass(frozen=True)
class PreloadCheck:
    measured_n: float  # |spring force| at x = 0 (full extension)
    expected_n: float  # P * A
    precharge_pa: float  # P used for the expectation
    piston_area_m2: float
    extrapolated_mm: float  # how far the table was extended to reach x = 0 [mm]

    @property
    def relative_error(self) -> float:
        return (self.measured_n - self.expected_n) / self.expected_n

    @property
    def ok(self) -> bool:
        return abs(self.relative_error) <= PRELOAD_TOL

    @property
    def effective_precharge_pa(self) -> float:
        """Pre-charge pressure that would give the measured preload (F / A) [Pa]."""
        return self.measured_n / self.piston_area_m2


@dataclass(frozen=True)
class DamperCurve:
    velocity_mps: np.ndarray  # strictly increasing, includes 0
    force_n: np.ndarray  # tension positive, 0 at v = 0
    extrapolated: np.ndarray  # bool: point lies beyond the measured velocities
    sources: tuple[str, ...]  # file of each point ("" for v = 0 and extrapolated ones)
    friction_extension_n: float  # damper force at the slowest file's peak speeds
    friction_compression_n: float
    max_measured_speed_mps: float


@dataclass(frozen=True)
class GasColumnFit:
    """Polytropic gas spring F = -F0 (L0 / (L0 + x))^n fitted to the spring curve.

    L0 = V0 / A is the gas column at full extension, F0 the measured preload,
    n the exponent held fixed (the vehicle model's ``spring.polytropic_exponent``).
    """

    gas_column_m: float
    polytropic_n: float
    rms_residual_n: float
    points: int


@dataclass(frozen=True)
class UnitResult:
    corner: str
    spring: SpringCurve
    preload: PreloadCheck
    gas: GasColumnFit
    damper: DamperCurve
    traces: tuple[RigTrace, ...]

    def summary(self) -> dict[str, object]:
        d, p = self.damper, self.preload
        return {
            "corner": self.corner,
            "spring_source": self.spring.source,
            "spring_displacement_m": self.spring.displacement_m,
            "spring_force_n": self.spring.force_n,
            "preload_measured_n": p.measured_n,
            "preload_expected_n": p.expected_n,
            "preload_relative_error": p.relative_error,
            "preload_ok": p.ok,
            "effective_precharge_pa": p.effective_precharge_pa,
            "gas_column_m": self.gas.gas_column_m,
            "gas_fit_rms_n": self.gas.rms_residual_n,
            "polytropic_n": self.gas.polytropic_n,
            "damper_velocity_mps": d.velocity_mps,
            "damper_force_n": d.force_n,
            "damper_extrapolated": d.extrapolated,
            "damper_friction_extension_n": d.friction_extension_n,
            "damper_friction_compression_n": d.friction_compression_n,
            "max_measured_speed_mps": d.max_measured_speed_mps,
        }


def _odd(n: float, lo: int, hi: int) -> int:
    k = int(min(max(round(n), lo), hi))
    return k if k % 2 else k + 1


def _period_estimate(t: np.ndarray, x: np.ndarray) -> float:
    """Dominant period of the stroke from mean crossings; the record length if fewer than two."""
    xc = x - 0.5 * (x.max() + x.min())
    s = np.signbit(xc)
    idx = np.flatnonzero(s[1:] != s[:-1])
    if idx.size >= 3:
        return float(2.0 * np.median(np.diff(t[idx])))
    return float(t[-1] - t[0])


def load_trace(table: BenchTable) -> RigTrace:
    """Columns time_s, displacement_m, force_n -> RigTrace with a smoothed derivative velocity.

    The seed used a backward difference; at 1 kHz with a noisy LVDT that
    amplifies noise, so a Savitzky-Golay derivative over ~1/50 of a stroke
    period is used instead (same value for a clean signal).
    """
    t = table.column("time_s")
    dt = check_time(table.path, t, min_samples=50)
    x, f = table.column("displacement_m"), table.column("force_n")
    stroke = float(np.ptp(x))
    if stroke < 1e-3:
        raise DataError(f"{table.path}: displacement_m spans {stroke * 1e3:.2f} mm; expected a stroke of >= 1 mm")
    win = _odd(_period_estimate(t, x) / 50.0 / dt, 7, 2001)
    win = min(win, t.size - 1 if t.size % 2 == 0 else t.size)
    v = savgol_filter(x, win, 2, deriv=1, delta=dt)
    return RigTrace(table.path, t, x, f, v)


def spring_curve(trace: RigTrace, bins: int = 40) -> SpringCurve:
    """Mean of the compression and rebound branches of a slow stroke, per displacement bin."""
    vmax = trace.peak_speed_mps
    moving = np.abs(trace.v) > 0.2 * vmax  # turning points belong to neither branch
    edges = np.linspace(trace.x.min(), trace.x.max(), bins + 1)
    centres, comp, reb = [], [], []
    for lo, hi in pairwise(edges):
        inside = (trace.x >= lo) & (trace.x <= hi) & moving
        c, r = inside & (trace.v < 0.0), inside & (trace.v > 0.0)
        if c.sum() >= 3 and r.sum() >= 3:
            centres.append(float(np.mean(trace.x[c | r])))
            comp.append(float(np.mean(trace.f[c])))
            reb.append(float(np.mean(trace.f[r])))
    if len(centres) < 5:
        raise DataError(
            f"{trace.source}: only {len(centres)} displacement bins hold both compression and rebound "
            "samples; expected a full slow stroke (down and back up) for the spring curve"
        )
    xs = np.array(centres)
    order = np.argsort(xs)
    comp_a, reb_a = np.array(comp)[order], np.array(reb)[order]
    return SpringCurve(xs[order], 0.5 * (comp_a + reb_a), comp_a, reb_a, trace.source)


def preload_check(spring: SpringCurve, precharge_pa: float, piston_diameter_m: float) -> PreloadCheck:
    """Spring force at full extension (x = 0) against P * A (seed eq. 57-58)."""
    if precharge_pa <= 0.0 or piston_diameter_m <= 0.0:
        raise DataError(
            f"preload check: precharge {precharge_pa!r} Pa, piston diameter {piston_diameter_m!r} m; expected > 0"
        )
    area = math.pi * (0.5 * piston_diameter_m) ** 2
    measured = float(-spring(np.array([0.0]))[0])
    gap = max(0.0 - float(spring.displacement_m[-1]), 0.0)
    return PreloadCheck(measured, precharge_pa * area, precharge_pa, area, gap * 1e3)


def fit_gas_column(
    spring: SpringCurve, preload_n: float, polytropic_n: float, bump_stop_onset_m: float, edge_m: float = 0.005
) -> GasColumnFit:
    """Least-squares L0 of the polytropic spring on the curve between the stops.

    (F / -F0)^(-1/n) = 1 + x / L0 is linear in x through (0, 1), so 1/L0 has a
    closed-form least-squares value; points within ``edge_m`` of full
    extension or beyond the bump-stop onset are left out.
    """
    x, f = spring.displacement_m, spring.force_n
    use = (x < -edge_m) & (x > -bump_stop_onset_m) & (f < 0.0)
    if use.sum() < 3:
        raise DataError(
            f"{spring.source}: {int(use.sum())} spring-curve points between the stops; expected >= 3 "
            "to fit the gas column"
        )
    y = (f[use] / -preload_n) ** (-1.0 / polytropic_n) - 1.0
    inv_l0 = float(np.sum(x[use] * y) / np.sum(x[use] ** 2))
    if inv_l0 <= 0.0:
        raise DataError(
            f"{spring.source}: spring force does not grow in compression (1/L0 = {inv_l0:.4g} 1/m); "
            "expected a gas spring stiffening as it is compressed"
        )
    l0 = 1.0 / inv_l0
    model = -preload_n * (l0 / (l0 + x[use])) ** polytropic_n
    return GasColumnFit(l0, polytropic_n, float(np.sqrt(np.mean((model - f[use]) ** 2))), int(use.sum()))


def resample_damper(curve: DamperCurve, velocities_mps: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Damper forces at given breakpoints (linear in the table) and whether each lies beyond
    the measured speeds; breakpoints outside the table are an error (raise extrapolate_to_mps)."""
    v = np.asarray(velocities_mps, dtype=float)
    lo, hi = curve.velocity_mps[0], curve.velocity_mps[-1]
    if v.min() < lo - 1e-12 or v.max() > hi + 1e-12:
        raise DataError(
            f"damper curve spans [{lo:.3f}, {hi:.3f}] m/s; breakpoints [{v.min()}, {v.max()}] m/s need "
            "a larger extrapolate_to_mps"
        )
    return np.interp(v, curve.velocity_mps, curve.force_n), np.abs(v) > curve.max_measured_speed_mps + 1e-9


def _peak_point(trace: RigTrace, damper_force: np.ndarray, sign: float) -> tuple[float, float]:
    """Mean (velocity, damper force) over samples near the peak speed in one direction."""
    vs = sign * trace.v
    near = vs >= PEAK_BAND * float(vs.max())
    return float(np.mean(trace.v[near])), float(np.mean(damper_force[near]))


def damper_curve(
    traces: Sequence[RigTrace], spring: SpringCurve, extrapolate_to_mps: float = 0.0, fit_points: int = 3
) -> DamperCurve:
    """Force-velocity points at each file's peak speeds, 0 at rest, linear extension beyond."""
    pts: list[tuple[float, float, str]] = []
    for tr in traces:
        fd = tr.f - spring(tr.x)
        for sign in (1.0, -1.0):
            v, f = _peak_point(tr, fd, sign)
            if sign * v <= 0.0:
                raise DataError(f"{tr.source}: no {'extension' if sign > 0 else 'compression'} stroke found")
            pts.append((v, f, tr.source))
    slowest = min(traces, key=lambda tr: tr.peak_speed_mps)
    fd_slow = slowest.f - spring(slowest.x)
    fric_ext = _peak_point(slowest, fd_slow, 1.0)[1]
    fric_comp = _peak_point(slowest, fd_slow, -1.0)[1]
    pts.append((0.0, 0.0, ""))
    pts.sort(key=lambda p: p[0])
    merged: list[tuple[float, float, str]] = []
    for v, f, src in pts:  # equal peak speeds from repeated runs: average them
        if merged and abs(v - merged[-1][0]) < 1e-4:
            pv, pf, ps = merged[-1]
            merged[-1] = (0.5 * (v + pv), 0.5 * (f + pf), ps)
        else:
            merged.append((v, f, src))
    vel = [p[0] for p in merged]
    frc = [p[1] for p in merged]
    sources = [p[2] for p in merged]
    extra = [False] * len(vel)
    vmax_meas = max(abs(vel[0]), abs(vel[-1]))
    if extrapolate_to_mps > 0.0:
        for side in (1.0, -1.0):
            side_pts = [(v, f) for v, f in zip(vel, frc) if side * v > 0.0]
            if side * (side_pts[-1][0] if side > 0 else side_pts[0][0]) >= extrapolate_to_mps:
                continue
            top = sorted(side_pts, key=lambda p: abs(p[0]))[-fit_points:]
            if len(top) < 2:
                raise DataError(
                    f"damper curve: {len(top)} measured point(s) in "
                    f"{'extension' if side > 0 else 'compression'}; expected >= 2 to extrapolate"
                )
            slope, icpt = np.polyfit([p[0] for p in top], [p[1] for p in top], 1)
            v_new = side * extrapolate_to_mps
            f_new = float(slope * v_new + icpt)
            at = len(vel) if side > 0 else 0
            vel.insert(at, v_new)
            frc.insert(at, f_new)
            sources.insert(at, "")
            extra.insert(at, True)
    return DamperCurve(
        velocity_mps=np.array(vel),
        force_n=np.array(frc),
        extrapolated=np.array(extra, dtype=bool),
        sources=tuple(sources),
        friction_extension_n=fric_ext,
        friction_compression_n=fric_comp,
        max_measured_speed_mps=vmax_meas,
    )


def identify_unit(
    tables: Sequence[BenchTable],
    corner: str,
    precharge_pa: float,
    piston_diameter_m: float,
    extrapolate_to_mps: float = 2.0,
    spring_bins: int = 40,
    polytropic_n: float = 1.0,
    bump_stop_onset_m: float = 0.16,
) -> UnitResult:
    """All rig files of one unit -> spring curve, preload check, damper curve.

    The slowest file (lowest peak speed) gives the spring curve and the gas
    column fit (exponent ``polytropic_n``); every file gives damper points. At least two files
    are needed (slow stroke plus one faster sinusoid).
    """
    if corner not in ("front", "rear"):
        raise DataError(f"unit: corner = {corner!r}; expected 'front' or 'rear'")
    if len(tables) < 2:
        raise DataError(
            f"unit: {len(tables)} rig file(s); expected at least 2 (a slow 0.01 Hz stroke for the "
            "spring and friction, and faster sinusoids for the damper curve)"
        )
    traces = tuple(load_trace(tab) for tab in tables)
    slowest = min(traces, key=lambda tr: tr.peak_speed_mps)
    spring = spring_curve(slowest, spring_bins)
    preload = preload_check(spring, precharge_pa, piston_diameter_m)
    gas = fit_gas_column(spring, preload.measured_n, polytropic_n, bump_stop_onset_m)
    damper = damper_curve(traces, spring, extrapolate_to_mps)
    return UnitResult(corner, spring, preload, gas, damper, traces)
