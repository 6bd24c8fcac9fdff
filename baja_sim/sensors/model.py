"""Sensor emulation: Table 4-2 channels at 100 Hz from the simulator's true state.

Channels (seed Ch. 4.4.1, Table 4-2):

- ``body_accel_mps2`` (3, 3): accelerometers at front-middle, rear-left,
  rear-middle, axes X/Y/Z of base_link, SPECIFIC force (a stationary level car
  reads +g on Z): ``f = a_cg + alpha x r + omega x (omega x r) + R^T (0, 0, g)``;
- ``wheel_accel_mps2`` (4,): wheel vertical accelerometers, specific force
  ``a_wheel,z + g`` (world vertical; the upright's tilt is neglected);
- ``damper_pot_m`` (4,): string pots at the MR dampers, stroke, extension positive;
- ``rack_pot_m`` (): steering-rack string pot, positive left;
- ``gyro_radps`` (3,): roll, pitch, yaw rate (roof);
- ``imu_euler_rad`` (3,), ``imu_rate_radps`` (3,), ``imu_accel_mps2`` (3,):
  the IMU (accelerations as specific force at the IMU location);
- ``vbox_speed_mps`` (): the VBox, speed over ground: the horizontal (world x-y) part
  of the CoM velocity, ``|(R v_body)_xy|`` (the VBox sits at the body middle, taken at
  the CoM: the rotational part omega x r is neglected);
- ``cvt_secondary_speed_radps`` (): the optical sensor at the CVT secondary, rear axle
  spin (mean of RL, RR: no differential, both turn together) x ``cvt_speed.reduction_ratio``.
  The true state's ``velocity_body_mps`` and ``wheel_spin_radps`` are optional: without
  them both speed channels read NaN (not measured).

Each channel: the truth passes the seed's 20 Hz low-pass (Butterworth,
streaming, started at steady state) at the INPUT rate -- feed the simulator's
fine samples (e.g. 1 kHz) so the filter acts as the analog anti-alias filter
before sampling; every ``input_rate / sample_rate``-th input is sampled, and
the sample gets bias (drawn once per channel) + white noise (``noise_std`` is
the rms noise of the sampled output), quantisation and a latency of whole
output samples. Deterministic for a given ``SensorParams.seed``. Pure:
``step(sample)`` takes one true-state sample (the ``VehicleTrace.sample``
keys), no clock is read.
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import Any

import numpy as np
import numpy.typing as npt

from baja_control.errors import DataError
from baja_control.sensing import SensorFrame
from baja_sim.sensors.geometry import SensorGeometry
from baja_sim.sensors.params import SensorParams
from baja_sim.vehicle_params import GRAVITY_MPS2

#: Channel groups in the flat channel vector: (parameter group, SensorFrame field, shape).
CHANNEL_LAYOUT: tuple[tuple[str, str, tuple[int, ...]], ...] = (
    ("body_accel", "body_accel_mps2", (3, 3)),
    ("wheel_accel", "wheel_accel_mps2", (4,)),
    ("string_pot", "damper_pot_m", (4,)),
    ("rack_pot", "rack_pot_m", ()),
    ("gyro", "gyro_radps", (3,)),
    ("imu_angle", "imu_euler_rad", (3,)),
    ("imu_rate", "imu_rate_radps", (3,)),
    ("imu_accel", "imu_accel_mps2", (3,)),
    ("vbox", "vbox_speed_mps", ()),
    ("cvt_speed", "cvt_secondary_speed_radps", ()),
)
#: Groups whose noise and bias come from a second random stream (seeded from the same
#: ``SensorParams.seed``): the channels before them keep the draws they had without them.
SPEED_GROUPS = ("vbox", "cvt_speed")


def gravity_in_body(euler_rad: np.ndarray, g: float = GRAVITY_MPS2) -> np.ndarray:
    """``R^T (0, 0, g)`` for ZYX Euler (roll, pitch, yaw) [m/s^2]: what gravity adds to specific force."""
    roll, pitch = float(euler_rad[0]), float(euler_rad[1])
    return g * np.array([-np.sin(pitch), np.sin(roll) * np.cos(pitch), np.cos(roll) * np.cos(pitch)])


def _cross(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``w x r`` for w (3,) and r (..., 3) (np.cross is slow for tiny arrays)."""
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    return np.stack((w[1] * z - w[2] * y, w[2] * x - w[0] * z, w[0] * y - w[1] * x), axis=-1)


