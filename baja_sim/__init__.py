"""baja_sim: the vehicle simulator core (12-DOF Baja model, quarter car, tyres,
roads, manoeuvres, ride and handling metrics, sensor emulation, parameter
identification). Pure Python/numpy/scipy; no rclpy outside ``baja_sim.sim_nodes``.
"""

__version__ = "0.1.0"
