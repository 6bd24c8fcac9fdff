"""simulate(): one run (optionally closed loop), simulate_batch(): parallel open-loop sweeps.

See the package docstring (:mod:`baja_sim.vehicle`) for the controller hook contract.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import pairwise
from typing import Any, Protocol

import numpy as np

from baja_control.errors import ModelInputError
from baja_control.names import Plant
from baja_sim.maneuvers.scenario import Scenario
from baja_sim.state import VehicleTrace
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle.model import ModelArrays, RoadArrays, build_model, initial_state, rear_effective_radius
from baja_sim.vehicle_params import VehicleParams


class Controller(Protocol):
    """A sampled controller plugged into :func:`simulate` (see baja_sim.vehicle)."""

    period_s: float

    def step(self, sample: dict[str, np.ndarray]) -> Sequence[float]: ...


def _cam_overrides(scenario: Scenario, params: VehicleParams | None) -> dict:
    """ELLIPS_* of the tyre file's [CONTACT_PATCH] when the road uses the tandem cams."""
    if params is None or scenario.road is None or scenario.road.contact != "tandem_cam":
        return {}
    from baja_control.params.paths import resolve_config
    from baja_sim.road.tandem_cam import contact_patch_from_tir

    return contact_patch_from_tir(resolve_config(params.tyre.property_file, "tyre.property_file"))


def _road_arrays(scenario: Scenario, model: ModelArrays, params: VehicleParams | None = None) -> RoadArrays:
    if scenario.road is None:
        return RoadArrays.flat()
    profile = scenario.road
    if scenario.envelope_road:
        from baja_sim.road.contact import wheel_roads

        # one effective track per wheel (4, N): each axle's mean static tyre load (the tandem
        # cams' spacing follows the contact length); radius and vertical stiffness as the model uses them
        load = model.static_corner_load_n
        z = wheel_roads(
            profile,
            float(model.P[K.P_R0]),
            float(model.P[K.P_KT]),
            (float(load[:2].mean()), float(load[2:].mean())),
            cam_overrides=_cam_overrides(scenario, params),
        )
        return RoadArrays(z, profile.s0_m, profile.ds_m)
    return RoadArrays.from_profile(profile)


#: steer_mode, path_y, path_x0, path_dx, lookahead of the kernels.
PathArrays = tuple[int, np.ndarray, float, float, float]
#: K.integrate's arguments P .. spin_prog (before cmd) and steer_mode .. out_aux (after it), as
#: fixed-length tuples so that a type checker can count the kernel's parameters.
KernelArgs = tuple[Any, Any, Any, Any, Any, Any, Any, Any, Any, Any, Any]
KernelTail = tuple[Any, Any, Any, Any, Any, Any, Any, Any]


def _path_arrays(scenario: Scenario) -> PathArrays:
    if scenario.path is None:
        return 0, np.zeros(2), 0.0, 1.0, 1.0
    p = scenario.path
    return 1, p.y_m, float(p.x0_m), float(p.dx_m), float(p.lookahead_m)


def _programs(scenario: Scenario, model: ModelArrays, h: float, n_steps: int):
    t = np.arange(n_steps + 1) * h
    rack = np.ascontiguousarray(scenario.rack_m(t), dtype=np.float64)
    speed = np.asarray(scenario.speed_mps(t), dtype=np.float64)
    spin = np.ascontiguousarray(speed / rear_effective_radius(model))
    if rack.shape != t.shape or spin.shape != t.shape or not (np.all(np.isfinite(rack)) and np.all(np.isfinite(spin))):
        raise ModelInputError(
            f"scenario {scenario.name!r}: rack/speed programs must return finite arrays shaped like t"
        )
    return rack, spin, float(speed[0])


def _grid(scenario: Scenario, params: VehicleParams) -> tuple[float, int, int]:
    h = params.integration.step_s
    n_steps = int(round(scenario.duration_s / h))
    out_every = max(1, int(round(1.0 / (scenario.output_rate_hz * h))))
    return h, n_steps, out_every


