"""Typed parameters of the system controller (laws, MR share, decision strategy).

Gains are in N s/m on the VERTICAL corner axis (as the seed states them,
Ch. 5.2-5.3); the MR share is converted to the inclined damper axis afterwards
(eq. 59). These classes form the ``/system_controller`` section of
``config/control.yaml`` (together with the estimator group).
"""

from __future__ import annotations

from dataclasses import dataclass

from baja_control.errors import ConfigError
from baja_control.names import LAWS
from baja_control.params import Params, group, param


@dataclass(frozen=True)
class LawParams(Params):
    """One continuous or on/off law, as used in ride mode or by a fixed setting."""

    law: str = param("skyhook", unit="", choices=LAWS, source="seed Ch. 2.4.1 (eq. 1-8), Ch. 5.4 (decision strategy)")
    gain_nspm: float = param(
        1200.0,
        unit="N s/m",
        lo=0.0,
        hi=1.0e5,
        source="seed Ch. 5.2.2.1: skyhook G = 1200 N s/m at c_fac = 0 is the ride optimum",
    )
    bias: float = param(1.0, unit="1", lo=0.0, hi=1.0, source="seed eq. 8: a = 1 pure skyhook, a = 0 pure groundhook")
    use_damper_velocity: bool = param(
        False,
        unit="",
        source="seed eq. 60: conditions on the damper's own relative velocity "
        "(used by the seed for handling); eq. 7 uses the vertical relative velocity",
    )
    on_damping_nspm: float = param(
        3000.0,
        unit="N s/m",
        lo=0.0,
        hi=1.0e5,
        source="assumption: 2-state high damping, about the seed's RD-8041-1 force range "
        "(1.7 kN) over 0.5 m/s (Ch. 3.1); seed Ch. 2.4.1.3 gives no value",
    )
    off_damping_nspm: float = param(
        0.0, unit="N s/m", lo=0.0, hi=1.0e5, source="assumption: 2-state low damping = MR off (0 A), seed Ch. 2.4.1.3"
    )

    def validate(self) -> None:
        if self.off_damping_nspm > self.on_damping_nspm:
            raise ConfigError(
                f"key 'off_damping_nspm': value {self.off_damping_nspm!r} exceeds "
                f"on_damping_nspm = {self.on_damping_nspm!r}; expected off <= on [N s/m]"
            )


@dataclass(frozen=True)
class DecisionParams(Params):
    """Ride/handling decision strategy (seed Ch. 5.4, Table 5-1 last row).

    Handling is entered when ANY normalised indicator exceeds 1 (its ``*_on``
    threshold) and left when ALL are below their ``*_off`` thresholds for
    ``exit_hold_s``. Two switches are at least ``min_dwell_s`` apart, which
    bounds the switching rate to 1/min_dwell_s.
    """

    ride_gain_nspm: float = param(
        0.0,
        unit="N s/m",
        lo=0.0,
        hi=1.0e5,
        source="seed Ch. 5.4: ride mode with MR dampers 'off' (7.5 % passive); a low skyhook gain is allowed",
    )
    handling_gain_nspm: float = param(
        4000.0, unit="N s/m", lo=0.0, hi=1.0e5, source="seed Ch. 5.3.2: handling gains studied 4000 and 8000 N s/m"
    )
    handling_uses_damper_velocity: bool = param(
        True, unit="", source="seed eq. 60 (handling variant of the conditions)"
    )
    lateral_accel_on_mps2: float = param(
        4.0,
        unit="m/s^2",
        lo=0.0,
        hi=50.0,
        source="assumption: about 0.4 g; the seed's lane change reaches 0.91 g "
        "(Ch. 5.3.2), the Belgian paving run stays straight",
    )
    lateral_accel_off_mps2: float = param(
        2.5, unit="m/s^2", lo=0.0, hi=50.0, source="assumption: hysteresis, about 60 % of the on threshold"
    )
    yaw_rate_on_radps: float = param(
        0.35,
        unit="rad/s",
        lo=0.0,
        hi=10.0,
        source="assumption: 20 deg/s; the seed's lane change reaches 62 deg/s (Ch. 5.3.2)",
    )
    yaw_rate_off_radps: float = param(0.2, unit="rad/s", lo=0.0, hi=10.0, source="assumption: hysteresis")
    rack_rate_on_mps: float = param(
        0.05,
        unit="m/s",
        lo=0.0,
        hi=5.0,
        source="assumption: the seed's lane change rack input (20 mm, 1.8 s period) "
        "peaks at 0.070 m/s (Ch. 5.3.2); a steering rate anticipates a_y and yaw",
    )
    rack_rate_off_mps: float = param(0.02, unit="m/s", lo=0.0, hi=5.0, source="assumption: hysteresis")
    indicator_cutoff_hz: float = param(
        2.0,
        unit="Hz",
        lo=0.05,
        hi=50.0,
        source="assumption: low-pass of the indicators so road noise (>> 2 Hz on the "
        "Belgian paving) does not trigger handling; manoeuvres are below 1 Hz",
    )
    exit_hold_s: float = param(
        0.5, unit="s", lo=0.0, hi=60.0, source="assumption: stay in handling this long after the indicators settle"
    )
    min_dwell_s: float = param(
        0.5, unit="s", lo=0.0, hi=60.0, source="assumption: bounds the switching rate to 2 switches/s"
    )

    def validate(self) -> None:
        for name in ("lateral_accel", "yaw_rate", "rack_rate"):
            on, off = getattr(self, f"{name}_on" + _UNIT[name]), getattr(self, f"{name}_off" + _UNIT[name])
            if off > on:
                raise ConfigError(
                    f"key '{name}_off{_UNIT[name]}': value {off!r} exceeds {name}_on{_UNIT[name]} = {on!r}; "
                    "expected off <= on (hysteresis)"
                )


