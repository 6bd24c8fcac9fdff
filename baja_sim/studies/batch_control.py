"""Batched closed loop for sweeps: the fixed laws on TRUE states with the ideal MR plant,
many parameter/gain sets in one numba ``prange`` kernel.

It is the Python chain of :func:`baja_sim.closed_loop.run_closed_loop` with
``estimator='truth'`` and ``damper_mode='ideal'`` (TruthEstimator -> SystemController ->
clip to the ideal force limits), written as a jitted loop so a 21 x 21 grid fits in a
minute. Per corner, every control period (seed 100 Hz):

- zs = body vertical velocity above the wheel, zu = wheel vertical velocity,
  zsu = zs - zu, xmr = MR stroke velocity (all true, from the model's aux outputs);
- the car side's corner arithmetic (:func:`baja_control.control.kernel.corner_command`,
  the function the SystemController runs): demand F_SA,z (eq. 1-8; ``rel`` = xmr for
  eq. 60, else zsu), the passive F_d,z = k_u * scale * curve(k_u * zsu)
  (:func:`baja_control.control.passive.vertical_force`, as PassiveDamperModel), the
  eq. 59 share, floored at 0, converted to the MR axis (/ k_mr), set to 0 where it would
  be active (dissipative_only); then clipped to the ideal limits [lo, hi] N;
- the command takes effect ``latency_steps`` integration steps later (default one
  control period) and is held.

The vehicle is advanced step by step as :func:`baja_sim.vehicle.kernel.integrate` advances
it (same RK4 stages, so the same bits as :func:`baja_sim.vehicle.runner.simulate` with a
controller), in one loop per run. ``fields`` keeps only some trace fields
(:class:`ChannelTrace`): a sweep's ride summary reads 10 of the 23, and the kernel then
writes 35 of the 119 columns per 1 kHz sample.
The decision strategy and the sensor/estimator chain are NOT in this kernel (use the
Python closed loop for those).

numba caches each jitted function by its own file only: a change to the plant kernel or the
tyre model it calls must come with a change to this file (or a cleared NUMBA_CACHE_DIR),
else a warm cache keeps running the batched loop compiled with the previous plant.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from baja_control.control.kernel import N_LAW, corner_command, law_row
from baja_control.control.passive import vertical_force
from baja_control.errors import ConfigError, ModelInputError
from baja_control.names import LAW_CODES, DamperMode, Estimator, Plant
from baja_sim.vehicle import kernel as K

# columns of the per-run control row: the car side's law row, then the passive subtraction and the limits
C_SUB_PASSIVE, C_LO, C_HI = range(N_LAW, N_LAW + 3)
N_CTL = N_LAW + 3


@dataclass(frozen=True)
class BatchControl:
    """One run's control setting for the kernel (gains vertical, N s/m; limits axial, N)."""

    law: str
    gain_nspm: float
    bias: float = 1.0
    use_damper_velocity: bool = False
    subtract_passive: bool = True
    dissipative_only: bool = True
    force_limits_n: tuple[float, float] = (-2600.0, 2300.0)
    on_damping_nspm: float = 0.0  # the 2-state laws' damping
    off_damping_nspm: float = 0.0

    def row(self) -> np.ndarray:
        if self.law not in LAW_CODES:
            raise ConfigError(f"batch control: law = {self.law!r}; expected one of {list(LAW_CODES)}")
        law = law_row(
            LAW_CODES[self.law],
            self.gain_nspm,
            self.bias,
            self.on_damping_nspm,
            self.off_damping_nspm,
            self.use_damper_velocity,
            self.dissipative_only,
        )
        return np.concatenate([law, [float(self.subtract_passive), *self.force_limits_n]])

    @classmethod
    def from_settings(cls, settings, force_limits_n: tuple[float, float] = (-2600.0, 2300.0)) -> BatchControl:
        """From a :class:`baja_sim.closed_loop.ClosedLoopSettings` (truth estimator, ideal damper) and
        the vehicle's ``mr_damper.force_limits_n`` [N]."""
        if settings.estimator != Estimator.TRUTH or settings.damper_mode != DamperMode.IDEAL:
            raise ConfigError(
                f"batch control: estimator={settings.estimator!r}, damper_mode={settings.damper_mode!r}; "
                "the batched kernel supports only estimator='truth', damper_mode='ideal'"
            )
        lp = settings.control.law
        sh = settings.control.share
        return cls(
            lp.law,
            float(lp.gain_nspm),
            float(lp.bias),
            bool(lp.use_damper_velocity),
            bool(sh.subtract_passive),
            bool(sh.dissipative_only),
            (float(force_limits_n[0]), float(force_limits_n[1])),
            float(lp.on_damping_nspm),
            float(lp.off_damping_nspm),
        )