def trace_fields(t: np.ndarray, X: np.ndarray, AUX: np.ndarray) -> dict[str, np.ndarray]:
    """VehicleTrace fields from kernel rows (leading axes kept: (..., N))."""
    a = AUX
    return dict(
        time_s=t,
        position_m=X[..., 0:3],
        euler_rad=X[..., 3:6],
        velocity_body_mps=X[..., 6:9],
        angular_velocity_body_radps=X[..., 9:12],
        accel_body_mps2=a[..., K.A_ACC : K.A_ACC + 3],
        angular_accel_body_radps2=a[..., K.A_ALPHA : K.A_ALPHA + 3],
        wheel_travel_m=a[..., K.A_TRAVEL : K.A_TRAVEL + 4],
        wheel_vertical_velocity_mps=a[..., K.A_WVEL : K.A_WVEL + 4],
        wheel_vertical_accel_mps2=a[..., K.A_WACC : K.A_WACC + 4],
        damper_stroke_m=a[..., K.A_STROKE : K.A_STROKE + 4],
        damper_velocity_mps=a[..., K.A_SVEL : K.A_SVEL + 4],
        mr_damper_force_n=a[..., K.A_FMR : K.A_FMR + 4],
        passive_damper_force_n=a[..., K.A_FPASS : K.A_FPASS + 4],
        spring_force_n=a[..., K.A_FSPR : K.A_FSPR + 4],
        tyre_vertical_force_n=a[..., K.A_FZ : K.A_FZ + 4],
        tyre_lateral_force_n=a[..., K.A_FY : K.A_FY + 4],
        tyre_longitudinal_force_n=a[..., K.A_FX : K.A_FX + 4],
        in_contact=a[..., K.A_CONTACT : K.A_CONTACT + 4] > 0.5,
        road_height_m=a[..., K.A_ZROAD : K.A_ZROAD + 4],
        steering_rack_m=a[..., K.A_RACK],
        road_wheel_angle_rad=a[..., K.A_DELTA : K.A_DELTA + 4],
        wheel_spin_radps=a[..., K.A_SPIN : K.A_SPIN + 4],
        distance_m=X[..., 22],
    )


def _sample(t: float, x: np.ndarray, aux: np.ndarray) -> dict[str, np.ndarray]:
    d = trace_fields(np.asarray(t), x.copy(), aux.copy())
    d["body_vertical_velocity_corner_mps"] = aux[K.A_BODYVZ : K.A_BODYVZ + 4].copy()
    d["wheel_unit_compression_m"] = aux[K.A_UNIT_STROKE : K.A_UNIT_STROKE + 4].copy()
    return d


def simulate(
    scenario: Scenario,
    params: VehicleParams | None = None,
    controller: Any = None,
    plant: str = "ideal",
    model: ModelArrays | None = None,
) -> VehicleTrace:
    """Run ``scenario`` with the 12-DOF model; see :mod:`baja_sim.vehicle` for the hook."""
    return simulate_detailed(scenario, params, controller, plant, model)[0]


def simulate_detailed(
    scenario: Scenario,
    params: VehicleParams | None = None,
    controller: Any = None,
    plant: str = "ideal",
    model: ModelArrays | None = None,
    progress: Callable[[float], None] | None = None,
) -> tuple[VehicleTrace, np.ndarray]:
    """:func:`simulate`, and the kernel's auxiliary outputs at the trace's samples
    ((N, kernel.N_AUX): the drive torque and power among them, kernel.A_DRIVE_*).

    ``progress(t_s)``: called with the simulated time reached [s], :data:`PROGRESS_CALLS`
    times over the run. The passive run then integrates in as many pieces; the kernel
    advances the state in place and indexes its programs by absolute step, so the pieces give
    the same trace as one call (the closed loop calls it per control period anyway)."""
    params = params or VehicleParams()
    model = model or build_model(params, plant=plant)
    if (model.P[K.P_MRMODE] > 0.5) != (plant == Plant.BOUC_WEN):
        raise ModelInputError(f"simulate: model was built for another plant than {plant!r}")
    road = _road_arrays(scenario, model, params)
    h, n_steps, out_every = _grid(scenario, params)
    rack, spin, v0 = _programs(scenario, model, h, n_steps)
    steer_mode, path_y, path_x0, path_dx, lookahead = _path_arrays(scenario)
    z0 = 0.5 * (road.z[0, 0] + road.z[1, 0]) if scenario.road is not None else 0.0
    x = initial_state(model, v0, z0)
    mr = np.zeros(8)
    n_out = n_steps // out_every + 1
    out_t = np.zeros(n_out)
    out_x = np.zeros((n_out, K.N_STATE))
    out_aux = np.zeros((n_out, K.N_AUX))
    args: KernelArgs = (
        model.P,
        model.damper_v,
        model.damper_f,
        model.tyre,
        road.z,
        road.s0,
        road.ds,
        model.bw_levels,
        model.bw_table,
        rack,
        spin,
    )
    tail: KernelTail = (steer_mode, path_y, path_x0, path_dx, lookahead, out_t, out_x, out_aux)

    written = 0
    if controller is None:
        edges = [0, n_steps + 1] if progress is None else _progress_edges(n_steps + 1)
        for k0, k1 in pairwise(edges):
            written += K.integrate(x, mr, k0 * h, k1 - k0, h, out_every, *args, np.zeros(4), *tail, written)
            if progress is not None:
                progress(k1 * h)
    else:
        written = _closed_loop(
            controller,
            x,
            mr,
            h,
            n_steps,
            out_every,
            args,
            tail,
            model,
            road,
            rack,
            spin,
            steer_mode,
            path_y,
            path_x0,
            path_dx,
            lookahead,
            plant,
            progress,
        )
    fields = trace_fields(out_t[:written], out_x[:written], out_aux[:written])
    return VehicleTrace(**fields), out_aux[:written]