_UNIT = {"lateral_accel": "_mps2", "yaw_rate": "_radps", "rack_rate": "_mps"}


@dataclass(frozen=True)
class MrShareParams(Params):
    """How the controller splits a demand between passive damper and MR damper (eq. 59).

    The passive damper the controller subtracts (its curve and c_fac) is the vehicle's
    (``passive_damper`` in config/vehicle.yaml), so controller and plant never disagree.
    """

    subtract_passive: bool = param(True, unit="", source="seed eq. 59: F_MR,z = F_SA,z - F_d,z, floored at 0")
    dissipative_only: bool = param(
        True,
        unit="",
        source="seed Ch. 5.3.2: an MR damper cannot deliver an active force; a share whose "
        "sign opposes the (estimated) damper velocity is set to 0",
    )


@dataclass(frozen=True)
class EstimatorParams(Params):
    """State estimator filters (baja_control.estimation)."""

    body_velocity_highpass_hz: float = param(
        0.2,
        unit="Hz",
        lo=0.001,
        hi=10.0,
        source="assumption: corner of the 2nd-order high-pass around the integration, well "
        "below the body modes (1-3 Hz; phase lead 15 deg at 1.5 Hz); removes bias and tilt",
    )
    wheel_crossover_hz: float = param(
        2.0,
        unit="Hz",
        lo=0.01,
        hi=20.0,
        source="assumption: complementary filter crossover between the integrated wheel "
        "accelerometer (above) and body velocity minus string-pot relative velocity "
        "(below); wheel hop is near 10 Hz, and a 0.1 m/s^2 bias costs only 8 mm/s",
    )
    derivative_cutoff_hz: float = param(
        20.0,
        unit="Hz",
        lo=0.5,
        hi=1000.0,
        source="seed Ch. 4.4.1: measured data low-pass filtered at 20 Hz; at or above "
        "half the sample rate the derivative is not filtered again",
    )
    delay_compensation_s: float = param(
        0.011,
        unit="s",
        lo=0.0,
        hi=0.1,
        source="the 20 Hz 2nd-order Butterworth's low-frequency group delay sqrt(2)/(2 pi 20 Hz) "
        "= 11 ms (seed Ch. 4.4.1 filter), compensated by extrapolating with the "
        "measured accelerations; 0 = off",
    )
    gravity_mps2: float = param(9.80665, unit="m/s^2", lo=9.0, hi=10.5, source="standard gravity")


@dataclass(frozen=True)
class SystemControllerParams(Params):
    """The ``/system_controller`` node: estimator, law, MR share, decision."""

    period_s: float = param(0.01, unit="s", lo=1.0e-4, hi=1.0, source="seed Ch. 4.4.1: 100 Hz sampling")
    law: LawParams = group(LawParams)
    share: MrShareParams = group(MrShareParams)
    decision: DecisionParams = group(DecisionParams)
    estimator: EstimatorParams = group(EstimatorParams)
