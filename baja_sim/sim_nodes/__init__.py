"""ROS 2 node adapters of the simulator side (vehicle simulator, sensor emulator).

The only code in baja_sim that imports rclpy; on the car these nodes are not
started (the car's sensor drivers publish the same topics).
"""