def drive_figures(mode: str, aux: np.ndarray, skip: int = 0) -> dict:
    """The drive's figures of a run from :func:`simulate_detailed`'s ``aux`` (samples from
    index ``skip``): the mode ('prescribed_speed' / 'torque'), the rear axle torque as a
    drive force at the rear rolling radius [N] and the axle power (torque x axle spin) [W],
    largest and mean. With the prescribed speed they are what the road took from the axle."""
    a = aux[skip:] if skip < len(aux) else aux
    force = a[:, K.A_DRIVE_F]
    power = a[:, K.A_DRIVE_P]
    if not len(a):
        return {"drive_mode": mode}
    return {
        "drive_mode": mode,
        "drive_force_max_n": float(np.max(force)),
        "drive_force_mean_n": float(np.mean(force)),
        "drive_power_max_w": float(np.max(power)),
        "drive_power_mean_w": float(np.mean(power)),
    }


def _closed_loop(
    controller,
    x,
    mr,
    h,
    n_steps,
    out_every,
    args: KernelArgs,
    tail: KernelTail,
    model,
    road,
    rack,
    spin,
    steer_mode,
    path_y,
    path_x0,
    path_dx,
    lookahead,
    plant,
    progress: Callable[[float], None] | None = None,
) -> int:
    period = float(controller.period_s)
    latency = float(getattr(controller, "latency_s", period))
    if not (np.isfinite(period) and period >= h):
        raise ModelInputError(f"controller.period_s = {period!r}; expected >= the step {h} s")
    if not (np.isfinite(latency) and latency >= 0):
        raise ModelInputError(f"controller.latency_s = {latency!r}; expected >= 0 s")
    n_p = max(1, int(round(period / h)))
    n_l = int(round(latency / h))
    if hasattr(controller, "reset"):
        controller.reset()
    cmd = np.zeros(4)
    pending: deque[tuple[int, np.ndarray]] = deque()
    step = 0
    next_sample = 0
    written = 0
    last = n_steps + 1
    dxd = np.empty(K.N_STATE)
    aux = np.zeros(K.N_AUX)
    u = np.zeros(K.N_INPUT)
    marks = iter(_progress_edges(last)[1:] if progress is not None else [])
    mark = next(marks, None)
    while step < last:
        while mark is not None and step >= mark and progress is not None:
            progress(mark * h)
            mark = next(marks, None)
        if step == next_sample:
            # The commands due at this step act over it, so the sample shows them: its
            # accelerations and MR forces are then the trace's row at this step (only a
            # zero-latency command, computed from this very sample, acts after it is taken).
            while pending and pending[0][0] <= step:
                cmd = pending.popleft()[1]
            t = step * h
            u[0] = (
                K.pure_pursuit_rack(x, model.P, path_y, path_x0, path_dx, lookahead)
                if steer_mode == 1
                else rack[min(step, rack.size - 1)]
            )
            u[1] = spin[min(step, spin.size - 1)]
            u[2:] = cmd
            K.derivatives(
                t,
                x,
                u,
                model.P,
                model.damper_v,
                model.damper_f,
                model.tyre,
                road.z,
                road.s0,
                road.ds,
                mr,
                model.bw_levels,
                model.bw_table,
                dxd,
                aux,
                True,
            )
            c = np.asarray(controller.step(_sample(t, x, aux)), dtype=np.float64).reshape(-1)
            if c.shape != (4,) or not np.all(np.isfinite(c)):
                raise ModelInputError(
                    f"controller.step returned {c!r}; expected 4 finite per-corner commands [FL, FR, RL, RR]"
                )
            pending.append((step + n_l, c.copy()))
            next_sample += n_p
        while pending and pending[0][0] <= step:
            cmd = pending.popleft()[1]
        nxt = min(next_sample, pending[0][0] if pending else last, last)
        written += K.integrate(x, mr, step * h, nxt - step, h, out_every, *args, cmd, *tail, written)
        step = nxt
    if mark is not None and progress is not None:
        progress(last * h)
    return written


