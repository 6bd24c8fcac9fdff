"""Parameter table and target file: validation (one-line errors) and the derived keys."""

import math

import numpy as np
import pytest

from baja_control.errors import ConfigError
from baja_sim.calibrate import DEFAULT_PARAMETERS, DEFAULT_TARGETS
from baja_sim.calibrate.experiments import EXPERIMENTS
from baja_sim.calibrate.space import (
    DERIVED,
    SHAPE_PIVOT_MPS,
    STATIC_POINT_COMPRESSION_M,
    STATIC_POINT_FORCE_N,
    ParameterSpace,
    load_parameters,
    parse_parameters,
)
from baja_sim.calibrate.targets import load_targets, parse_targets
from baja_sim.vehicle import kernel as K
from baja_sim.vehicle_params import VehicleParams


def _row(**kw):
    r = {"key": "geometry.wheelbase_m", "lo": 1.4, "hi": 1.7, "source": "assumption"}
    r.update(kw)
    return r


@pytest.mark.parametrize(
    "data, needle",
    [
        ({"parameter": []}, "'parameters' list"),
        ({"parameters": []}, "non-empty list"),
        ({"parameters": [_row(key="geometry.no_such_m")]}, "unknown parameter"),
        ({"parameters": [_row(lo=1.8)]}, "expected lo < hi"),
        ({"parameters": [_row(hi=5.0)]}, "leaves the parameter's limits"),
        ({"parameters": [_row(source="")]}, "source"),
        ({"parameters": [_row(), _row()]}, "given twice"),
        ({"parameters": [_row(extra=1)]}, "unknown key 'extra'"),
        ({"parameters": [{"key": "geometry.wheelbase_m", "lo": 1.4, "hi": 1.7}]}, "missing key 'source'"),
        ({"parameters": [_row(lo="1.4")]}, "'lo' = '1.4'"),
        ({"parameters": [_row(key="tyre.property_file")]}, "scalar float"),
    ],
)
def test_bad_parameter_tables_give_one_line_errors(data, needle):
    with pytest.raises(ConfigError) as e:
        parse_parameters(data, "params.yaml")
    msg = str(e.value)
    assert needle in msg and msg.startswith("params.yaml") and "\n" not in msg


def _target(**kw):
    r = {
        "name": "wb",
        "experiment": "ride",
        "metric": "weighted_rms_wb",
        "value": 2.1,
        "sigma": 0.1,
        "unit": "m/s^2",
        "source": "seed",
    }
    r.update(kw)
    return r


@pytest.mark.parametrize(
    "data, needle",
    [
        ({"target": []}, "'targets' list"),
        ({"targets": [_target(experiment="bump")]}, "experiment 'bump'"),
        ({"targets": [_target(metric="wheel[x]")]}, "metric"),
        ({"targets": [_target(sigma=0.0)]}, "sigma = 0.0"),
        ({"targets": [_target(value=float("nan"))]}, "'value' = nan"),
        ({"targets": [_target(), _target()]}, "given twice"),
        ({"targets": [_target(colour=1)]}, "unknown key 'colour'"),
        ({"targets": ["wb"]}, "expected a mapping"),
    ],
)
def test_bad_target_files_give_one_line_errors(data, needle):
    with pytest.raises(ConfigError) as e:
        parse_targets(data, "targets.yaml", EXPERIMENTS)
    msg = str(e.value)
    assert needle in msg and msg.startswith("targets.yaml") and "\n" not in msg


def test_shipped_tables_load():
    table = load_parameters(DEFAULT_PARAMETERS)
    targets = load_targets(DEFAULT_TARGETS, EXPERIMENTS)
    assert len(table) >= 10 and len(targets) >= 10
    assert all(p.source for p in table) and all(t.source for t in targets)


def test_base_values_reproduce_the_base_set():
    base = VehicleParams()
    space = ParameterSpace(load_parameters(DEFAULT_PARAMETERS), base)
    again = space.params(space.base_values())
    a, b = base.to_mapping(), again.to_mapping()
    for g in a:
        for k, v in a[g].items():
            w = b[g][k]
            if k.startswith("gas_column_"):  # re-derived exactly; config/vehicle.yaml rounds it to 0.1977
                assert w == pytest.approx(v, rel=1e-3), f"{g}.{k}"
            elif isinstance(v, float):
                assert w == pytest.approx(v, rel=1e-9, abs=1e-12), f"{g}.{k}"
            elif isinstance(v, list) and v and isinstance(v[0], float):
                assert np.allclose(w, v, rtol=1e-9, atol=1e-9), f"{g}.{k}"
            else:
                assert w == v, f"{g}.{k}"


def test_rebound_ratio_sets_the_ratio_and_keeps_the_geometric_mean():
    base = VehicleParams()
    table = parse_parameters(
        {"parameters": [{"key": "passive_damper.rebound_ratio", "lo": 1.0, "hi": 4.0, "source": "test"}]}, "t"
    )
    p = ParameterSpace(table, base).params([3.0])
    v = np.array(p.passive_damper.velocities_mps)
    for new, old in (
        (p.passive_damper.forces_front_n, base.passive_damper.forces_front_n),
        (p.passive_damper.forces_rear_n, base.passive_damper.forces_rear_n),
    ):
        t, c = np.interp(SHAPE_PIVOT_MPS, v, new), -np.interp(-SHAPE_PIVOT_MPS, v, new)
        t0, c0 = np.interp(SHAPE_PIVOT_MPS, v, old), -np.interp(-SHAPE_PIVOT_MPS, v, old)
        assert t / c == pytest.approx(3.0, rel=1e-12)
        assert math.sqrt(t * c) == pytest.approx(math.sqrt(t0 * c0), rel=1e-12)