@njit(cache=True)
def control_law(ctl, aux, P, dv, dfc, out):
    """Axial MR force command (4,) from one sample's aux row: the car-side corner arithmetic
    (:func:`baja_control.control.kernel.corner_command`, the passive force of
    :func:`baja_control.control.passive.vertical_force`) on the true states, clipped to the
    ideal limits."""
    scale = P[K.P_DSCALE]
    for i in range(4):
        zs = aux[K.A_BODYVZ + i]
        zu = aux[K.A_WVEL + i]
        zsu = zs - zu
        passive = vertical_force(zsu, P[K.P_RU + i], scale, dv, dfc, i) if ctl[C_SUB_PASSIVE] > 0.5 else 0.0
        _demand, axial = corner_command(ctl, zs, zu, zsu, aux[K.A_SVEL + i], passive, P[K.P_RM + i])
        out[i] = min(max(axial, ctl[C_LO]), ctl[C_HI])


@njit(cache=True)
def control_kinematics(x, P, A, aux):
    """The aux entries :func:`control_law` reads (A_WVEL, A_SVEL, A_BODYVZ), from the state
    alone, with the plant's kinematic functions (:func:`baja_sim.vehicle.kernel.wheel_point`,
    ``installation``, ``wheel_centre_velocity_body``, ``body_point_vertical_velocity``: the
    same bits as :func:`baja_sim.vehicle.kernel.derivatives`) but without the forces, the mass
    matrix and the tyres (a full derivative evaluation per control period would cost about 1/40
    of the kernel's work). ``A``: (3, 3) work array.
    """
    K._rot(x[3], x[4], x[5], A)
    p, q, r = x[9], x[10], x[11]
    for i in range(4):
        ry, rz, ey, ez, _cy, _cz, _th = K.wheel_point(i, x[12 + i], P)
        rm = K.installation(i, x[12 + i], P)[2]
        sd = x[16 + i]
        wrx, wry, wrz = K._cross(p, q, r, P[K.P_HX + i], ry, rz)
        vcx_b, vcy_b, vcz_b = K.wheel_centre_velocity_body(x[6], x[7], x[8], wrx, wry, wrz, sd, ey, ez)
        aux[K.A_WVEL + i] = A[2, 0] * vcx_b + A[2, 1] * vcy_b + A[2, 2] * vcz_b
        aux[K.A_SVEL + i] = -rm * sd
        aux[K.A_BODYVZ + i] = K.body_point_vertical_velocity(i, x, P, A)


