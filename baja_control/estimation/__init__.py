"""State estimation from the Baja's 100 Hz sensors (seed Table 4-2): corner body and
wheel vertical velocities, damper velocities, decision indicators (numba kernel).

::

    from baja_control.estimation import StateEstimator, TruthEstimator
    est = StateEstimator(EstimatorParams(), geometry, period_s=0.01)
    estimate = est.step(sensor_frame)
"""

from baja_control.estimation.estimator import StateEstimate, StateEstimator, TruthEstimator
from baja_control.estimation.rigid_body import AccelerometerArray, world_z_row

__all__ = ["AccelerometerArray", "StateEstimate", "StateEstimator", "TruthEstimator", "world_z_row"]
