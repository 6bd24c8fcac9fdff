"""The recorder node as a process: two topics published from this process for ~2 s land in the
bag byte for byte, with the publishers' offered QoS, and the run's account in recorder_report.yaml."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from baja_sim.process_group import ProcessGroup

NS = "/rec_test"
RATE_HZ = 100.0
SECONDS = 2.0


def _wait(cond, timeout_s: float, what: str, spin=None) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        if spin is not None:
            spin()
        time.sleep(0.02)


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_recorder_writes_what_was_published_byte_for_byte(processes: ProcessGroup, tmp_path: Path) -> None:
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from rosbags.interfaces import QosDurability, QosReliability
    from rosbags.rosbag2 import Reader

    from baja_control.graph.topics import DAMPER_CURRENT, SUSPENSION, resolve
    from baja_control.recording.report import read_report
    from baja_control.recording.typestore import typestore
    from baja_msgs.msg import DamperCurrentCommand, SuspensionSensors

    bag = tmp_path / "bag"
    rec = processes.python(
        "recorder",
        [
            "-m",
            "baja_control.nodes.recorder",
            "--ros-args",
            "-r",
            f"__ns:={NS}",
            "-p",
            f"bag_path:={bag}",
            "-p",
            "include_clock:=false",
        ],
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("recorder_test_pub", context=ctx)
        # offered QoS the recorder must take from the publishers, not from its own subscriptions
        susp_pub = node.create_publisher(
            SuspensionSensors,
            resolve(SUSPENSION, NS),
            QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL),
        )
        cur_pub = node.create_publisher(
            DamperCurrentCommand,
            resolve(DAMPER_CURRENT, NS),
            QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE),
        )
        _wait(
            lambda: susp_pub.get_subscription_count() > 0 and cur_pub.get_subscription_count() > 0,
            60.0,
            "the recorder to subscribe" + (f" (it exited: {processes.log('recorder')})" if rec.poll() else ""),
        )
        store = typestore()
        type_of = {susp_pub: SUSPENSION.msgtype, cur_pub: DAMPER_CURRENT.msgtype}
        sent: dict[str, list[bytes]] = {resolve(SUSPENSION, NS): [], resolve(DAMPER_CURRENT, NS): []}
        published_ns: dict[str, list[int]] = {name: [] for name in sent}  # system clock just before publish
        n = int(SECONDS * RATE_HZ)
        t0 = time.monotonic()
        for k in range(n):
            s = SuspensionSensors()
            s.header.stamp.sec, s.header.stamp.nanosec = k // 100, (k % 100) * 10_000_000
            s.damper_stroke_m = [0.001 * k, -0.002 * k, 0.5 + k, 1.0 / (k + 1)]
            s.steering_rack_m = 1e-3 * (k % 7)
            c = DamperCurrentCommand()
            c.header.stamp = s.header.stamp
            c.current_a = [0.01 * k, 0.0, 2.0, 0.5]
            # Published as bytes, so what goes on the wire is exactly these bytes: rclpy's own
            # serialisation leaves alignment padding uninitialised, and Fast DDS pads a payload
            # to a multiple of 4 bytes (zeros), so the bytes are made that way here.
            for pub, msg in ((susp_pub, s), (cur_pub, c)):
                raw = bytes(
                    store.serialize_cdr(store.deserialize_cdr(serialize_message(msg), type_of[pub]), type_of[pub])
                )
                raw += b"\0" * (-len(raw) % 4)
                published_ns[pub.topic_name].append(time.time_ns())
                pub.publish(raw)
                sent[pub.topic_name].append(raw)
            time.sleep(max(0.0, t0 + (k + 1) / RATE_HZ - time.monotonic()))
        time.sleep(0.5)  # let the last samples arrive
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    code = ProcessGroup.stop(rec)  # SIGINT first
    assert code == 0, processes.log("recorder")
    assert "bag closed" in processes.log("recorder")

    with Reader(bag) as reader:
        got: dict[str, list[bytes]] = {}
        log_ns: dict[str, list[int]] = {}
        for conn, t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(bytes(raw))
            log_ns.setdefault(conn.topic, []).append(t)
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    assert got == sent
    assert qos[resolve(SUSPENSION, NS)][0].durability == QosDurability.TRANSIENT_LOCAL
    assert qos[resolve(DAMPER_CURRENT, NS)][0].durability == QosDurability.VOLATILE
    assert all(q[0].reliability == QosReliability.RELIABLE and len(q) == 1 for q in qos.values())

    report = read_report(bag)
    assert report["lost_total"] == 0 and report["messages_total"] == 2 * n
    topics = report["topics"]
    for name in sent:
        assert topics[name]["messages"] == n and topics[name]["lost"] == 0
        span_s = (topics[name]["last_receive_ns"] - topics[name]["first_receive_ns"]) * 1e-9
        assert 0.5 * SECONDS < span_s < 3 * SECONDS  # receive times on the recorder's (system) clock
    assert all(v["messages"] == 0 for k, v in topics.items() if k not in sent)
    # Real time: each message's log time is its reception by the middleware, not the moment the
    # recorder's batch took it (it wakes every wake_interval_s, 50 ms): never before its
    # publication, and spaced as the messages were published (batch times would be spaced
    # ~0 within a batch and 50 ms between batches).
    import numpy as np

    for name in sent:
        logged, pub_ns = np.array(log_ns[name]), np.array(published_ns[name])
        assert np.all(logged >= pub_ns), name
        assert np.median(np.diff(logged)) == pytest.approx(1e9 / RATE_HZ, rel=0.3), name
    assert report["flushes"] >= 2  # the age limit wrote chunks during the run, not only at close


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_a_frozen_recorder_reports_what_it_lost(processes: ProcessGroup, tmp_path: Path) -> None:
    """SIGSTOP for 2 s while a reliable KEEP_LAST(100) publisher sends at 100 Hz: the publisher's
    history overflows, Fast DDS reports the dropped samples as lost (message_lost event), and
    what the bag has plus what the report calls lost is exactly what was published."""
    import os
    import signal

    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from baja_control.graph.topics import SUSPENSION, resolve
    from baja_control.recording.report import read_report
    from baja_msgs.msg import SuspensionSensors

    bag = tmp_path / "bag"
    rec = processes.python(
        "recorder",
        [
            "-m",
            "baja_control.nodes.recorder",
            "--ros-args",
            "-r",
            f"__ns:={NS}",
            "-p",
            f"bag_path:={bag}",
            "-p",
            "include_clock:=false",
        ],
    )
    n, freeze_at, freeze_s = 500, 100, 2.0
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("recorder_loss_pub", context=ctx)
        pub = node.create_publisher(
            SuspensionSensors, resolve(SUSPENSION, NS), QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        )
        _wait(lambda: pub.get_subscription_count() > 0, 60.0, "the recorder to subscribe")
        t0 = time.monotonic()
        for k in range(n):
            msg = SuspensionSensors()
            msg.header.stamp.sec = k
            pub.publish(msg)
            if k == freeze_at:
                os.kill(rec.pid, signal.SIGSTOP)
            if k == freeze_at + int(freeze_s * RATE_HZ):
                os.kill(rec.pid, signal.SIGCONT)
            time.sleep(max(0.0, t0 + (k + 1) / RATE_HZ - time.monotonic()))
        time.sleep(1.0)
        node.destroy_node()
    finally:
        os.kill(rec.pid, signal.SIGCONT)  # never leave it stopped, whatever happened
        rclpy.shutdown(context=ctx)
    assert ProcessGroup.stop(rec) == 0, processes.log("recorder")
    report = read_report(bag)
    topic = report["topics"][resolve(SUSPENSION, NS)]
    # 2 s at 100 Hz with 100 samples of publisher history: about 100 cannot be delivered
    assert 50 <= topic["lost"] <= 150, topic
    assert topic["messages"] + topic["lost"] == n
    assert report["lost_total"] == topic["lost"]
    assert "message(s) lost on the way" in processes.log("recorder")
    assert "[ERROR]" in processes.log("recorder")


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_a_best_effort_imu_driver_is_recorded(processes: ProcessGroup, tmp_path: Path) -> None:
    """A standard driver publishing imu/data with qos_profile_sensor_data (best effort): the
    recorder, subscribed before the driver came, asks again for what it offers, so the IMU is
    recorded."""
    import rclpy
    from rclpy.qos import qos_profile_sensor_data
    from rosbags.interfaces import QosReliability
    from rosbags.rosbag2 import Reader
    from sensor_msgs.msg import Imu

    from baja_control.graph.topics import IMU, resolve
    from baja_control.recording.report import read_report

    bag = tmp_path / "bag"
    rec = processes.python(
        "recorder",
        ["-m", "baja_control.nodes.recorder", "--ros-args", "-r", f"__ns:={NS}", "-p", f"bag_path:={bag}"],
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    n = 100
    try:
        # the driver comes after the recorder subscribed (reliable, as to the car's own publishers)
        _wait(lambda: "recording" in processes.log("recorder"), 60.0, "the recorder to start")
        node = rclpy.create_node("imu_driver", context=ctx)
        pub = node.create_publisher(Imu, resolve(IMU, NS), qos_profile_sensor_data)
        # a reliable request would never match: the count stays 0 until the recorder follows the offer
        _wait(
            lambda: pub.get_subscription_count() > 0,
            60.0,
            "the recorder to match the best-effort IMU"
            + (f" (it exited: {processes.log('recorder')})" if rec.poll() else ""),
        )
        time.sleep(0.2)
        t0 = time.monotonic()
        for k in range(n):
            msg = Imu()
            msg.header.stamp.sec, msg.header.stamp.nanosec = 1, k * 1_000_000
            msg.angular_velocity.z = 0.01 * k
            pub.publish(msg)
            time.sleep(max(0.0, t0 + (k + 1) / RATE_HZ - time.monotonic()))
        time.sleep(0.5)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    assert ProcessGroup.stop(rec) == 0, processes.log("recorder")
    log = processes.log("recorder")
    assert f"{resolve(IMU, NS)}: publishers offer best_effort/volatile" in log, log
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic == resolve(IMU, NS)]
        assert conns and conns[0].ext.offered_qos_profiles[0].reliability == QosReliability.BEST_EFFORT
        count = sum(1 for _ in reader.messages(connections=conns))
    # best effort on loopback: a sample may be lost on a loaded machine, and the report says so
    report = read_report(bag)
    assert count == report["topics"][resolve(IMU, NS)]["messages"]
    assert count + report["topics"][resolve(IMU, NS)]["lost"] >= n * 0.9 and count > 0


@pytest.mark.ros
@pytest.mark.timeout(180)
def test_a_full_disk_is_reported_the_bag_kept_and_the_recorder_exits_1(processes: ProcessGroup, tmp_path: Path) -> None:
    """The bag on a small tmpfs of its own (root only: mounted here, unmounted in the end); a
    filler file takes the free space while messages flow: the recorder logs one ERROR line
    naming the .mcap file and errno 28 ENOSPC, publishes it on /diagnostics, writes the report
    (complete: false, the same line) into the room it kept, leaves the chunks it wrote readable
    (no metadata.yaml) and exits with code 1."""
    import os
    import subprocess

    import rclpy
    import yaml
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.executors import SingleThreadedExecutor

    from baja_control.graph.topics import DIAGNOSTICS, SUSPENSION, resolve
    from baja_control.nodes.qos import qos_for
    from baja_msgs.msg import SuspensionSensors

    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    disk = tmp_path / "disk"
    disk.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=2m,mode=0755", "tmpfs", str(disk)], capture_output=True, timeout=30
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode(errors='replace').strip()}")
    rec = None
    try:
        bag = disk / "bag"
        rec = processes.python(
            "recorder",
            ["-m", "baja_control.nodes.recorder", "--ros-args", "-r", f"__ns:={NS}", "-p", f"bag_path:={bag}"]
            + ["-p", "include_clock:=false"],
        )
        ctx = rclpy.Context()
        rclpy.init(context=ctx)
        statuses: list = []
        try:
            node = rclpy.create_node("disk_full_test", context=ctx)
            pub = node.create_publisher(SuspensionSensors, resolve(SUSPENSION, NS), qos_for(SUSPENSION))
            node.create_subscription(
                DiagnosticArray, DIAGNOSTICS.name, lambda m: statuses.extend(m.status), qos_for(DIAGNOSTICS)
            )

            executor = SingleThreadedExecutor(context=ctx)
            executor.add_node(node)

            def spin() -> None:
                executor.spin_once(timeout_sec=0.0)

            _wait(lambda: pub.get_subscription_count() > 0, 60.0, "the recorder to subscribe")
            mcap = bag / "bag.mcap"
            k = 0

            def publish_for(seconds: float, until=lambda: False) -> None:
                nonlocal k
                end = time.monotonic() + seconds
                while time.monotonic() < end and not until():
                    msg = SuspensionSensors()
                    msg.header.stamp.sec, msg.header.stamp.nanosec = 1, (k % 1000) * 1_000_000
                    pub.publish(msg)
                    k += 1
                    spin()
                    time.sleep(1.0 / RATE_HZ)

            publish_for(60.0, until=lambda: mcap.exists() and mcap.stat().st_size > 4096)  # a chunk written
            assert rec.poll() is None, processes.log("recorder")
            with (disk / "filler").open("wb") as fh:  # the disk is full from here on
                try:
                    while True:
                        fh.write(b"\0" * 65536)
                        fh.flush()
                except OSError:
                    pass
            publish_for(60.0, until=lambda: rec.poll() is not None)
            end = time.monotonic() + 5.0
            while time.monotonic() < end and not any(s.name == "recorder: bag" for s in statuses):
                spin()
                time.sleep(0.02)
            executor.shutdown()
            node.destroy_node()
        finally:
            rclpy.shutdown(context=ctx)
        assert rec.wait(timeout=60) == 1, processes.log("recorder")
        log = processes.log("recorder")
        errors = [line for line in log.splitlines() if "[ERROR]" in line and "write failed" in line]
        assert errors and str(mcap) in errors[0] and "errno 28 ENOSPC" in errors[0], log
        assert "Traceback" not in log, log
        mine = [s for s in statuses if s.name == "recorder: bag"]
        assert mine and mine[0].level == DiagnosticStatus.ERROR and "errno 28 ENOSPC" in mine[0].message
        assert {kv.key: kv.value for kv in mine[0].values}["errno"] == "28"
        report = yaml.safe_load((bag / "recorder_report.yaml").read_text())["recorder_report"]
        assert report["complete"] is False and report["write_errors"] >= 1
        assert str(mcap) in report["incomplete_reason"] and "ENOSPC" in report["incomplete_reason"]
        assert not (bag / "metadata.yaml").exists()
        # the chunks written before the disk filled read back: as many messages as the report counts
        from mcap.exceptions import McapError
        from mcap.records import Message
        from mcap.stream_reader import StreamReader

        n = 0
        with mcap.open("rb") as fh:
            try:
                for r in StreamReader(fh, validate_crcs=True).records:
                    n += isinstance(r, Message)
            except (McapError, EOFError):  # the chunk the disk cut short, then the file's end
                pass
        assert 0 < n == report["messages_total"] < k
    finally:
        if rec is not None:
            ProcessGroup.stop(rec)  # its files closed first: a busy mount would stay
        subprocess.run(["umount", str(disk)], check=False, timeout=60)