@njit(cache=True)
def integrate_controlled(
    x,
    mr,
    n_steps,
    h,
    out_every,
    P,
    dv,
    dfc,
    tyre,
    road,
    road_s0,
    road_ds,
    bw_levels,
    bw_table,
    rack,
    spin,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    ctl,
    substeps,
    latency_steps,
    x_cols,
    aux_cols,
    out_t,
    out_x,
    out_aux,
):
    """One closed-loop run from t = 0 over ``n_steps`` steps; returns samples written.

    Per step it does what :func:`baja_sim.vehicle.kernel.integrate` does (same inputs, same
    RK4 stage order, so the same bits), in one loop over the whole run instead of one call
    per command change. A sample row holds the state columns ``x_cols`` and the aux columns
    ``aux_cols`` (all of them, or only what the caller's metrics read: a 20 s ride at 1 kHz
    is 15 MB of aux rows per run, and writing them was a third of the run's time).
    """
    veh = K.Vehicle(P, dv, dfc, tyre, bw_levels, bw_table)
    rd = K.Road(road, road_s0, road_ds)
    k1 = np.empty(K.N_STATE)
    k2 = np.empty(K.N_STATE)
    k3 = np.empty(K.N_STATE)
    k4 = np.empty(K.N_STATE)
    xt = np.empty(K.N_STATE)
    aux = np.zeros(K.N_AUX)
    work = K.new_work()
    cap = latency_steps // substeps + 2
    due = np.zeros(cap, dtype=np.int64)
    pend = np.zeros((cap, 4))
    head = 0
    count = 0
    cmd = np.zeros(4)
    c = np.zeros(4)
    u = np.zeros(K.N_INPUT)
    A = np.empty((3, 3))
    caux = np.zeros(K.N_AUX)
    nmax = out_t.shape[0]
    nx = x_cols.shape[0]
    na = aux_cols.shape[0]
    bouc_wen = P[K.P_MRMODE] > 0.5
    written = 0
    for step in range(n_steps):
        if step % substeps == 0:  # controller sample: the command is due latency_steps later
            control_kinematics(x, P, A, caux)
            control_law(ctl, caux, P, dv, dfc, c)
            slot = (head + count) % cap
            due[slot] = step + latency_steps
            for i in range(4):
                pend[slot, i] = c[i]
            count += 1
        while count > 0 and due[head] <= step:
            for i in range(4):
                cmd[i] = pend[head, i]
            head = (head + 1) % cap
            count -= 1
        t = step * h
        kp = min(step, rack.shape[0] - 1)
        if steer_mode == 1:
            u[0] = K.pure_pursuit_rack(x, P, path_y, path_x0, path_dx, lookahead)
        else:
            u[0] = rack[kp]
        u[1] = spin[kp]
        for i in range(4):
            u[2 + i] = cmd[i]
        sample = step % out_every == 0 and written < nmax
        if sample:
            out_t[written] = t
            for m in range(nx):
                out_x[written, m] = x[x_cols[m]]
        # the first RK4 stage is evaluated at (t, x): it also gives the output sample
        K.rk4_step(t, x, u, h, veh, rd, mr, k1, k2, k3, k4, xt, aux, work, sample)
        if sample:
            for m in range(na):
                out_aux[written, m] = aux[aux_cols[m]]
            written += 1
        if bouc_wen:
            K._advance_mr(x, mr, cmd, h, veh)
    return written


@njit(cache=True, parallel=True, nogil=True)
def integrate_controlled_batch(
    X,
    MR,
    n_steps,
    h,
    out_every,
    PB,
    dv,
    DFC,
    tyre,
    road,
    road_s0,
    road_ds,
    bw_levels,
    bw_table,
    rack,
    spin,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    CTL,
    substeps,
    latency_steps,
    x_cols,
    aux_cols,
    out_t,
    out_x,
    out_aux,
):
    """Parallel over runs b: parameters PB[b], damper tables DFC[b], control row CTL[b].
    Releases the GIL, so a sweep computes the metrics of one chunk while the next runs."""
    for bi in prange(X.shape[0]):
        integrate_controlled(
            X[bi],
            MR[bi],
            n_steps,
            h,
            out_every,
            PB[bi],
            dv,
            DFC[bi],
            tyre,
            road,
            road_s0,
            road_ds,
            bw_levels,
            bw_table,
            rack,
            spin,
            steer_mode,
            path_y,
            path_x0,
            path_dx,
            lookahead,
            CTL[bi],
            substeps,
            latency_steps,
            x_cols,
            aux_cols,
            out_t[bi],
            out_x[bi],
            out_aux[bi],
        )


#: VehicleTrace fields as kernel sample columns: (row 'x' or 'aux', first column, width), as
#: :func:`baja_sim.vehicle.runner.trace_fields` maps them (test/unit/studies checks the two agree).
TRACE_COLUMNS = {
    "position_m": ("x", 0, 3),
    "euler_rad": ("x", 3, 3),
    "velocity_body_mps": ("x", 6, 3),
    "angular_velocity_body_radps": ("x", 9, 3),
    "distance_m": ("x", 22, 1),
    "accel_body_mps2": ("aux", K.A_ACC, 3),
    "angular_accel_body_radps2": ("aux", K.A_ALPHA, 3),
    "wheel_travel_m": ("aux", K.A_TRAVEL, 4),
    "wheel_vertical_velocity_mps": ("aux", K.A_WVEL, 4),
    "wheel_vertical_accel_mps2": ("aux", K.A_WACC, 4),
    "damper_stroke_m": ("aux", K.A_STROKE, 4),
    "damper_velocity_mps": ("aux", K.A_SVEL, 4),
    "mr_damper_force_n": ("aux", K.A_FMR, 4),
    "passive_damper_force_n": ("aux", K.A_FPASS, 4),
    "spring_force_n": ("aux", K.A_FSPR, 4),
    "tyre_vertical_force_n": ("aux", K.A_FZ, 4),
    "tyre_lateral_force_n": ("aux", K.A_FY, 4),
    "tyre_longitudinal_force_n": ("aux", K.A_FX, 4),
    "in_contact": ("aux", K.A_CONTACT, 4),
    "road_height_m": ("aux", K.A_ZROAD, 4),
    "steering_rack_m": ("aux", K.A_RACK, 1),
    "road_wheel_angle_rad": ("aux", K.A_DELTA, 4),
    "wheel_spin_radps": ("aux", K.A_SPIN, 4),
}
#: Fields that are one column (a (N,) array, not (N, 1)).
_SCALAR_FIELDS = ("distance_m", "steering_rack_m")

