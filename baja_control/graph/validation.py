"""Plausibility checks of sensor samples before they reach an estimator.

A NaN or an absurd value must never enter the estimator's filters (it would
poison their state for good) nor reach a command; the frame is rejected whole,
counted and reported, and the damper controller's watchdog then applies the
fail-safe current when no new demand arrives.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from baja_control.params import Params, param

if TYPE_CHECKING:
    from baja_control.sensing import SensorFrame


@dataclass(frozen=True)
class SensorLimits(Params):
    max_abs_accel_mps2: float = param(
        300.0,
        unit="m/s^2",
        lo=1.0,
        hi=5000.0,
        source="assumption: ~30 g, beyond the seed's 19-28 m/s^2 RMS wheel levels",
    )
    max_abs_stroke_m: float = param(
        0.2, unit="m", lo=0.001, hi=2.0, source="seed Ch. 3.1: 73 mm MR damper stroke; generous margin"
    )
    max_abs_rack_m: float = param(0.1, unit="m", lo=0.001, hi=1.0, source="assumption: rack travel")
    max_abs_rate_radps: float = param(20.0, unit="rad/s", lo=0.1, hi=200.0, source="assumption: gyro range")
    max_abs_angle_rad: float = param(3.2, unit="rad", lo=0.1, hi=7.0, source="Euler angles within +-pi")


#: The checked channels, in order, and the SensorLimits field that bounds each.
_CHANNELS: tuple[tuple[str, str], ...] = (
    ("body_accel_mps2", "max_abs_accel_mps2"),
    ("wheel_accel_mps2", "max_abs_accel_mps2"),
    ("imu_accel_mps2", "max_abs_accel_mps2"),
    ("damper_pot_m", "max_abs_stroke_m"),
    ("rack_pot_m", "max_abs_rack_m"),
    ("gyro_radps", "max_abs_rate_radps"),
    ("imu_rate_radps", "max_abs_rate_radps"),
    ("imu_euler_rad", "max_abs_angle_rad"),
)


@lru_cache(maxsize=16)
def _bounds(limits: SensorLimits, sizes: tuple[int, ...]) -> np.ndarray:
    """The per-value bound of the concatenated channels (built once per limits and layout)."""
    return np.concatenate([np.full(n, getattr(limits, field)) for n, (_, field) in zip(sizes, _CHANNELS)])


def frame_problem(frame: SensorFrame, limits: SensorLimits) -> str | None:
    """None if every channel is finite and within its limit, else what is wrong.

    One vectorised check on the hot path (every 100 Hz sample); the per-channel
    search for the message runs only when something is wrong.
    """
    values = [np.ravel(np.asarray(getattr(frame, name), dtype=float)) for name, _ in _CHANNELS]
    flat = np.concatenate(values)
    bound = _bounds(limits, tuple(v.size for v in values))
    with np.errstate(invalid="ignore"):
        if bool((np.abs(flat) <= bound).all()):  # False for NaN too
            return None
    for (name, field), arr in zip(_CHANNELS, values):
        limit = getattr(limits, field)
        if not np.all(np.isfinite(arr)):
            return f"channel '{name}': non-finite value {arr.tolist()!r}"
        if np.any(np.abs(arr) > limit):
            return f"channel '{name}': value {arr.tolist()!r} beyond +-{limit}"
    return None  # pragma: no cover - the vectorised check and the search agree