def specific_force(
    accel: np.ndarray, omega: np.ndarray, alpha: np.ndarray, euler: np.ndarray, r: np.ndarray, g: float = GRAVITY_MPS2
) -> np.ndarray:
    """Specific force [m/s^2] at body points ``r`` (..., 3) in base_link."""
    r = np.asarray(r, dtype=float)
    rot = _cross(alpha, r) + _cross(omega, _cross(omega, r))
    return accel + rot + gravity_in_body(euler, g)


def speed_channels_rows(
    euler_rad: np.ndarray,
    velocity_body_mps: np.ndarray | None,
    wheel_spin_radps: np.ndarray | None,
    cvt_reduction_ratio: float,
) -> np.ndarray:
    """(N, 2): VBox speed [m/s] and CVT secondary speed [rad/s] of N true-state samples
    (see the module docstring); NaN columns when the velocity or the wheel spin is absent."""
    eu = np.asarray(euler_rad, dtype=float).reshape(-1, 3)
    out = np.full((len(eu), 2), np.nan)
    if velocity_body_mps is not None:
        v = np.asarray(velocity_body_mps, dtype=float).reshape(-1, 3)
        cr, sr = np.cos(eu[:, 0]), np.sin(eu[:, 0])
        cp, sp = np.cos(eu[:, 1]), np.sin(eu[:, 1])
        # world velocity = Rz(yaw) Ry(pitch) Rx(roll) v; yaw does not change its horizontal length
        vx = cp * v[:, 0] + sp * (sr * v[:, 1] + cr * v[:, 2])
        vy = cr * v[:, 1] - sr * v[:, 2]
        out[:, 0] = np.hypot(vx, vy)
    if wheel_spin_radps is not None:
        spin = np.asarray(wheel_spin_radps, dtype=float).reshape(-1, 4)
        out[:, 1] = 0.5 * (spin[:, 2] + spin[:, 3]) * cvt_reduction_ratio
    return out


def true_channels(
    sample: dict[str, np.ndarray],
    geometry: SensorGeometry,
    g: float = GRAVITY_MPS2,
    cvt_reduction_ratio: float = math.nan,
) -> np.ndarray:
    """Flat vector of the noiseless, unfiltered channels for one true-state sample
    (``cvt_reduction_ratio``: ``SensorParams.cvt_speed.reduction_ratio``; NaN: CVT speed not emulated)."""
    try:
        acc = np.asarray(sample["accel_body_mps2"], dtype=float)
        om = np.asarray(sample["angular_velocity_body_radps"], dtype=float)
        al = np.asarray(sample["angular_accel_body_radps2"], dtype=float)
        eu = np.asarray(sample["euler_rad"], dtype=float)
        wheel = np.asarray(sample["wheel_vertical_accel_mps2"], dtype=float) + g
        pots = np.asarray(sample["damper_stroke_m"], dtype=float)
        rack = float(np.asarray(sample["steering_rack_m"]))
    except KeyError as exc:
        raise DataError(
            f"sensor emulation: state sample lacks key {exc}; expected the VehicleTrace.sample keys"
        ) from None
    body = specific_force(acc, om, al, eu, geometry.body_accel_positions_m, g)
    imu = specific_force(acc, om, al, eu, geometry.imu_position_m, g)
    speeds = speed_channels_rows(
        eu, sample.get("velocity_body_mps"), sample.get("wheel_spin_radps"), cvt_reduction_ratio
    )[0]
    return np.concatenate([body.ravel(), wheel, pots, [rack], om, eu, om, imu, speeds])