def test_digressivity_pivots_at_the_pivot_speed():
    base = VehicleParams()
    table = parse_parameters(
        {"parameters": [{"key": "passive_damper.digressivity", "lo": -0.5, "hi": 0.5, "source": "test"}]}, "t"
    )
    p = ParameterSpace(table, base).params([0.5])
    v = np.array(p.passive_damper.velocities_mps)
    f0 = np.array(base.passive_damper.forces_front_n)
    f = np.array(p.passive_damper.forces_front_n)
    i = int(np.argmin(np.abs(v - SHAPE_PIVOT_MPS)))
    assert f[i] == pytest.approx(f0[i])
    j = int(np.argmin(np.abs(v - 1.0)))
    assert f[j] == pytest.approx(f0[j] * (1.0 / SHAPE_PIVOT_MPS) ** 0.5)


def test_gas_exponent_keeps_the_measured_static_point():
    base = VehicleParams()
    table = parse_parameters(
        {"parameters": [{"key": "spring.polytropic_exponent", "lo": 1.0, "hi": 1.4, "source": "test"}]}, "t"
    )
    sp = ParameterSpace(table, base).params([1.3]).spring
    area = math.pi * (sp.piston_diameter_m / 2) ** 2
    f = K.gas_spring_force(
        STATIC_POINT_COMPRESSION_M,
        sp.precharge_rear_pa * area,
        sp.gas_column_rear_m,
        1.3,
        sp.rebound_stop_stiffness_n_per_m,
        sp.bump_stop_stiffness_n_per_m,
        sp.bump_stop_onset_m,
        sp.stroke_m,
    )
    assert f == pytest.approx(STATIC_POINT_FORCE_N, rel=1e-9)
    assert sp.polytropic_exponent == 1.3 and sp.gas_column_front_m == sp.gas_column_rear_m
    # the shipped base (n = 1) is the same construction
    assert base.spring.gas_column_rear_m == pytest.approx(
        STATIC_POINT_COMPRESSION_M * (STATIC_POINT_FORCE_N / 791.7) / (STATIC_POINT_FORCE_N / 791.7 - 1), rel=2e-3
    )


def test_every_derived_key_has_unit_and_meaning():
    for k, d in DERIVED.items():
        assert d.unit and d.meaning and d.limits[0] < d.limits[1], k


def test_static_droop_is_the_mr_stroke_to_full_droop():
    """Closed form: MR stroke from rest to full droop = rm s - g s^2 / 2 (ratio linear in travel)."""
    from baja_sim.calibrate.experiments import static_summary
    from baja_sim.vehicle.model import build_model

    base = VehicleParams()
    for g in (0.0, 0.5):
        p = (
            base.replace(suspension=base.suspension.replace(mr_ratio_gradient_rear_per_m=g))
            if hasattr(base, "suspension")
            else base
        )
        m = build_model(p)
        s = m.static_travel_m[2]
        rm = base.installation.ratios()[3]
        expect = rm * s - 0.5 * (g if hasattr(base, "suspension") else 0.0) * s * s
        assert static_summary(p)["mr_droop_m"][2] == pytest.approx(expect, rel=1e-12)


@pytest.mark.parametrize(
    "order",
    [
        ("spring.polytropic_exponent", "spring.front_gas_column_ratio"),
        ("spring.front_gas_column_ratio", "spring.polytropic_exponent"),
    ],
)
def test_front_gas_column_ratio_sets_the_front_column_whatever_the_exponent(order):
    from baja_sim.vehicle.load_transfer import steady_load_transfer

    base = VehicleParams()
    ranges = {"spring.polytropic_exponent": (1.0, 1.4), "spring.front_gas_column_ratio": (0.8, 2.5)}
    table = parse_parameters(
        {"parameters": [{"key": k, "lo": ranges[k][0], "hi": ranges[k][1], "source": "test"} for k in order]}, "t"
    )
    values = {"spring.polytropic_exponent": 1.0, "spring.front_gas_column_ratio": 2.0}
    p = ParameterSpace(table, base).params([values[k] for k in order])
    assert p.spring.gas_column_front_m == pytest.approx(2.0 * p.spring.gas_column_rear_m, rel=1e-12)
    assert p.spring.gas_column_rear_m == pytest.approx(base.spring.gas_column_rear_m, rel=1e-3)  # rear point kept
    # isothermal gas: wheel rate at rest = sprung load^2 / (preload x column), so the front rate halves
    # (the static load is the same) and the rear's is untouched
    k0, k1 = steady_load_transfer(base).wheel_rate_npm, steady_load_transfer(p).wheel_rate_npm
    assert k1[0] == pytest.approx(k0[0] / 2.0, rel=2e-3) and k1[1] == pytest.approx(k0[1], rel=2e-3)
