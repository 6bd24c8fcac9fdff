"""The full node graph, each node its own process, on a short ride in lockstep.

One recorded run (module fixture) is checked for completeness, rates, safety of
every command, readability by three independent readers, and equivalence with
the offline in-process loop on the same configuration.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from baja_control.graph.topics import ALL_TOPICS
from baja_sim.bag.reader import read_messages, topic_summary
from baja_sim.bag.trace import trace_from_bag
from baja_sim.desk_graph.bringup import GraphRun, run_graph

DURATION_S = 3.0
SAMPLES = int(round(DURATION_S / 0.01)) + 1  # 100 Hz control instants, both ends included
#: The per-sensor form of the samples (with the speeds on sensors/extra): silent when
#: sensors/daq carries them.
PER_SENSOR_TOPICS = ("/sensors/suspension", "/sensors/accelerometers", "/imu/data", "/gyro/data", "/sensors/extra")
#: The damper driver's board feedback: recorded when a driver runs; the simulated graph has none.
DRIVER_TOPICS = ("/damper/feedback",)


@pytest.fixture(scope="module")
def ride(tmp_path_factory: pytest.TempPathFactory):
    bag = tmp_path_factory.mktemp("graph") / "ride"
    return run_graph(GraphRun(bag=bag, scenario="ride", mode="lockstep", duration_s=DURATION_S))


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_bag_holds_every_topic_at_the_configured_rates(ride) -> None:
    counts = {t: v["count"] for t, v in topic_summary(ride.bag).items()}
    # every topic that carried a message (a channel is registered at its first message, as
    # rosbag2 does; the per-sensor topics are silent when sensors/daq carries the samples)
    silent = set(PER_SENSOR_TOPICS) | set(DRIVER_TOPICS)
    expected = {t.name if t.name.startswith("/") else "/" + t.name for t in ALL_TOPICS} - silent
    assert set(counts) == expected
    per_sample = ("/sim/state", "/sim/truth_block", "/sensors/daq", "/control/force_demand")
    for topic in per_sample:
        assert counts[topic] == SAMPLES, (topic, counts[topic])
    # one nominal command per sample, then the fail-safe the damper controller commands on its way out
    assert counts["/control/damper_current"] == SAMPLES + 1
    for topic in ("/control/system_status", "/control/damper_status", "/diagnostics"):
        assert counts[topic] >= 0.8 * 10.0 * DURATION_S, (topic, counts[topic])  # 10 Hz status
    trace = trace_from_bag(ride.bag)
    assert np.allclose(np.diff(trace.time_s), 0.01, atol=1e-9)
    blocks = [m.msg for m in read_messages(ride.bag, ["/sim/truth_block"])]
    assert [len(b.time_s) for b in blocks[1:]] == [10] * (SAMPLES - 1)  # 1 kHz truth per period


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_no_nan_anywhere_and_every_current_within_limits(ride) -> None:
    from baja_msgs.msg import DamperCurrentCommand

    states = []
    for m in read_messages(ride.bag, ["/control/damper_current"]):
        cur = np.asarray(m.msg.current_a)
        assert np.all(np.isfinite(cur)) and np.all((cur >= 0.0) & (cur <= 2.0)), cur
        states.append(m.msg.failsafe_state)
    # a healthy lockstep run never needs the watchdog's fail-safe; the controller's last
    # command, on SIGINT, is the shutdown fail-safe (0 A, soft mode)
    assert states == [DamperCurrentCommand.STATE_NOMINAL] * SAMPLES + [DamperCurrentCommand.STATE_FAILSAFE_SHUTDOWN]
    assert np.all(np.asarray(m.msg.current_a) == 0.0)
    for m in read_messages(ride.bag, ["/control/force_demand", "/sim/state"]):
        for name in ("mr_axial_force_n", "vertical_force_n", "accel_body_mps2", "damper_stroke_m"):
            if hasattr(m.msg, name):
                assert np.all(np.isfinite(np.asarray(getattr(m.msg, name)))), (m.topic, name)


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_bag_reads_with_mcap_and_rclpy_deserialisation(ride) -> None:
    from mcap.reader import make_reader
    from rclpy.serialization import deserialize_message

    from baja_control.nodes.msg_types import ros_class

    (mcap_file,) = ride.bag.glob("*.mcap")
    with open(mcap_file, "rb") as fh:
        reader = make_reader(fh)
        channels = {c.id: c for c in reader.get_summary().channels.values()}
        schemas = reader.get_summary().schemas
        seen: dict[str, int] = {}
        for schema, channel, message in reader.iter_messages(topics=["/control/damper_current", "/sensors/daq"]):
            msg = deserialize_message(message.data, ros_class(schema.name))
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
            if channel.topic == "/sensors/daq":
                # a car at rest-ish reads about +g on every body accelerometer's z axis
                z = np.asarray(msg.body_accel_mps2).reshape(3, 3)[:, 2]
                assert np.all(np.abs(z - 9.80665) < 30.0), z
    assert seen == {"/control/damper_current": SAMPLES + 1, "/sensors/daq": SAMPLES}
    assert {s.name for s in schemas.values()} >= {"baja_msgs/msg/VehicleState", "baja_msgs/msg/DaqSample"}
    # the silent per-sensor and driver topics have no channel
    assert len(channels) == len(ALL_TOPICS) - len(PER_SENSOR_TOPICS) - len(DRIVER_TOPICS)


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_lockstep_graph_equals_the_offline_loop(ride) -> None:
    """Same configuration, same code: the ride figures agree to round-off (every sample the
    simulator publishes is the offline trace's row at that instant, the commands bit for bit
    the offline chain's)."""
    from baja_control.params import load_params, load_params_files
    from baja_sim.closed_loop import run_closed_loop
    from baja_sim.closed_loop.from_files import settings_from_files
    from baja_sim.desk_graph.node_params import VehicleSimulatorParams
    from baja_sim.desk_graph.scenario import build_scenario
    from baja_sim.evaluation import ride_summary
    from baja_sim.vehicle_params import VehicleParams

    sim_files = ride.files["vehicle_simulator"]
    sim = load_params_files(sim_files, VehicleSimulatorParams, "vehicle_simulator")
    vehicle = load_params(sim_files[0], VehicleParams, "vehicle_simulator")
    settings = settings_from_files(ride.files["system_controller"], "ideal", "sensors")
    offline = run_closed_loop(
        build_scenario(sim.scenario, output_rate_hz=1.0 / sim.sim.state_period_s), vehicle, settings
    )
    step = int(round(sim.sim.control_period_s / sim.sim.state_period_s))
    t = offline.trace
    from dataclasses import fields

    from baja_sim.state import VehicleTrace

    at_instants = VehicleTrace(**{f.name: getattr(t, f.name)[::step] for f in fields(VehicleTrace)})
    graph = ride_summary(trace_from_bag(ride.bag))
    ref = ride_summary(at_instants)
    assert len(at_instants) == SAMPLES
    assert graph["weighted_rms_wb"] == pytest.approx(ref["weighted_rms_wb"], rel=1e-9)
    assert graph["wheel_rms"] == pytest.approx(ref["wheel_rms"], rel=1e-9)
    # The recorded currents are the offline damper controller's, cycle by cycle.
    cur = np.array(
        [m.msg.current_a for m in read_messages(ride.bag, ["/control/damper_current"]) if m.msg.failsafe_state == 0]
    )
    np.testing.assert_allclose(cur, offline.log.current_a[:SAMPLES], atol=1e-6)


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_namespaced_handling_run_keeps_every_topic_under_the_namespace(tmp_path: Path) -> None:
    """Relative topic names: a second car runs under its own namespace."""
    from baja_sim.bag.summary import summarize

    result = run_graph(
        GraphRun(
            bag=tmp_path / "car2", scenario="single_lane_change", mode="lockstep", duration_s=2.0, namespace="car2"
        )
    )
    counts = {t: v["count"] for t, v in topic_summary(result.bag).items()}
    own = {t for t in counts if t not in ("/diagnostics", "/clock")}
    assert own and all(t.startswith("/car2/") for t in own), counts
    report = result.report
    assert report["problems"] == [] and report["samples"] == counts["/car2/sim/state"] == 201
    assert report["nominal_commands"] == 201  # every sample answered, nothing stale
    assert report["failsafe_commands"] == {4: 1}  # the shutdown fail-safe only
    summary = summarize(result.bag, "single_lane_change", namespace="car2")
    # The lane change is under way after 2 s: the car yaws (rack sine, 1.8 s period).
    assert summary["figures"]["yaw_rate_max_deg_s"] > 5.0


@pytest.mark.ros
@pytest.mark.timeout(400)
def test_standalone_controllers_on_per_sensor_topics_compute_the_composed_currents(ride, tmp_path: Path) -> None:
    """Two processes, four sensor topics grouped by stamp, the demand over DDS: the same
    currents as the composed stack's in-process hand-over on sensors/daq, cycle by cycle."""
    alone = run_graph(
        GraphRun(
            bag=tmp_path / "alone",
            scenario="ride",
            mode="lockstep",
            duration_s=DURATION_S,
            composed=False,
            sensor_input="per_sensor",
        )
    )
    assert alone.report["problems"] == []
    counts = {t: v["count"] for t, v in topic_summary(alone.bag).items()}
    assert "/sensors/daq" not in counts and counts["/sensors/suspension"] == counts["/imu/data"] == SAMPLES

    def currents(bag):
        return np.array(
            [m.msg.current_a for m in read_messages(bag, ["/control/damper_current"]) if m.msg.failsafe_state == 0]
        )

    a, b = currents(alone.bag), currents(ride.bag)
    assert a.shape == b.shape == (SAMPLES, 4)
    assert np.any(b > 0.0)
    np.testing.assert_allclose(a, b, atol=1e-9)