#: The true-state keys the sensors read (VehicleTrace field names).
TRUE_STATE_KEYS = (
    "time_s",
    "accel_body_mps2",
    "angular_velocity_body_radps",
    "angular_accel_body_radps2",
    "euler_rad",
    "wheel_vertical_accel_mps2",
    "damper_stroke_m",
    "steering_rack_m",
    "velocity_body_mps",
    "wheel_spin_radps",
)


def true_channels_rows(
    block: dict[str, np.ndarray],
    geometry: SensorGeometry,
    g: float = GRAVITY_MPS2,
    cvt_reduction_ratio: float = math.nan,
) -> np.ndarray:
    """:func:`true_channels` for N samples at once: (N, n_channels).

    ``block`` holds the same keys with a leading sample axis (``accel_body_mps2``
    (N, 3), ``steering_rack_m`` (N,), ...), e.g. a whole trace or the 1 kHz samples
    of one control period.
    """
    try:
        acc = np.asarray(block["accel_body_mps2"], dtype=float).reshape(-1, 3)
        om = np.asarray(block["angular_velocity_body_radps"], dtype=float).reshape(-1, 3)
        al = np.asarray(block["angular_accel_body_radps2"], dtype=float).reshape(-1, 3)
        eu = np.asarray(block["euler_rad"], dtype=float).reshape(-1, 3)
        wheel = np.asarray(block["wheel_vertical_accel_mps2"], dtype=float).reshape(-1, 4) + g
        pots = np.asarray(block["damper_stroke_m"], dtype=float).reshape(-1, 4)
        rack = np.asarray(block["steering_rack_m"], dtype=float).reshape(-1, 1)
    except KeyError as exc:
        raise DataError(
            f"sensor emulation: state block lacks key {exc}; expected the VehicleTrace.sample keys"
        ) from None
    roll, pitch = eu[:, 0], eu[:, 1]
    grav = g * np.stack((-np.sin(pitch), np.sin(roll) * np.cos(pitch), np.cos(roll) * np.cos(pitch)), axis=1)
    r = np.vstack(
        [
            np.asarray(geometry.body_accel_positions_m, dtype=float).reshape(-1, 3),
            np.asarray(geometry.imu_position_m, dtype=float).reshape(1, 3),
        ]
    )  # (P, 3)
    om_b, al_b = om[:, None, :], al[:, None, :]
    rot = _cross_rows(al_b, r[None]) + _cross_rows(om_b, _cross_rows(om_b, r[None]))
    f = acc[:, None, :] + rot + grav[:, None, :]  # (N, P, 3)
    n_body = r.shape[0] - 1
    speeds = speed_channels_rows(eu, block.get("velocity_body_mps"), block.get("wheel_spin_radps"), cvt_reduction_ratio)
    return np.concatenate(
        [f[:, :n_body].reshape(len(acc), -1), wheel, pots, rack, om, eu, om, f[:, n_body], speeds], axis=1
    )


