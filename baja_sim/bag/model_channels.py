"""The model's version of every measured channel: simulate a Scenario, emulate the sensors.

Used by validation (noiseless sensors: the 20 Hz low-pass of the measured data,
seed Ch. 4.5, without noise or bias) and by the synthetic sample generator
(with noise). Channels by the names of :data:`baja_sim.bag.channel_map.CHANNELS`,
SI units, sampled at the sensor rate from t = 0.

Extra channels as the model defines them (the same definition on both sides):
``body_height`` = CoM height above the mean road height under the four wheels [m]
(the laser's mount offset is the channel map's business); ``vbox_speed`` [m/s] and
``cvt_secondary_speed`` [rad/s] are the sensor emulation's speed channels
(baja_sim.sensors.model: horizontal speed of the CoM; rear axle spin x the CVT
reduction ratio), low-passed like every other channel.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from baja_sim.bag.channel_map import CHANNELS


def frame_channels(frames: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """SensorFrame field arrays (leading time axis) -> channel name -> values."""
    out = {}
    for name, ch in CHANNELS.items():
        if ch.field != "extra" and ch.field in frames:
            index: tuple[Any, ...] = (slice(None), *ch.index)
            out[name] = np.asarray(frames[ch.field])[index].astype(float)
    return out


def ideal_frames(trace, sensor_params, geometry, g: float | None = None) -> dict[str, np.ndarray]:
    """Noiseless sensor frames for a whole trace at once (same result as
    baja_sim.sensors.emulate with ``sensor_params.ideal()`` and zero latency: the
    specific-force formulas of baja_sim.sensors.model, the Butterworth low-pass at the
    trace's rate started at steady state, every decimation-th sample from the first)."""
    from baja_sim.sensors.model import (
        TRUE_STATE_KEYS,
        anti_alias_block,
        anti_alias_sos,
        split_channels,
        true_channels_rows,
    )
    from baja_sim.vehicle_params import GRAVITY_MPS2

    g = GRAVITY_MPS2 if g is None else g
    t = np.asarray(trace.time_s, dtype=float)
    rate = 1.0 / float(np.median(np.diff(t)))
    dec = int(round(rate / sensor_params.sample_rate_hz))
    flat = true_channels_rows(
        {k: getattr(trace, k) for k in TRUE_STATE_KEYS}, geometry, g, sensor_params.cvt_speed.reduction_ratio
    )
    flat, _ = anti_alias_block(anti_alias_sos(sensor_params, rate), flat)
    return {"time_s": t[::dec], **split_channels(flat[::dec])}


def model_channels(
    scenario, params, sensor_params, cvt_reduction_ratio: float | None = None, model=None
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Simulate ``scenario`` (1 kHz output) with ``params``; (time [s], channels) at the sensor rate.

    ``cvt_reduction_ratio`` [1] replaces the sensor parameters' ratio; None leaves the
    CVT secondary speed out (a drive whose ratio is unknown cannot be compared on it).
    """
    from baja_sim.closed_loop.plant_info import geometry_from_model
    from baja_sim.sensors.model import emulate, stack_frames
    from baja_sim.vehicle import simulate
    from baja_sim.vehicle.model import build_model

    if cvt_reduction_ratio is not None:
        sensor_params = sensor_params.replace(
            cvt_speed=sensor_params.cvt_speed.replace(reduction_ratio=float(cvt_reduction_ratio))
        )
    model = model if model is not None else build_model(params)
    trace = simulate(scenario, params, model=model)
    geometry = geometry_from_model(model, params)
    if _is_ideal(sensor_params):
        frames = ideal_frames(trace, sensor_params, geometry)
    else:
        frames = stack_frames(emulate(trace, sensor_params, geometry))
    t = np.asarray(frames["time_s"], dtype=float)
    ch = frame_channels(frames)
    idx = np.searchsorted(np.asarray(trace.time_s), t - 1e-9)
    pos = np.asarray(trace.position_m)[idx]
    road = np.asarray(trace.road_height_m)[idx]
    ch["body_height"] = pos[:, 2] - road.mean(axis=1)
    ch["vbox_speed"] = np.asarray(frames["vbox_speed_mps"], dtype=float)
    if cvt_reduction_ratio is not None:
        ch["cvt_secondary_speed"] = np.asarray(frames["cvt_secondary_speed_radps"], dtype=float)
    return t, ch


def _is_ideal(p) -> bool:
    from baja_sim.sensors.params import GROUPS

    return all(
        getattr(p, grp).noise_std == 0
        and getattr(p, grp).bias_std == 0
        and getattr(p, grp).quantum == 0
        and getattr(p, grp).latency_samples == 0
        for grp in GROUPS
    )
