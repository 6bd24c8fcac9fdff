"""Child process: what a running node really uses, seen from outside.

    python graph_probe.py NODE_FQN TOPIC PARAM [PARAM ...]

Waits for a subscription of NODE_FQN on TOPIC, then prints JSON with that
subscription's QoS (reliability, depth) and the values of the PARAMs, read through the
node's get_parameters service.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python


def main() -> int:
    fqn, topic, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    ns, _, name = fqn.rpartition("/")
    rclpy.init()
    node = rclpy.create_node("graph_probe")
    end = time.monotonic() + 60.0
    info = []
    while time.monotonic() < end:
        info = [
            i
            for i in node.get_subscriptions_info_by_topic(topic)
            if i.node_name == name and i.node_namespace == (ns or "/")
        ]
        if info:
            break
        time.sleep(0.1)
    if not info:
        raise SystemExit(f"no subscription of {fqn} on {topic}")
    client = node.create_client(GetParameters, f"{fqn}/get_parameters")
    if not client.wait_for_service(timeout_sec=30.0):
        raise SystemExit(f"{fqn}/get_parameters not available")
    future = client.call_async(GetParameters.Request(names=names))
    rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
    values = [parameter_value_to_python(v) for v in future.result().values]
    qos = info[0].qos_profile
    print(
        json.dumps(
            {"reliability": qos.reliability.name.lower(), "depth": qos.depth, "params": dict(zip(names, values))}
        ),
        flush=True,
    )
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
