"""Child process for the interface test: publish or receive every baja_msgs type.

    python msg_exchange_process.py pub SEED DEADLINE_S
    python msg_exchange_process.py sub OUT.json DEADLINE_S

The publisher sends a filled message of each type every 50 ms until it is
stopped or the deadline passes. The subscriber writes the first message of
each type it receives, as plain data, to OUT.json and exits 0 once it has all
of them (exit 3 on deadline).
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy

from baja_sim.testing.rosmsg import fill, interface_types, message_class, to_plain


def topic(type_name: str) -> str:
    return "exchange/" + type_name.split("/")[-1].lower()


def main() -> int:
    mode, arg, deadline_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
    types = interface_types("baja_msgs")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    rclpy.init()
    node = rclpy.create_node(f"msg_exchange_{mode}")
    end = time.monotonic() + deadline_s
    received: dict[str, object] = {}
    try:
        if mode == "pub":
            pubs = [
                (node.create_publisher(message_class(t), topic(t), qos), fill(message_class(t), int(arg)))
                for t in types
            ]
            while time.monotonic() < end:
                for pub, msg in pubs:
                    pub.publish(msg)
                rclpy.spin_once(node, timeout_sec=0.05)
            return 0
        for t in types:
            node.create_subscription(
                message_class(t), topic(t), lambda m, t=t: received.setdefault(t, to_plain(m)), qos
            )
        while time.monotonic() < end and len(received) < len(types):
            rclpy.spin_once(node, timeout_sec=0.05)
        with open(arg, "w", encoding="utf-8") as fh:
            json.dump(received, fh)
        return 0 if len(received) == len(types) else 3
    except KeyboardInterrupt:
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
