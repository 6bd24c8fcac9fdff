"""Child process of test_polled_subscription.py: a node with a subscription marked
``polled`` on the lean executor while another node publishes on it at 100 Hz.

Counts the executor's wake-ups (``spin_once`` returns) in a fixed window and whether the
node can still take the newest message itself. Prints one JSON line.
"""

from __future__ import annotations

import json
import sys
import threading
import time

import rclpy
from std_msgs.msg import Float64

from baja_control.nodes.executor import LeanExecutor

WINDOW_S = 2.0
WAIT_S = 0.25  # each spin_once waits at most this long when nothing is ready


def main() -> int:
    rclpy.init()
    reader = rclpy.create_node("polled_reader")
    writer = rclpy.create_node("polled_writer")
    sub = reader.create_subscription(Float64, "polled_topic", lambda _m: None, 1)
    sub.polled = True  # read by the node when it needs it; never wakes the executor
    pub = writer.create_publisher(Float64, "polled_topic", 1)
    stop = threading.Event()

    def publish() -> None:
        k = 0
        while not stop.is_set():
            k += 1
            pub.publish(Float64(data=float(k)))
            time.sleep(0.01)

    ex = LeanExecutor(reader.context)
    ex.add_node(reader)
    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    end = time.monotonic() + 1.0  # discovery and the first messages
    while time.monotonic() < end:
        ex.spin_once(WAIT_S)
    wakes, end = 0, time.monotonic() + WINDOW_S
    while time.monotonic() < end:
        ex.spin_once(WAIT_S)
        wakes += 1
    got = sub.handle.take_message(Float64, False)
    stop.set()
    thread.join(timeout=1.0)
    print(
        json.dumps(
            {
                "wakes": wakes,
                "window_s": WINDOW_S,
                "wait_s": WAIT_S,
                "taken": None if got is None else got[0].data,
                "callbacks": dict(ex.counts),
            }
        )
    )
    ex.destroy()
    reader.destroy_node()
    writer.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