#: How often a run with a ``progress`` callback reports the simulated time reached.
PROGRESS_CALLS = 50


def _progress_edges(total_steps: int) -> list[int]:
    """Step indices 0 .. ``total_steps`` cut into :data:`PROGRESS_CALLS` pieces (fewer for a short run)."""
    return sorted({int(round(total_steps * i / PROGRESS_CALLS)) for i in range(PROGRESS_CALLS + 1)})


@dataclass
class BatchArrays:
    """Everything a batched kernel needs for one scenario and B parameter sets."""

    h: float
    n_steps: int
    out_every: int
    m0: ModelArrays
    road: RoadArrays
    rack: np.ndarray
    spin: np.ndarray
    path: PathArrays
    X: np.ndarray  # (B, N_STATE) initial states
    MR: np.ndarray  # (B, 8) MR plant states
    PB: np.ndarray  # (B, N_P) packed parameters
    DFC: np.ndarray  # (B, ...) damper curve forces
    out_t: np.ndarray
    out_x: np.ndarray
    out_aux: np.ndarray

    def traces(self) -> list[VehicleTrace]:
        return [
            VehicleTrace(**trace_fields(self.out_t[b], self.out_x[b], self.out_aux[b])) for b in range(self.X.shape[0])
        ]


def batch_arrays(
    scenario: Scenario, params_list: Sequence[VehicleParams], models: Sequence[ModelArrays], who: str = "simulate_batch"
) -> BatchArrays:
    """Set up the arrays of a batched run (shared by the open- and closed-loop batches).

    All parameter sets must share the integration step, the damper-curve breakpoints and
    the tyre file.
    """
    if len(params_list) == 0:
        raise ModelInputError(f"{who}: params_list is empty; expected >= 1 parameter set")
    h, n_steps, out_every = _grid(scenario, params_list[0])
    for p in params_list[1:]:
        if p.integration.step_s != h:
            raise ModelInputError(f"{who}: all parameter sets must use the same integration.step_s")
    m0 = models[0]
    road = _road_arrays(scenario, m0, params_list[0])
    rack, spin, v0 = _programs(scenario, m0, h, n_steps)
    path = _path_arrays(scenario)
    z0 = 0.5 * (road.z[0, 0] + road.z[1, 0]) if scenario.road is not None else 0.0
    nb = len(models)
    n_out = (n_steps + 1 + out_every - 1) // out_every
    return BatchArrays(
        h=h,
        n_steps=n_steps,
        out_every=out_every,
        m0=m0,
        road=road,
        rack=rack,
        spin=spin,
        path=path,
        X=np.stack([initial_state(m, v0, z0) for m in models]),
        MR=np.zeros((nb, 8)),
        PB=np.ascontiguousarray(np.stack([m.P for m in models])),
        DFC=np.ascontiguousarray(np.stack([m.damper_f for m in models])),
        out_t=np.zeros((nb, n_out)),
        out_x=np.zeros((nb, n_out, K.N_STATE)),
        out_aux=np.zeros((nb, n_out, K.N_AUX)),
    )


def simulate_batch(
    scenario: Scenario, params_list: Sequence[VehicleParams], plant: str = "ideal"
) -> list[VehicleTrace]:
    """Open-loop runs of ``scenario`` for each parameter set, in parallel (numba prange).

    All parameter sets must share the damper-curve breakpoints and the tyre file.
    """
    if len(params_list) == 0:
        raise ModelInputError("simulate_batch: params_list is empty; expected >= 1 parameter set")
    a = batch_arrays(scenario, params_list, [build_model(p, plant=plant) for p in params_list])
    m0, road = a.m0, a.road
    K.integrate_batch(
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
        a.out_t,
        a.out_x,
        a.out_aux,
    )
    return a.traces()
