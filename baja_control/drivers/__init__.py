"""Car-side hardware drivers: pure cores that talk to the car's boards over an injected bus.

No rclpy here: the ROS adapters are in :mod:`baja_control.nodes`.
"""
