"""Runs of the vehicle models as a Python API: one ride, one handling manoeuvre, one quarter
car, a sweep.

The command line, the studies, the seed report, the calibration's validation and the
benchmarks all run through these functions, so a run from Python and the same run from
``baja ride`` / ``baja handling`` / ``baja sweep`` give the same numbers.

- Specs (frozen): :class:`RideSpec` (road, speed, duration, road seed), :class:`HandlingSpec`
  (manoeuvre, speed), :class:`QuarterCarSpec`, :class:`ControlChoice` (law, gain, bias,
  damper mode, estimator), :class:`SweepSpec` (a passive factor x gain grid).
- Parameters from files: :func:`vehicle_file` / :func:`load_vehicle` (``config/vehicle.yaml``
  unless named), :func:`control_file` / :func:`control_settings` (``config/control.yaml``);
  the files are found by :func:`baja_control.params.paths.resolve_config` (source tree or
  installed share) and a missing file is a ConfigError, never a silent default.
- Runs: :func:`run_ride`, :func:`run_handling` -> :class:`RunResult` (summary and trace);
  ``control=None`` is the passive car (no controller, MR dampers off);
  :func:`run_quarter_car`; :func:`run_sweep` -> one record per grid point.

Memory: every run's arrays are allocated up front, so each run checks first that they fit the
memory budget (:mod:`baja_sim.budget`): :func:`ride_memory` / :func:`quarter_car_memory` derive
the bytes per second from the arrays the model allocates, and a duration beyond the budget is
a ConfigError with the figures, before anything is allocated.

Units: speeds [km/h] as the seed states them (the quarter car's spec [m/s], its summary [km/h]), durations [s], gains
[N s/m], c_fac and bias dimensionless 0..1.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from baja_control.errors import ConfigError
from baja_control.names import DAMPER_MODES, ESTIMATORS, SWEEP_LAWS, SWEEP_TESTS, Law
from baja_control.names import Scenario as ScenarioName
from baja_sim.studies.grid import SweepPoint

if TYPE_CHECKING:
    import os
    from collections.abc import Callable

    from baja_control.control.params import LawParams
    from baja_sim.closed_loop import ClosedLoopController, ClosedLoopSettings
    from baja_sim.maneuvers.scenario import Scenario
    from baja_sim.quarter_car import QuarterCarParams
    from baja_sim.state import VehicleTrace
    from baja_sim.vehicle_params import VehicleParams

#: Tests a sweep can run: the ride, or one of the handling manoeuvres.
TESTS = SWEEP_TESTS
#: Laws a sweep can run (a gain axis makes sense for them).
SWEEP_CONTROLS = SWEEP_LAWS


# ----------------------------------------------------------------------------- specs


@dataclass(frozen=True)
class RideSpec:
    """A straight run over a road at constant speed, the steering fixed.

    ``road``: a road spec as :func:`baja_sim.road.road_from_spec` reads it
    (``belgian_block[:psd|stones|mirror][,tandem_cam|rigid_disc]``, ``iso8608:C``, ``bump``, ``flat``);
    ``speed_kmh`` [km/h] (the seed drove 23-26); ``duration_s`` [s]; ``seed``: random road
    seed (ISO 8608 synthesis, Belgian block continuation).
    """

    road: str = "belgian_block"
    speed_kmh: float = 25.0
    duration_s: float = 20.0
    seed: int = 0

    def scenario(self) -> Scenario:
        from baja_sim.maneuvers import ride

        return ride(self.road, self.speed_kmh, self.duration_s, seed=self.seed)


@dataclass(frozen=True)
class HandlingSpec:
    """A handling manoeuvre (``single_lane_change``, ``slalom``, ``double_lane_change``).

    ``speed_kmh`` [km/h]; None: the manoeuvre's own (25 km/h; the slalom: 27 rad/s at the
    rear wheels, as the seed).
    """

    maneuver: str = "single_lane_change"
    speed_kmh: float | None = None

    def scenario(self) -> Scenario:
        from baja_sim.maneuvers import handling

        return handling(self.maneuver, self.speed_kmh)


@dataclass(frozen=True)
class QuarterCarSpec:
    """The 2-DOF quarter car over a road track: ``road`` spec (a contact option is ignored:
    point follower), ``speed_mps`` [m/s], ``duration_s`` [s], random road ``seed``."""

    road: str = "iso8608:C"
    speed_mps: float = 20.0
    duration_s: float = 200.0
    seed: int = 0


@dataclass(frozen=True)
class ControlChoice:
    """What the semi-active control runs; everything else comes from the control file.

    ``law``: passive, skyhook, groundhook, hybrid, skyhook_2state, groundhook_2state or
    decision; ``gain_nspm`` G [N s/m] (None: the file's; handling runs take the file's
    handling gain); ``bias`` a of eq. 8, 0..1 (1 = skyhook; None: the file's); ``damper``:
    ``ideal`` (demanded MR forces delivered) or ``model`` (Bouc-Wen plant, polynomial
    inverse, seed Ch. 5.2.3); ``estimator``: ``truth`` (true states) or ``sensors`` (the
    emulated Table 4-2 sensors and the estimator).
    """

    law: str
    gain_nspm: float | None = None
    bias: float | None = None
    damper: str = "ideal"
    estimator: str = "sensors"


@dataclass(frozen=True)
class SweepSpec:
    """A passive factor x gain grid of one test and one law.

    ``test``: ``ride`` (run as :class:`RideSpec` of ``road``, ``speed_kmh`` (None: 25 km/h),
    ``duration_s``, ``seed``) or a handling manoeuvre (:class:`HandlingSpec` at
    ``speed_kmh``); ``control``: one of :data:`SWEEP_CONTROLS`; ``gains`` [N s/m] and
    ``c_facs`` (0..1) the axes; ``bias`` None: the control file's; ``config`` /
    ``control_config``: the vehicle and control files as named (None: the defaults);
    ``vehicle_overlays``: vehicle files laid over ``config`` in order (later wins).
    """

    test: str
    control: str
    gains: tuple[float, ...]
    c_facs: tuple[float, ...]
    bias: float | None = None
    damper: str = "ideal"
    estimator: str = "truth"
    road: str = "belgian_block"
    speed_kmh: float | None = None
    duration_s: float = 20.0
    seed: int = 0
    config: str | None = None
    control_config: str | None = None
    vehicle_overlays: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.test not in TESTS:
            raise ConfigError(f"sweep: test = {self.test!r}; expected one of {list(TESTS)}")
        if self.control not in SWEEP_CONTROLS:
            raise ConfigError(f"sweep: control = {self.control!r}; expected one of {list(SWEEP_CONTROLS)}")
        if self.damper not in DAMPER_MODES:
            raise ConfigError(f"sweep: damper = {self.damper!r}; expected one of {list(DAMPER_MODES)}")
        if self.estimator not in ESTIMATORS:
            raise ConfigError(f"sweep: estimator = {self.estimator!r}; expected one of {list(ESTIMATORS)}")
        for c in self.c_facs:
            if not 0.0 <= c <= 1.0:
                raise ConfigError(f"sweep: c_fac {c!r}; expected 0 <= c_fac <= 1")
        for g in self.gains:
            if not g >= 0.0:
                raise ConfigError(f"sweep: gain {g!r}; expected >= 0 N s/m")
        if self.bias is not None and not 0.0 <= self.bias <= 1.0:
            raise ConfigError(f"sweep: bias {self.bias!r}; expected 0 <= a <= 1")

    @property
    def handling(self) -> bool:
        return self.test != ScenarioName.RIDE

    def ride_spec(self) -> RideSpec:
        return RideSpec(self.road, 25.0 if self.speed_kmh is None else self.speed_kmh, self.duration_s, self.seed)

    def handling_spec(self) -> HandlingSpec:
        return HandlingSpec(self.test, self.speed_kmh)

    def scenario(self) -> Scenario:
        return self.handling_spec().scenario() if self.handling else self.ride_spec().scenario()

    def choice(self, point: SweepPoint) -> ControlChoice:
        """The control of ``point`` (its law, gain, bias, damper mode and estimator)."""
        return ControlChoice(point.control, point.gain, point.bias, point.damper, point.estimator)

    def points(self) -> list[SweepPoint]:
        """The grid, c_fac outer and gain inner; the bias is the spec's or the control file's."""
        bias = self.bias
        if bias is None:
            choice = ControlChoice(self.control, 0.0, None, self.damper, self.estimator)
            bias = control_settings(choice, self.handling, self.control_config).control.law.bias
        return [
            SweepPoint(self.test, self.control, float(g), float(c), float(bias), self.damper, self.estimator)
            for c in self.c_facs
            for g in self.gains
        ]

    def scenario_key(self) -> dict[str, Any]:
        """The settings shared by every point (a changed one is a different sweep)."""
        from baja_sim.road.spec import canonical_road_spec

        # the road with its defaults spelled out: a changed default is a different scenario
        key: dict[str, Any] = {
            "road": canonical_road_spec(self.road),
            "speed_kmh": self.speed_kmh,
            "duration_s": self.duration_s,
            "seed": self.seed,
            "config": self.config,
            "control_config": self.control_config,
        }
        if self.vehicle_overlays:  # absent without overlays: a sweep written before they existed resumes
            key["vehicle_overlays"] = list(self.vehicle_overlays)
        return key

    def vehicle(self, c_fac: float | None = None) -> VehicleParams:
        """The car of every point (:func:`load_vehicle` of ``config`` and ``vehicle_overlays``)."""
        return load_vehicle(self.config, c_fac=c_fac, overlays=self.vehicle_overlays)


# ----------------------------------------------------------------------------- memory

#: Trace samples per second of the 12-DOF runs (``Scenario.output_rate_hz``) [Hz].
TRACE_RATE_HZ = 1000.0
#: Bytes of one road sample (left and right track heights, float64) [B]; the roads are sampled
#: every 0.01 m (the bump every 0.005 m: :data:`ROAD_DS_M` is the finer).
ROAD_SAMPLE_BYTES = 16
ROAD_DS_M = 0.005
#: The run's working copies beyond the arrays counted (the summary's weighted signals and
#: FFTs, the road synthesis): measured peak RSS growth per simulated second on this model
#: (``/usr/bin/time -f %M baja ride --duration-s 200`` and ``400``: 1.24 MB/s against 0.99 MB/s
#: counted; ``baja quarter-car --duration-s 600`` and ``2000``: 0.41 MB/s against 0.14 MB/s
#: counted), rounded up.
RIDE_WORKING_FACTOR = 1.5
QUARTER_CAR_WORKING_FACTOR = 3.5
#: float64 arrays of the quarter car per integration step: t, s, road height and velocity,
#: the six outputs and the force command.
QUARTER_CAR_ARRAYS_PER_STEP = 11
#: Typical durations quoted beside a refusal [s].
RIDE_REFERENCE_S = 20.0
#: Bytes one sweep record (a grid point's settings and figures, a dict of ~60 floats and
#: lists) takes in memory, rounded up; the grid's records are all held at once.
SWEEP_RECORD_BYTES = 8000
QUARTER_CAR_REFERENCE_S = 200.0


def _duration(what: str, duration_s: float) -> None:
    if not (isinstance(duration_s, (int, float)) and np.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f"{what}: duration_s = {duration_s!r}; expected a finite duration > 0 s")


def ride_bytes_per_s(speed_mps: float, step_s: float) -> float:
    """Bytes a 12-DOF run allocates per simulated second [B/s]: the trace (time, the 23 states
    and 96 auxiliary outputs, float64, at :data:`TRACE_RATE_HZ`), the steering and speed
    programs (4 float64 per integration step of ``step_s``) and the road (``speed_mps`` x
    :data:`ROAD_SAMPLE_BYTES` per :data:`ROAD_DS_M`), times :data:`RIDE_WORKING_FACTOR`."""
    from baja_sim.vehicle import kernel as K

    trace = TRACE_RATE_HZ * 8 * (1 + K.N_STATE + K.N_AUX)
    programs = 4 * 8 / step_s
    road = abs(speed_mps) / ROAD_DS_M * ROAD_SAMPLE_BYTES
    return (trace + programs + road) * RIDE_WORKING_FACTOR


def ride_memory(spec: RideSpec, vehicle: VehicleParams, runs: int = 1) -> float:
    """Bytes ``runs`` rides of ``spec`` need at once; ConfigError beyond the memory budget."""
    from baja_sim.budget import require_fits

    _duration("ride", spec.duration_s)
    per_s = runs * ride_bytes_per_s(spec.speed_kmh / 3.6, vehicle.integration.step_s)
    return require_fits("ride", "duration_s", spec.duration_s, "s", per_s, reference=RIDE_REFERENCE_S)


def quarter_car_memory(spec: QuarterCarSpec, params: QuarterCarParams) -> float:
    """Bytes the quarter car run of ``spec`` needs (:data:`QUARTER_CAR_ARRAYS_PER_STEP` float64
    per step and the road, times :data:`QUARTER_CAR_WORKING_FACTOR`); ConfigError beyond the budget."""
    from baja_sim.budget import require_fits

    _duration("quarter car", spec.duration_s)
    per_s = QUARTER_CAR_WORKING_FACTOR * (
        QUARTER_CAR_ARRAYS_PER_STEP * 8 / params.step_s + abs(spec.speed_mps) / ROAD_DS_M * ROAD_SAMPLE_BYTES
    )
    return require_fits("quarter car", "duration_s", spec.duration_s, "s", per_s, reference=QUARTER_CAR_REFERENCE_S)


# ----------------------------------------------------------------------------- parameters


def vehicle_file(name: str | os.PathLike[str] | None = None, key: str = "vehicle file") -> Path:
    """The vehicle parameter file: ``name`` as given or on the config search path, else
    ``vehicle.yaml`` of the configuration directory; ConfigError (naming ``key``) if absent."""
    from baja_control.params.paths import resolve_config

    return resolve_config(name or "vehicle.yaml", key=key)


def control_file(name: str | os.PathLike[str] | None = None, key: str = "control file") -> Path:
    """The control parameter file (``control.yaml`` unless named), found as :func:`vehicle_file`."""
    from baja_control.params.paths import resolve_config

    return resolve_config(name or "control.yaml", key=key)


def with_c_fac(params: VehicleParams, c_fac: float, key: str = "c_fac") -> VehicleParams:
    """``params`` with the passive damping factor ``c_fac`` (0..1, seed Ch. 5.1)."""
    if not (0.0 <= c_fac <= 1.0):
        raise ConfigError(f"{key}: value {c_fac!r} is out of range; expected 0 <= c_fac <= 1")
    return replace(params, passive_damper=replace(params.passive_damper, c_fac=float(c_fac)))


def vehicle_files(
    path: str | os.PathLike[str] | None = None,
    overlays: Sequence[str | os.PathLike[str]] = (),
    key: str = "--vehicle",
) -> list[Path]:
    """The vehicle files a run reads, in merge order: the base (:func:`vehicle_file` of
    ``path``), then each overlay (a full vehicle file or a fragment such as ``baja identify``
    / ``baja calibrate`` write); ConfigError naming ``key`` for an overlay that cannot be
    found or has no ``vehicle_simulator`` section (it would otherwise change nothing)."""
    from baja_control.params import node_section, read_yaml

    files = [vehicle_file(path)]
    for name in overlays:
        f = vehicle_file(name, key=key)
        try:
            node_section(read_yaml(f) or {}, VEHICLE_NODE, str(f))
        except ConfigError as exc:
            raise ConfigError(f"{key}: {exc}; expected a vehicle parameter file or fragment") from None
        files.append(f)
    return files


#: The node whose section of a parameter file holds the vehicle.
VEHICLE_NODE = "vehicle_simulator"


def load_vehicle(
    path: str | os.PathLike[str] | None = None,
    c_fac: float | None = None,
    overlays: Sequence[str | os.PathLike[str]] = (),
) -> VehicleParams:
    """The plant's parameters from the vehicle file (:func:`vehicle_file` of ``path``) with
    ``overlays`` laid over it in order (later files win, as ROS's repeated ``--params-file``),
    and ``c_fac`` applied when given."""
    from baja_control.params import load_params, load_params_files
    from baja_sim.vehicle_params import VehicleParams

    files = vehicle_files(path, overlays)
    if len(files) == 1:
        params = load_params(files[0], VehicleParams, VEHICLE_NODE)
    else:
        params = load_params_files(files, VehicleParams, VEHICLE_NODE)
    return params if c_fac is None else with_c_fac(params, c_fac)


def law_params(choice: ControlChoice, base: LawParams | None = None) -> LawParams:
    """``base`` (default: the declared defaults) with the choice's law, gain and bias (validated)."""
    from baja_control.control.params import LawParams

    law = base or LawParams()
    changes: dict[str, Any] = {"law": choice.law}
    if choice.gain_nspm is not None:
        changes["gain_nspm"] = float(choice.gain_nspm)
    if choice.bias is not None:
        changes["bias"] = float(choice.bias)
    return law.replace(**changes)


def control_settings(
    choice: ControlChoice, handling: bool = False, path: str | os.PathLike[str] | None = None
) -> ClosedLoopSettings:
    """The closed loop's settings: the control file (:func:`control_file` of ``path``) with
    ``choice`` applied. ``handling``: the settings of a handling run (the file's handling
    gain unless ``choice`` names one; the laws condition on the damper's own velocity,
    seed eq. 60; ``decision`` takes the choice's gain as its handling gain)."""
    from baja_control.control.params import SystemControllerParams
    from baja_control.damper_controller.params import DamperControllerParams
    from baja_control.params import load_params
    from baja_sim.closed_loop import ClosedLoopSettings
    from baja_sim.sensors.params import SensorParams

    f = control_file(path)
    control = load_params(f, SystemControllerParams, "system_controller")
    damper = load_params(f, DamperControllerParams, "damper_controller")
    sensors = load_params(f, SensorParams, "sensor_emulator")
    law = law_params(choice, control.law)
    if handling and choice.gain_nspm is None and choice.law in SWEEP_LAWS:
        law = law.replace(gain_nspm=control.decision.handling_gain_nspm)
    if handling:
        law = law.replace(use_damper_velocity=True)
    if choice.law == Law.DECISION and choice.gain_nspm is not None:
        control = control.replace(decision=control.decision.replace(handling_gain_nspm=float(choice.gain_nspm)))
    control = control.replace(law=law)
    return ClosedLoopSettings(
        control=control, damper=damper, sensors=sensors, damper_mode=choice.damper, estimator=choice.estimator
    )


# ----------------------------------------------------------------------------- single runs


@dataclass(frozen=True)
class RunResult:
    """A run's ``summary`` (the figures ``baja ride|handling --json`` prints: SI units as the
    key names say) and its ``trace`` (:class:`baja_sim.state.VehicleTrace`, 1 kHz)."""

    summary: dict[str, Any]
    trace: VehicleTrace


def closed_loop_controller(
    control: ClosedLoopSettings | None, vehicle: VehicleParams
) -> tuple[ClosedLoopController | None, str]:
    """(controller hook, plant name) for :func:`baja_sim.vehicle.simulate`; (None, 'ideal')
    for the passive car."""
    if control is None:
        return None, "ideal"
    from baja_control.damper import seed_polynomial_model
    from baja_control.names import PLANT_OF_DAMPER
    from baja_sim.closed_loop import ClosedLoopController
    from baja_sim.vehicle.model import build_model

    plant = PLANT_OF_DAMPER[control.damper_mode]
    return ClosedLoopController(control, build_model(vehicle, plant=plant), vehicle, seed_polynomial_model()), plant


def law_summary(law: LawParams) -> dict[str, Any]:
    """The law's figures a controlled run reports: law, gain [N s/m], bias."""
    return {"control": law.law, "gain_nspm": law.gain_nspm, "bias": law.bias}


def control_summary(controller: ClosedLoopController | None) -> dict[str, Any]:
    """The control figures of a 12-DOF run: :func:`law_summary`, the damper mode, estimator,
    ``mean_current_a`` (4) [A], ``saturation_pct`` (4) [%], ``mode_switches`` and
    ``watchdog_events``. Empty without a controller."""
    if controller is None:
        return {}
    return {
        **law_summary(controller.settings.control.law),
        "damper": controller.settings.damper_mode,
        "estimator": controller.settings.estimator,
        "mean_current_a": [float(x) for x in controller.damper.mean_current_a],
        "saturation_pct": [float(x) for x in controller.damper.saturation_pct],
        "mode_switches": int(controller.system.mode_switches),
        "watchdog_events": int(controller.damper.watchdog.counters.events),
    }


def ride_summary(spec: RideSpec, vehicle: VehicleParams, trace: VehicleTrace) -> dict[str, Any]:
    """The ride figures of ``trace`` (BS 6841 / ISO 2631, wheel and contact figures) with the
    spec's road and speed and the car's c_fac."""
    from baja_sim.evaluation import ride_summary as figures

    return {
        "road": spec.road,
        "speed_kmh": spec.speed_kmh,
        "c_fac": vehicle.passive_damper.c_fac,
        **figures(trace, bump_stop_onset_m=vehicle.spring.bump_stop_onset_m),
    }


def handling_summary(
    spec: HandlingSpec, vehicle: VehicleParams, scenario: Scenario, trace: VehicleTrace
) -> dict[str, Any]:
    """The handling figures of ``trace`` and, for a path-following manoeuvre,
    ``path_error_max_m`` [m] (largest lateral distance from the path)."""
    from baja_sim.evaluation import handling_summary as figures

    out = {"maneuver": spec.maneuver, "c_fac": vehicle.passive_damper.c_fac, **figures(trace)}
    if scenario.path is not None:
        err = trace.position_m[:, 1] - scenario.path.y_at(trace.position_m[:, 0])
        out["path_error_max_m"] = float(np.max(np.abs(err)))
    return out


def run_ride(
    spec: RideSpec,
    vehicle: VehicleParams,
    control: ClosedLoopSettings | None = None,
    progress: Callable[[float], None] | None = None,
) -> RunResult:
    """Drive ``spec`` with ``vehicle``; ``control`` None: the passive car (no controller).
    ``progress(t_s)``: the simulated time reached [s], a few dozen times over the run."""
    from baja_sim.vehicle.runner import drive_figures, simulate_detailed

    ride_memory(spec, vehicle)
    controller, plant = closed_loop_controller(control, vehicle)
    trace, aux = simulate_detailed(spec.scenario(), vehicle, controller=controller, plant=plant, progress=progress)
    drive = drive_figures(vehicle.drive.mode, aux)
    return RunResult({**ride_summary(spec, vehicle, trace), **drive, **control_summary(controller)}, trace)


def run_handling(spec: HandlingSpec, vehicle: VehicleParams, control: ClosedLoopSettings | None = None) -> RunResult:
    """Drive the manoeuvre ``spec``; ``control`` as :func:`run_ride` (build it with
    ``control_settings(choice, handling=True)`` for the handling conditions)."""
    from baja_sim.vehicle.runner import drive_figures, simulate_detailed

    controller, plant = closed_loop_controller(control, vehicle)
    scenario = spec.scenario()
    trace, aux = simulate_detailed(scenario, vehicle, controller=controller, plant=plant)
    drive = drive_figures(vehicle.drive.mode, aux)
    summary = {**handling_summary(spec, vehicle, scenario, trace), **drive, **control_summary(controller)}
    return RunResult(summary, trace)


@dataclass(frozen=True)
class QuarterCarResult:
    """The quarter car's ``summary`` and its time histories (``result``)."""

    summary: dict[str, Any]
    result: Any


def run_quarter_car(
    spec: QuarterCarSpec, params: QuarterCarParams, control: ControlChoice | None = None
) -> QuarterCarResult:
    """The quarter car over ``spec``'s road; ``control``: a law on true states with ideal force
    (the declared law defaults with the choice applied; its damper and estimator are not used)."""
    from baja_sim.closed_loop.quarter_car import QuarterCarController
    from baja_sim.evaluation import quarter_car_summary
    from baja_sim.quarter_car import simulate_quarter_car
    from baja_sim.road import road_from_spec

    quarter_car_memory(spec, params)
    law = None if control is None else law_params(control)
    controller = None if law is None else QuarterCarController(law, passive_damping_nspm=params.damping_nspm)
    road = road_from_spec(spec.road, spec.speed_mps * spec.duration_s + 10.0, seed=spec.seed)
    res = simulate_quarter_car(params, road.z_left_m, road.ds_m, spec.speed_mps, spec.duration_s, controller)
    summary = {
        "road": spec.road,
        "speed_kmh": spec.speed_mps * 3.6,
        **quarter_car_summary(res),
        **({} if law is None else law_summary(law)),
    }
    return QuarterCarResult(summary, res)


# ----------------------------------------------------------------------------- sweeps


def run_sweep(spec: SweepSpec, out_dir: str | os.PathLike[str] | None = None, **options: Any) -> list[dict[str, Any]]:
    """One record per grid point (the point's settings and every figure of the single run).

    ``out_dir`` None: computed in memory (:func:`baja_sim.studies.sweep.evaluate_points`);
    else resumable into that directory (:func:`baja_sim.studies.runner.run_sweep`, which
    takes ``options``: executor, batch_size, workers, scheduler, progress, force).
    """
    from baja_sim.budget import require_fits

    require_fits("sweep", "grid", len(spec.gains) * len(spec.c_facs), "points", SWEEP_RECORD_BYTES, reference=25)
    if not spec.handling:  # a batch of points runs at once (the runner's batch_size, 16 by default)
        ride_memory(spec.ride_spec(), spec.vehicle(), runs=int(options.get("batch_size") or 16))
    if out_dir is None:
        if options:
            raise ConfigError(f"run_sweep: options {sorted(options)} need out_dir; expected none without it")
        from baja_sim.studies.sweep import evaluate_points

        return evaluate_points(spec, spec.points())
    from baja_sim.studies import runner

    return runner.run_sweep(spec, out_dir, **options)
