"""Child process: describe and set parameters of a running node, print JSON results.

python param_client.py NODE NAME VALUE [NAME VALUE ...]   (VALUE parsed as YAML)
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
import yaml
from rcl_interfaces.srv import DescribeParameters, SetParameters
from rclpy.parameter import Parameter


def call(node, client, request):
    if not client.wait_for_service(timeout_sec=30.0):
        raise SystemExit(f"service {client.srv_name} not available")
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
    return future.result()


def main() -> int:
    target, pairs = sys.argv[1], sys.argv[2:]
    rclpy.init()
    node = rclpy.create_node("param_client")
    names = pairs[0::2]
    describe = call(
        node,
        node.create_client(DescribeParameters, f"/{target}/describe_parameters"),
        DescribeParameters.Request(names=names),
    )
    results = []
    for name, text in zip(names, pairs[1::2]):
        req = SetParameters.Request(parameters=[Parameter(name, value=yaml.safe_load(text)).to_parameter_msg()])
        res = call(node, node.create_client(SetParameters, f"/{target}/set_parameters"), req)
        results.append({"name": name, "successful": res.results[0].successful, "reason": res.results[0].reason})
    print(json.dumps({"descriptors": [d.description for d in describe.descriptors], "results": results}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    time.sleep(0.1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
