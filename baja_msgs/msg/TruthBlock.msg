# Simulator ground truth at EVERY integration step of one control period: the channels
# the sensor emulator needs to low-pass at the integration rate (1 kHz) before it samples
# at 100 Hz, as the offline loop does. Published once per control period, with the
# samples since the previous control instant (the last one is the control instant).
#
# Arrays are row-major [sample][component]; N = len(time_s). Units, frames and signs as
# in VehicleState (base_link x forward, y left, z up; kinematic accelerations, gravity
# NOT included; damper stroke positive in extension; corner order [FL, FR, RL, RR]).

# header.stamp: stamp of the last sample (the control instant); frame_id "base_link".
std_msgs/Header header

# Simulation time of each sample [s], N values, equally spaced.
float64[] time_s
# CoM kinematic acceleration in base_link [m/s^2], N x 3.
float64[] accel_body_mps2
# Angular velocity in base_link [rad/s], N x 3.
float64[] angular_velocity_body_radps
# Angular acceleration in base_link [rad/s^2], N x 3.
float64[] angular_accel_body_radps2
# Roll, pitch, yaw [rad], N x 3.
float64[] euler_rad
# Wheel-centre vertical acceleration in the world [m/s^2], up positive, N x 4.
float64[] wheel_vertical_accel_mps2
# Damper stroke relative to static [m], extension positive, N x 4.
float64[] damper_stroke_m
# Steering rack displacement [m], positive left, N values.
float64[] steering_rack_m
# CoM velocity in base_link [m/s], N x 3.
float64[] velocity_body_mps
# Wheel spin rate, forward rolling positive [rad/s], N x 4.
float64[] wheel_spin_radps
