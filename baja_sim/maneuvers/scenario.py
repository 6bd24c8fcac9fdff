"""What a simulation run is: road, speed program, steering program, duration, output rate.

A :class:`Scenario` holds inputs only (no vehicle parameters): the rear axle spin is
prescribed from ``speed_mps(t)`` (seed Ch. 4.3: "rotational speed input to the rear
wheels"), the steering is either an open-loop rack program ``rack_m(t)`` or a path to
follow with the pure-pursuit driver of :func:`baja_sim.vehicle.kernel.pure_pursuit_rack`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from baja_control.errors import ModelInputError

if TYPE_CHECKING:
    from baja_sim.road.profile import RoadProfile

TimeFunction = Callable[[np.ndarray], np.ndarray]


def constant(value: float) -> TimeFunction:
    """A time program that is ``value`` at every time."""
    return lambda t: np.full(np.shape(t), float(value))


@dataclass(frozen=True)
class Path:
    """Reference path y(X) in odom on a uniform X grid (for the path-following driver)."""

    x0_m: float
    dx_m: float
    y_m: np.ndarray
    lookahead_m: float = 4.0

    def __post_init__(self) -> None:
        y = np.ascontiguousarray(self.y_m, dtype=np.float64)
        if y.ndim != 1 or y.size < 2 or not np.all(np.isfinite(y)):
            raise ModelInputError(f"Path: y_m has shape {y.shape}; expected a finite 1-D array of >= 2 samples")
        if not self.dx_m > 0 or not self.lookahead_m > 0:
            raise ModelInputError(
                f"Path: dx_m = {self.dx_m!r}, lookahead_m = {self.lookahead_m!r}; expected both > 0 [m]"
            )
        object.__setattr__(self, "y_m", y)

    def y_at(self, x_m) -> np.ndarray:
        return np.interp(np.asarray(x_m, float), self.x0_m + self.dx_m * np.arange(self.y_m.size), self.y_m)


@dataclass(frozen=True)
class Course:
    """What a manoeuvre's track looks like, for its path plot: the cones and the reference
    line the car should follow, in odom [m] (x forward, y left, REP-103)."""

    cones_m: tuple[tuple[float, float], ...]
    reference_x_m: np.ndarray
    reference_y_m: np.ndarray
    description: str = ""


@dataclass(frozen=True)
class Scenario:
    """One run's inputs.

    ``road``: a :class:`baja_sim.road.RoadProfile` or None for a flat road; with
    ``envelope_road`` the tyre follows the effective road of the profile's contact model
    (``road.contact``: tandem cam or rigid disc, :mod:`baja_sim.road.contact`), else the
    road itself under the wheel centre.
    ``speed_mps``: prescribed forward speed program [m/s] -> rear axle spin = v / R_eff.
    ``rack_m``: open-loop steering rack program [m], positive left (ignored with ``path``).
    ``path``: reference path for the driver model (slalom, double lane change).
    ``course``: the track as drawn in the path plot (cones, reference line); no input of the run.
    """

    name: str
    duration_s: float
    speed_mps: TimeFunction
    rack_m: TimeFunction = constant(0.0)
    road: RoadProfile | None = None
    path: Path | None = None
    output_rate_hz: float = 1000.0
    seed: int = 0
    envelope_road: bool = True
    description: str = ""
    course: Course | None = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.duration_s) and self.duration_s > 0):
            raise ModelInputError(f"Scenario {self.name!r}: duration_s = {self.duration_s!r}; expected > 0 [s]")
        if not (np.isfinite(self.output_rate_hz) and self.output_rate_hz > 0):
            raise ModelInputError(
                f"Scenario {self.name!r}: output_rate_hz = {self.output_rate_hz!r}; expected > 0 [Hz]"
            )
