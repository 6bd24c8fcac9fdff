"""Typed parameters of the damper controller (``/damper_controller`` in config/control.yaml).

The coil's ratings (current limits, resistance, supply, thermal constants) are the MR
damper's, in the vehicle file's ``mr_damper`` group (:class:`baja_control.vehicle.MrDamperLimits`):
the controller is built with them, so they have one source.
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.errors import ConfigError
from baja_control.params import Params, group, param

FAIL_SAFE_MODES: tuple[str, ...] = ("soft", "handling")


@dataclass(frozen=True)
class WatchdogParams(Params):
    """Input checks and the fail-safe current."""

    fail_safe_mode: str = param(
        "soft",
        unit="",
        choices=FAIL_SAFE_MODES,
        source="assumption: 0 A = soft (the 0 A passive force, seed Ch. 5.4 ride mode) or a "
        "fixed 'handling' current (seed Ch. 5.4: constant current for handling)",
    )
    handling_current_a: float = param(
        0.5,
        unit="A",
        lo=0.0,
        hi=2.0,
        source="assumption: a constant current giving about the seed's 20 % passive-equivalent "
        "handling damping (Ch. 5.4); within the 1 A continuous rating",
    )
    stale_timeout_s: float = param(
        0.035,
        unit="s",
        lo=1.0e-4,
        hi=10.0,
        source="assumption: 3 missed 100 Hz demands (seed Ch. 4.4.1) plus margin; must exceed the "
        "control period (checked with period_s): a demand is one period old when the next is due, "
        "plus the sensor-to-demand latency",
    )
    feedback_max_age_s: float = param(
        0.2,
        unit="s",
        lo=0.01,
        hi=10.0,
        source="assumption: the damper driver publishes damper/feedback at 10 Hz or faster; two of its "
        "periods: older feedback no longer limits the coils (the model's limits alone then)",
    )
    max_abs_force_n: float = param(
        1.0e5,
        unit="N",
        lo=1.0,
        hi=1.0e7,
        source=(
            "assumption: plausibility bound, not a capacity: the laws' axial demand legitimately "
            "exceeds the damper's 2.65 kN (seed Ch. 3.1; the current then saturates at I_max) "
            "because the MR installation ratio is small (0.17 rear: a 1.4 kN vertical skyhook "
            "demand is 8.2 kN axial); 8000 N s/m (the highest gain studied, seed Ch. 5.3.2) x 2 "
            "m/s / 0.17 is 94 kN, so a larger demand means a fault upstream"
        ),
    )
    max_abs_velocity_mps: float = param(
        5.0,
        unit="m/s",
        lo=0.01,
        hi=100.0,
        source="assumption: far beyond the 1.005 m/s peak of the seed's damper tests (Ch. 4.2.3.3)",
    )
    zero_demand_n: float = param(
        1.0,
        unit="N",
        lo=0.0,
        hi=1000.0,
        source="seed Ch. 5.2.3: a zero demand switches the current off; demands below this are zero",
    )


@dataclass(frozen=True)
class DamperControllerParams(Params):
    """The ``/damper_controller`` node."""

    period_s: float = param(0.01, unit="s", lo=1.0e-4, hi=1.0, source="seed Ch. 4.4.1: 100 Hz")
    watchdog: WatchdogParams = group(WatchdogParams)

    def validate(self) -> None:
        # The newest demand is one period old when the next one is due, and older by the
        # latency from sample to demand (a few ms on the car, 0 in lockstep). A deadline at or
        # below one period fires before every demand: the controller would never leave the
        # fail-safe. Rule: stale_timeout_s > period_s (and the latency must fit in the rest).
        if not self.watchdog.stale_timeout_s > self.period_s:
            raise ConfigError(
                f"key 'watchdog.stale_timeout_s': value {self.watchdog.stale_timeout_s!r} does not exceed "
                f"period_s = {self.period_s!r}; expected stale_timeout_s > one control period plus the "
                "sample-to-demand latency [s] (a shorter deadline keeps the controller in fail-safe)"
            )