#: What :func:`baja_sim.evaluation.ride_summary` reads from a trace.
RIDE_SUMMARY_FIELDS = (
    "position_m",
    "euler_rad",
    "velocity_body_mps",
    "angular_velocity_body_radps",
    "accel_body_mps2",
    "wheel_vertical_accel_mps2",
    "tyre_vertical_force_n",
    "in_contact",
    "wheel_travel_m",
    "damper_stroke_m",
)


class ChannelTrace:
    """Some fields of a :class:`baja_sim.state.VehicleTrace` (``time_s`` and the named ones),
    as arrays of the same shapes and values; any other field is an AttributeError naming it."""

    def __init__(self, time_s: np.ndarray, fields: dict[str, np.ndarray]) -> None:
        self.time_s = time_s
        self.fields = tuple(fields)
        self.__dict__.update(fields)

    def __getattr__(self, name: str):  # only called for attributes that are not there
        if name in TRACE_COLUMNS:
            raise AttributeError(f"ChannelTrace: field {name!r} was not kept (kept: {', '.join(self.fields)})")
        raise AttributeError(name)

    def __len__(self) -> int:
        return int(self.time_s.shape[-1])


def _columns(fields: Sequence[str]) -> tuple[np.ndarray, np.ndarray, dict[str, tuple[str, int, int]]]:
    """State and aux columns to write for ``fields``, and where each field sits in the rows."""
    xc: list[int] = []
    ac: list[int] = []
    where: dict[str, tuple[str, int, int]] = {}
    for f in fields:
        if f not in TRACE_COLUMNS:
            raise ConfigError(f"batch control: trace field {f!r}; expected one of {list(TRACE_COLUMNS)}")
        row, first, width = TRACE_COLUMNS[f]
        cols = xc if row == "x" else ac
        where[f] = (row, len(cols), width)
        cols.extend(range(first, first + width))
    return np.array(xc, dtype=np.int64), np.array(ac, dtype=np.int64), where


def _channel_traces(out_t, out_x, out_aux, where) -> list[ChannelTrace]:
    out = []
    for b in range(out_t.shape[0]):
        d = {}
        for f, (row, first, width) in where.items():
            src = out_x[b] if row == "x" else out_aux[b]
            v = src[:, first] if f in _SCALAR_FIELDS else src[:, first : first + width]
            d[f] = v > 0.5 if f == "in_contact" else v
        out.append(ChannelTrace(out_t[b], d))
    return out


@njit(cache=True, nogil=True)
def integrate_controlled_run(
    bi,
    X,
    MR,
    n_steps,
    h,
    out_every,
    PB,
    dv,
    DFC,
    tyre,
    road,
    road_s0,
    road_ds,
    bw_levels,
    bw_table,
    rack,
    spin,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    CTL,
    substeps,
    latency_steps,
    x_cols,
    aux_cols,
    out_t,
    out_x,
    out_aux,
):
    """Run ``bi`` of a batch, as :func:`integrate_controlled_batch` runs it, without the GIL:
    Python worker threads can then take the runs one at a time (no idle thread at the end
    of a chunk while another still has its static share to run)."""
    return integrate_controlled(
        X[bi],
        MR[bi],
        n_steps,
        h,
        out_every,
        PB[bi],
        dv,
        DFC[bi],
        tyre,
        road,
        road_s0,
        road_ds,
        bw_levels,
        bw_table,
        rack,
        spin,
        steer_mode,
        path_y,
        path_x0,
        path_dx,
        lookahead,
        CTL[bi],
        substeps,
        latency_steps,
        x_cols,
        aux_cols,
        out_t[bi],
        out_x[bi],
        out_aux[bi],
    )