def _cross_rows(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Row-wise ``w x r`` with broadcasting over the leading axes."""
    return np.stack(
        (
            w[..., 1] * r[..., 2] - w[..., 2] * r[..., 1],
            w[..., 2] * r[..., 0] - w[..., 0] * r[..., 2],
            w[..., 0] * r[..., 1] - w[..., 1] * r[..., 0],
        ),
        axis=-1,
    )


class SensorModel:
    """Streaming sensor emulation; ``step`` once per sample period."""

    def __init__(
        self,
        params: SensorParams,
        geometry: SensorGeometry,
        gravity_mps2: float = GRAVITY_MPS2,
        input_rate_hz: float | None = None,
    ) -> None:
        self.params = params
        self.geometry = geometry
        self.g = gravity_mps2
        self.period_s = 1.0 / params.sample_rate_hz
        self.input_rate_hz = float(input_rate_hz or params.sample_rate_hz)
        ratio = self.input_rate_hz / params.sample_rate_hz
        self.decimation = int(round(ratio))
        if self.decimation < 1 or abs(ratio - self.decimation) > 1e-6:
            raise DataError(
                f"SensorModel: input rate {self.input_rate_hz} Hz is not an integer multiple of the "
                f"sample rate {params.sample_rate_hz} Hz"
            )
        sizes = [int(np.prod(shape)) for _, _, shape in CHANNEL_LAYOUT]
        self._slices = np.cumsum([0] + sizes)
        n = int(self._slices[-1])
        self._noise = np.concatenate(
            [np.full(s, getattr(params, grp).noise_std) for (grp, _, _), s in zip(CHANNEL_LAYOUT, sizes)]
        )
        self._bias_std = np.concatenate(
            [np.full(s, getattr(params, grp).bias_std) for (grp, _, _), s in zip(CHANNEL_LAYOUT, sizes)]
        )
        self._quantum = np.concatenate(
            [np.full(s, getattr(params, grp).quantum) for (grp, _, _), s in zip(CHANNEL_LAYOUT, sizes)]
        )
        self._latency = np.concatenate(
            [np.full(s, getattr(params, grp).latency_samples) for (grp, _, _), s in zip(CHANNEL_LAYOUT, sizes)]
        ).astype(int)
        self.n_channels = n
        #: channels drawn from the main random stream (the speed channels follow them)
        self._n_main = int(sum(sz for (grp, _, _), sz in zip(CHANNEL_LAYOUT, sizes) if grp not in SPEED_GROUPS))
        self.cvt_reduction_ratio = float(params.cvt_speed.reduction_ratio)
        self._sos = anti_alias_sos(params, self.input_rate_hz)
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(self.params.seed)
        self._rng_speed = np.random.default_rng([self.params.seed, 1])
        m = self._n_main
        self.bias = (
            np.concatenate([self._rng.normal(0.0, 1.0, m), self._rng_speed.normal(0.0, 1.0, self.n_channels - m)])
            * self._bias_std
        )
        self._zi: np.ndarray | None = None
        depth = int(self._latency.max()) + 1
        self._history = np.zeros((depth, self.n_channels))
        self._count = 0
        self._inputs = 0

    def _lowpass(self, x: np.ndarray) -> np.ndarray:
        if len(self._sos) == 0:
            return x
        if self._zi is None:
            self._zi = _steady_state(self._sos, x)
        y = x  # the sections of anti_alias_block, one sample at a time (direct form II transposed)
        for k, (b0, b1, b2, _a0, a1, a2) in enumerate(self._sos):
            z = self._zi[k]
            out = b0 * y + z[0]
            z[0] = b1 * y - a1 * out + z[1]
            z[1] = b2 * y - a2 * out
            y = out
        return y

    def step(self, sample: dict[str, np.ndarray]) -> SensorFrame | None:
        """Filter one input sample; return the sampled frame on output instants
        (every ``decimation``-th input, starting with the first), else None."""
        y = self._lowpass(true_channels(sample, self.geometry, self.g, self.cvt_reduction_ratio))
        k = self._inputs
        self._inputs += 1
        if k % self.decimation:
            return None
        return self._sample(y, float(np.asarray(sample["time_s"])))

    def step_block(self, block: dict[str, np.ndarray]) -> list[SensorFrame]:
        """:meth:`step` for N consecutive input samples at once (arrays with a leading
        sample axis, see :func:`true_channels_rows`); the frames of the output instants
        among them, in order. Same results as N calls of :meth:`step`, vectorised."""
        x, self._zi = anti_alias_block(
            self._sos, true_channels_rows(block, self.geometry, self.g, self.cvt_reduction_ratio), self._zi
        )
        t = np.asarray(block["time_s"], dtype=float).reshape(-1)
        k0 = self._inputs
        self._inputs += len(x)
        first = (-k0) % self.decimation
        return [self._sample(x[i], float(t[i])) for i in range(first, len(x), self.decimation)]

    @property
    def last_input_was_sampled(self) -> bool:
        """Whether the newest input sample was an output instant (its frame was returned)."""
        return self._inputs > 0 and (self._inputs - 1) % self.decimation == 0

    def _sample(self, y: np.ndarray, time_s: float) -> SensorFrame:
        """Bias, noise, quantisation and latency of one output instant's filtered channels."""
        m = self._n_main
        white = np.concatenate([self._rng.standard_normal(m), self._rng_speed.standard_normal(self.n_channels - m)])
        y = y + self.bias + white * self._noise
        q = self._quantum
        y = np.where(q > 0.0, np.round(y / np.where(q > 0.0, q, 1.0)) * q, y)
        depth = self._history.shape[0]
        if self._count == 0:
            self._history[:] = y  # before the first sample the sensor reads its first value
        self._history[self._count % depth] = y
        idx = (self._count - np.minimum(self._latency, self._count)) % depth
        out = self._history[idx, np.arange(self.n_channels)]
        self._count += 1
        return self._frame(time_s, out)

    def _frame(self, time_s: float, flat: np.ndarray) -> SensorFrame:
        parts: dict[str, Any] = {}  # a float or an array per SensorFrame field, by CHANNEL_LAYOUT's shape
        for (_grp, name, shape), lo, hi in zip(CHANNEL_LAYOUT, self._slices[:-1], self._slices[1:]):
            chunk = flat[lo:hi]
            parts[name] = float(chunk[0]) if shape == () else chunk.reshape(shape).copy()
        return SensorFrame(time_s=time_s, **parts)


def anti_alias_sos(params: SensorParams, input_rate_hz: float) -> npt.NDArray[np.float64]:
    """Second-order sections (k, 6) of the acquisition low-pass (``lowpass_order``-th order
    Butterworth at ``lowpass_hz``, seed Ch. 4.4.1) at the input rate; none (0, 6) when the
    order is 0 or the cut-off is not below the input's Nyquist frequency."""
    if params.lowpass_order > 0 and params.lowpass_hz < input_rate_hz / 2.0:
        from scipy import signal  # here, not at import: scipy.signal takes 1-3 s to import

        return np.asarray(signal.butter(params.lowpass_order, params.lowpass_hz, fs=input_rate_hz, output="sos"))
    return np.zeros((0, 6))


def _steady_state(sos: npt.NDArray[np.float64], x0: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Filter state (k, 2, channels) at rest on ``x0``: the filter starts without a transient."""
    from scipy import signal

    return np.asarray(signal.sosfilt_zi(sos)[:, :, None] * np.asarray(x0)[None, None, :])


def anti_alias_block(
    sos: npt.NDArray[np.float64], x: npt.NDArray[np.float64], zi: npt.NDArray[np.float64] | None = None
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None]:
    """Low-pass the rows ``x`` (samples, channels) through ``sos``, from the state ``zi``
    (None: at rest on the first row); returns (filtered rows, state after the last row)."""
    if len(sos) == 0:
        return x, zi
    from scipy import signal

    y, zf = signal.sosfilt(sos, x, axis=0, zi=_steady_state(sos, x[0]) if zi is None else zi)
    return y, zf


def split_channels(rows: npt.NDArray[np.float64]) -> dict[str, npt.NDArray[np.float64]]:
    """Channel rows (samples, channels) in :data:`CHANNEL_LAYOUT` order -> SensorFrame field
    name -> array with a leading sample axis."""
    out, lo = {}, 0
    for _group, name, shape in CHANNEL_LAYOUT:
        width = int(np.prod(shape))
        part = rows[:, lo : lo + width]
        out[name] = part.reshape(-1, *shape) if shape else part[:, 0]
        lo += width
    return out


def emulate(trace, params: SensorParams, geometry: SensorGeometry) -> list[SensorFrame]:
    """Run the model over a single-run VehicleTrace sampled uniformly at an integer
    multiple of ``params.sample_rate_hz``; returns the frames at the sample rate."""
    t = np.asarray(trace.time_s)
    rate = 1.0 / float(np.median(np.diff(t))) if t.size > 1 else params.sample_rate_hz
    model = SensorModel(params, geometry, input_rate_hz=round(rate, 6))
    return model.step_block({name: np.asarray(getattr(trace, name)) for name in TRUE_STATE_KEYS})


def stack_frames(frames: list[SensorFrame]) -> dict[str, np.ndarray]:
    """Frames as arrays with a leading time axis, keyed by field name."""
    return {f.name: np.asarray([getattr(fr, f.name) for fr in frames]) for f in fields(SensorFrame)}
