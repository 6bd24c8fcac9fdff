# One sample of every channel of the car's data logger (seed Table 4-2, Ch. 4.4.1), as the
# eDAQ delivers it: all channels of one 100 Hz sample in one message, with one stamp.
# The same channels as sensors/suspension + sensors/accelerometers + imu/data + gyro/data
# + sensors/extra (the speeds), in one message (one publish, one callback per sample
# instead of five).
#
# Corner order for every float64[4]: [FL, FR, RL, RR]. Frames per REP-103: base_link x
# forward, y left, z up, origin at the sprung-mass CoM. Accelerations are SPECIFIC FORCE as
# an accelerometer reads it [m/s^2] (a car at rest on level ground reads z = +9.80665).
# Damper stroke positive in EXTENSION.

# Bits of channel_status: a set bit marks a channel the logger knows is invalid.
uint16 STATUS_OK=0
uint16 STATUS_DAMPER_INVALID=1
uint16 STATUS_RACK_INVALID=2
uint16 STATUS_BODY_ACCEL_INVALID=4
uint16 STATUS_WHEEL_ACCEL_INVALID=8
uint16 STATUS_GYRO_INVALID=16
uint16 STATUS_IMU_INVALID=32
uint16 STATUS_VBOX_INVALID=64
uint16 STATUS_CVT_SPEED_INVALID=128

# header.stamp: sample time (the logger's clock); header.frame_id: "base_link".
std_msgs/Header header

# Body accelerometers [m/s^2], base_link axes, row-major (3 locations x XYZ):
# [front-middle x, y, z, rear-left x, y, z, rear-middle x, y, z].
float64[9] body_accel_mps2
# Wheel (upright) vertical specific force [m/s^2], positive up.
float64[4] wheel_accel_mps2
# MR damper stroke from its static position (string pots) [m], positive in extension.
float64[4] damper_stroke_m
# Steering rack displacement from centre [m], positive to the left.
float64 steering_rack_m
# Roof gyroscope: roll, pitch, yaw rate in base_link [rad/s] (REP-103 signs).
float64[3] gyro_radps
# IMU attitude: roll, pitch, yaw (ZYX Euler, odom -> base_link) [rad].
float64[3] imu_euler_rad
# IMU angular rate in imu_link (aligned with base_link) [rad/s].
float64[3] imu_rate_radps
# IMU specific force in imu_link [m/s^2].
float64[3] imu_accel_mps2
# VBox: vehicle speed over ground, horizontal, at the VBox (body middle) [m/s], >= 0.
# NaN when the logger has no VBox channel.
float64 vbox_speed_mps
# Optical sensor at the CVT secondary shaft: its speed [rad/s], positive driving forward
# (rear axle spin x the fixed reduction ratio). NaN when the logger has no such channel.
float64 cvt_secondary_speed_radps

# Bitmask of STATUS_* flags; 0 when every channel is valid.
uint16 channel_status