class ControlledBatch:
    """The arrays of a batch of closed-loop runs (see :func:`simulate_controlled_batch`), to
    run all at once (:meth:`run_all`, numba threads) or run by run (:meth:`run`, any thread);
    :meth:`traces` once every run is done."""

    def __init__(
        self,
        scenario,
        params_list: Sequence,
        controls: Sequence[BatchControl],
        control_period_s: float = 0.01,
        latency_s: float | None = None,
        fields: Sequence[str] | None = None,
    ) -> None:
        from baja_sim.vehicle.model import ModelArrays, build_model
        from baja_sim.vehicle.runner import batch_arrays

        if len(params_list) == 0 or len(params_list) != len(controls):
            raise ModelInputError(
                f"simulate_controlled_batch: {len(params_list)} parameter sets and {len(controls)} controls; "
                "expected the same number >= 1"
            )
        cache: dict[int, ModelArrays] = {}  # one model per distinct parameter object
        for p in params_list:
            if id(p) not in cache:
                cache[id(p)] = build_model(p, plant=Plant.IDEAL.value)
        models = [cache[id(p)] for p in params_list]
        a = batch_arrays(scenario, params_list, models, who="simulate_controlled_batch")
        substeps = int(round(control_period_s / a.h))
        if substeps < 1 or abs(substeps * a.h - control_period_s) > 1e-9:
            raise ConfigError(
                f"batch control: control period {control_period_s} s is not a multiple of the step {a.h} s"
            )
        latency_steps = int(round((control_period_s if latency_s is None else latency_s) / a.h))
        CTL = np.ascontiguousarray(np.stack([c.row() for c in controls]))
        if fields is None:
            x_cols, aux_cols, self._where = np.arange(K.N_STATE), np.arange(K.N_AUX), None
        else:
            x_cols, aux_cols, self._where = _columns(fields)
            # channel-major rows (each column contiguous in time, seen through a transposed view):
            # the summaries then read every channel without a strided gather
            nb, n_out = a.out_t.shape
            a.out_x = np.zeros((nb, x_cols.size, n_out)).transpose(0, 2, 1)
            a.out_aux = np.zeros((nb, aux_cols.size, n_out)).transpose(0, 2, 1)
        self._a = a
        m0, road = a.m0, a.road
        self._args = (
            a.X,
            a.MR,
            a.n_steps + 1,
            a.h,
            a.out_every,
            a.PB,
            m0.damper_v,
            a.DFC,
            m0.tyre,
            road.z,
            road.s0,
            road.ds,
            m0.bw_levels,
            m0.bw_table,
            a.rack,
            a.spin,
            *a.path,
            CTL,
            substeps,
            latency_steps,
            x_cols,
            aux_cols,
            a.out_t,
            a.out_x,
            a.out_aux,
        )

    def __len__(self) -> int:
        return int(self._a.X.shape[0])

    def run_all(self) -> None:
        integrate_controlled_batch(*self._args)

    def run(self, b: int) -> None:
        integrate_controlled_run(b, *self._args)

    def traces(self) -> list:
        a = self._a
        return a.traces() if self._where is None else _channel_traces(a.out_t, a.out_x, a.out_aux, self._where)


def simulate_controlled_batch(
    scenario,
    params_list: Sequence,
    controls: Sequence[BatchControl],
    control_period_s: float = 0.01,
    latency_s: float | None = None,
    fields: Sequence[str] | None = None,
):
    """Closed-loop runs (ideal plant, true states) of ``scenario``, one per (params, control).

    Returns a list of :class:`baja_sim.state.VehicleTrace`, or with ``fields`` (names of
    VehicleTrace fields, e.g. :data:`RIDE_SUMMARY_FIELDS`) a list of :class:`ChannelTrace`
    holding ``time_s`` and those fields only (the same values; the kernel writes only their
    columns). All parameter sets must share the integration step, the damper-curve
    breakpoints and the tyre file.
    """
    batch = ControlledBatch(scenario, params_list, controls, control_period_s, latency_s, fields)
    batch.run_all()
    return batch.traces()
