"""The sensor model of the simulated car: the emulation's parameters on the plant's true
geometry (sensor mounts, corner points and ratios of the built 12-DOF model), as the
offline closed loop builds it."""

from __future__ import annotations

from baja_control.graph.node_params import GraphLinks
from baja_control.params import load_params
from baja_control.params.paths import resolve_config
from baja_sim.sensors.model import SensorModel
from baja_sim.sensors.params import SensorParams


def sensor_model_for(
    links: GraphLinks, sensors: SensorParams, namespace: str = "", control_period_s: float = 0.01
) -> SensorModel:
    """The emulator's :class:`SensorModel` for the vehicle file named in ``links``."""
    from baja_sim.closed_loop.plant_info import geometry_from_model
    from baja_sim.vehicle.model import build_model
    from baja_sim.vehicle_params import VehicleParams

    vehicle = load_params(
        resolve_config(links.vehicle_file, "graph.vehicle_file"),
        VehicleParams,
        "vehicle_simulator",
        namespace.strip("/"),
    )
    model = build_model(vehicle)
    h = vehicle.integration.step_s
    return SensorModel(
        sensors.replace(sample_rate_hz=1.0 / control_period_s),
        geometry_from_model(model, vehicle),
        input_rate_hz=1.0 / h,
    )
