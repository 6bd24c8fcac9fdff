"""Generate the SYNTHETIC sample drive of bags/samples/ (no measured Baja data exist for us).

    python -m baja_sim.bag.make_samples [--out bags/samples]

The run (documented in bags/samples/README.md and in the CSV's header comments):

- vehicle: config/vehicle.yaml with ONE perturbation, the rear passive damper curve
  x ``REAR_DAMPER_FACTOR`` (a different rear damper than the model assumes, cf. the
  seed's Ch. 4.5.1 remark on unequal rear units); the perturbed file is written next
  to the samples (``synthetic_bump.vehicle.yaml``) so validation can be run with the
  truth as well;
- manoeuvre: the bump test (seed Ch. 4.4.2: two parallel bumps, road spec ``bump``)
  at 15 km/h with a slow +-0.5 km/h speed wobble, a smooth 10 mm right steer of the
  rack after 3.5 s (the seed's drive "was steered to the right after completion");
- sensors: the sensor emulation (20 Hz low-pass, bias, noise, quantisation of
  baja_sim.sensors, seed ``SENSOR_SEED``) at 100 Hz, plus laser body height
  (0.5 mm noise), CVT secondary speed (5 rpm noise; ratio of the channel map) and
  VBox speed (0.1 km/h noise);
- written in the raw units of config/channels/seed_edaq.yaml (mm, g, deg/s, deg,
  rpm, km/h, the rack with the map's sign), then imported with ``baja bag import``.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np

REAR_DAMPER_FACTOR = 1.6
SENSOR_SEED = 7
EXTRA_SEED = 11
DURATION_S = 6.0
SPEED_KMH = 15.0
NAME = "synthetic_bump"


def scenario(duration_s: float = DURATION_S):
    """The sample's inputs (a Scenario on the bump road); longer ``duration_s`` for benchmarks."""
    from baja_sim.maneuvers import Scenario
    from baja_sim.road import road_from_spec

    v0 = SPEED_KMH / 3.6

    def speed(t):
        return v0 + (0.5 / 3.6) * np.sin(2 * np.pi * np.asarray(t) / 4.0)

    def rack(t):
        u = np.clip((np.asarray(t) - 3.5) / 1.0, 0.0, 1.0)
        return -0.010 * (0.5 - 0.5 * np.cos(np.pi * u))

    road = road_from_spec("bump", v0 * duration_s + 15.0)
    return Scenario(
        name=NAME,
        duration_s=duration_s,
        speed_mps=speed,
        rack_m=rack,
        road=road,
        output_rate_hz=1000.0,
        description="SYNTHETIC bump test with a right steer",
    )


def nominal_vehicle():
    from baja_sim.api import load_vehicle

    return load_vehicle("vehicle.yaml")


def perturbed_vehicle():
    base = nominal_vehicle()
    pd = base.passive_damper
    return base.replace(
        passive_damper=pd.replace(forces_rear_n=tuple(REAR_DAMPER_FACTOR * f for f in pd.forces_rear_n))
    )


def synthetic_channels(
    params, sensor_seed: int = SENSOR_SEED, noisy: bool = True, duration_s: float = DURATION_S
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Simulate the sample drive with ``params``; (time [s], channel name -> SI values at 100 Hz)."""
    from baja_sim.bag.model_channels import model_channels
    from baja_sim.sensors import SensorParams

    sens = SensorParams(seed=sensor_seed)
    # the speeds get the noise of this module's description below, not the emulation's as well
    sens = sens.replace(vbox=sens.ideal().vbox, cvt_speed=sens.ideal().cvt_speed)
    t, ch = model_channels(scenario(duration_s), params, sens if noisy else sens.ideal(), cvt_reduction_ratio=8.0)
    if noisy:
        rng = np.random.default_rng(EXTRA_SEED)
        ch["body_height"] = ch["body_height"] + rng.normal(0, 0.5e-3, t.size)
        ch["cvt_secondary_speed"] = ch["cvt_secondary_speed"] + rng.normal(0, 5 * 2 * np.pi / 60, t.size)
        ch["vbox_speed"] = ch["vbox_speed"] + rng.normal(0, 0.1 / 3.6, t.size)
    return t, ch


def write_csv(path: Path, t: np.ndarray, channels: dict[str, np.ndarray], cmap, comments: list[str]) -> None:
    cols = [cmap.time, *cmap.columns]
    lines = [f"# {c}" for c in comments]
    lines.append(",".join(c.column for c in cols))
    # si = sign * unit_factor * (scale * raw + offset), and c.factor = sign * unit_factor * scale
    raw = [t / cmap.time.factor] + [
        (channels[c.channel] / (c.factor / c.scale) - c.offset) / c.scale for c in cmap.columns
    ]
    for k in range(t.size):
        lines.append(",".join(f"{r[k]:.9g}" for r in raw))
    path.write_text("\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    from baja_control.params import dump_params
    from baja_control.params.paths import resolve_config
    from baja_sim.bag.channel_map import load_channel_map
    from baja_sim.bag.importer import import_csv

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="bags/samples")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    map_path = resolve_config("channels/seed_edaq.yaml")
    cmap = load_channel_map(map_path)
    params = perturbed_vehicle()
    t, ch = synthetic_channels(params)
    comments = [
        "SYNTHETIC DATA -- NOT MEASURED. Generated by python -m baja_sim.bag.make_samples",
        "from the baja 12-DOF model (config/vehicle.yaml) with the rear passive damper curve",
        f"x {REAR_DAMPER_FACTOR} (perturbed parameter set), bump test (road 'bump') at {SPEED_KMH:g} km/h +-0.5 km/h,",
        "10 mm right rack steer after 3.5 s, sensor emulation (20 Hz low-pass, bias, noise) at 100 Hz.",
        "Layout of config/channels/seed_edaq.yaml (raw units: mm, g, deg/s, deg, rpm, km/h; rack sign -1).",
    ]
    csv_path = out / f"{NAME}.csv"
    write_csv(csv_path, t, ch, cmap, comments)
    (out / f"{NAME}.vehicle.yaml").write_text(
        "# SYNTHETIC sample: the perturbed vehicle the sample was generated with "
        f"(rear passive damper x {REAR_DAMPER_FACTOR})\n" + dump_params(params, "vehicle_simulator")
    )
    bag = out / NAME
    if bag.exists():
        shutil.rmtree(bag)
    report = import_csv(csv_path, map_path, bag, road="bump")
    print(f"wrote {csv_path} ({csv_path.stat().st_size / 1e3:.0f} kB) and {bag}: {report['topics']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
