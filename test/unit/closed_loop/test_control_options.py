"""Command-line control options (baja_sim.cli.control_options), the closed-loop controller of
baja_sim.api and the quarter-car controller."""

import argparse

import numpy as np
import pytest

from baja_control.control.params import LawParams
from baja_control.errors import ConfigError
from baja_sim.api import closed_loop_controller, control_summary, law_params
from baja_sim.cli.control_options import add_control_arguments, choice_from_args, settings_from_args
from baja_sim.closed_loop.quarter_car import QuarterCarController
from baja_sim.vehicle_params import VehicleParams


def _parse(argv, quarter_car=False):
    p = argparse.ArgumentParser()
    add_control_arguments(p, quarter_car=quarter_car)
    if quarter_car:
        p.add_argument("--damping-nspm", type=float, default=1000.0)
    return p.parse_args(argv)


def test_no_control_means_no_controller():
    assert settings_from_args(_parse([])) is None
    assert closed_loop_controller(None, VehicleParams()) == (None, "ideal")
    assert control_summary(None) == {}


def test_options_reach_the_settings():
    a = _parse(["--law", "hybrid", "--gain-nspm", "900", "--bias", "0.3", "--damper", "model", "--estimator", "truth"])
    s = settings_from_args(a)
    assert (s.control.law.law, s.control.law.gain_nspm, s.control.law.bias) == ("hybrid", 900.0, 0.3)
    assert (s.damper_mode, s.estimator) == ("model", "truth")
    assert not s.control.law.use_damper_velocity
    h = settings_from_args(_parse(["--law", "skyhook"]), handling=True)
    assert h.control.law.use_damper_velocity  # eq. 60 in handling
    assert h.control.law.gain_nspm == h.control.decision.handling_gain_nspm


def test_bad_bias_is_a_config_error():
    with pytest.raises(ConfigError):
        settings_from_args(_parse(["--law", "hybrid", "--bias", "1.5"]))


def test_controller_and_summary_fields():
    ctl, plant = closed_loop_controller(
        settings_from_args(_parse(["--law", "skyhook", "--damper", "model"])), VehicleParams()
    )
    assert plant == "bouc_wen" and ctl.period_s > 0
    s = control_summary(ctl)
    assert len(s["mean_current_a"]) == 4 and len(s["saturation_pct"]) == 4 and s["mode_switches"] == 0


def test_quarter_car_controller_eq59_with_its_viscous_damper():
    ctl = QuarterCarController(LawParams(law="skyhook", gain_nspm=1200.0), passive_damping_nspm=500.0)
    f = ctl.step({"sprung_velocity_mps": 0.5, "unsprung_velocity_mps": 0.1, "stroke_velocity_mps": 0.4})
    assert f == pytest.approx(1200 * 0.5 - 500 * 0.4)
    assert ctl.step({"sprung_velocity_mps": 0.1, "unsprung_velocity_mps": 0.0, "stroke_velocity_mps": 0.4}) == 0.0
    assert choice_from_args(_parse([], quarter_car=True)) is None
    law = law_params(choice_from_args(_parse(["--law", "groundhook", "--gain-nspm", "400"], quarter_car=True)))
    assert (law.law, law.gain_nspm) == ("groundhook", 400.0)


def test_quarter_car_skyhook_lowers_body_acceleration():
    from baja_sim.quarter_car import QuarterCarParams, simulate_quarter_car
    from baja_sim.road import road_from_spec

    p = QuarterCarParams(
        sprung_mass_kg=250.0,
        unsprung_mass_kg=35.0,
        spring_stiffness_npm=16000.0,
        tyre_stiffness_npm=160000.0,
        damping_nspm=300.0,
    )
    road = road_from_spec("iso8608:C", 20.0 * 12.0 + 10.0, seed=1)
    base = simulate_quarter_car(p, road.z_left_m, road.ds_m, 20.0, 12.0)
    sky = simulate_quarter_car(
        p,
        road.z_left_m,
        road.ds_m,
        20.0,
        12.0,
        QuarterCarController(LawParams(law="skyhook", gain_nspm=3000.0), 300.0, period_s=0.002),
    )

    def rms(r):
        return float(np.sqrt(np.mean(r.body_accel_mps2[1000:] ** 2)))

    assert rms(sky) < rms(base)


def test_control_config_file_is_read(tmp_path):
    from pathlib import Path

    import yaml

    doc = yaml.safe_load((Path(__file__).resolve().parents[3] / "config" / "control.yaml").read_text())
    doc["/**/damper_controller"]["ros__parameters"]["watchdog"]["fail_safe_mode"] = "handling"
    doc["/**/system_controller"]["ros__parameters"]["law"]["gain_nspm"] = 777.0
    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump(doc))
    s = settings_from_args(_parse(["--law", "skyhook", "--control-config", str(f)]))
    assert s.damper.watchdog.fail_safe_mode == "handling" and s.control.law.gain_nspm == 777.0
    with pytest.raises(ConfigError):
        settings_from_args(_parse(["--law", "skyhook", "--control-config", str(tmp_path / "missing.yaml")]))
