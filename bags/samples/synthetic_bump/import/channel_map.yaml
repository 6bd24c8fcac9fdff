# Channel map of the baseline-test instrumentation of the study (the dissertation
# "Controllable suspension design using magnetorheological fluid", University of Pretoria; Ch. 4.4.1, Table 4-2): eDAQ at 100 Hz (24 channels: 5 string pots, 7 accelerometers = 13 axes, roof gyro 3, laser body
# height, CVT secondary speed, VBox speed) plus the IMU's 9 variables.
#
# The study gives the channels and the rate, not the logger's column names, units or mounting
# signs: the column names and units below are ASSUMPTIONS in the style of an eDAQ/IMU CSV
# export (pots and laser in mm, accelerations in g, rates in deg/s, angles in deg, CVT in rpm,
# VBox in km/h). Another logger only needs its own map with the same channel names.
#
# Conversion (baja_sim/bag/channel_map.py): si = sign * factor(unit) * (scale * raw + offset).
# Signs map each sensor onto the project conventions (REP-103: x forward, y left, z up;
# damper stroke positive in EXTENSION -- the study plots compression negative, Ch. 4.5.1, so
# the pots keep sign +1; rack positive left). Accelerometers read specific force (+1 g up at rest).
#
# cvt_reduction_ratio: CVT secondary speed / rear axle speed. The study uses "the fixed
# reduction ratio" (Ch. 4.5.1) without its value: 8.0 is an ASSUMPTION (Baja-class hub
# reduction gearbox, 7-10:1). Only used when the validation speed comes from the CVT.
channel_map:
  name: seed_edaq
  description: "Baja baseline instrumentation, seed Table 4-2 (eDAQ 100 Hz + IMU)"
  sample_rate_hz: 100.0
  max_gap_factor: 1.5
  cvt_reduction_ratio: 8.0
  time: {column: Time, unit: s}
  columns:
    # string pot at the FL MR damper mount, extension +
    - {column: MRD_FL, channel: damper_stroke_fl, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
    # string pot at the FR MR damper mount, extension +
    - {column: MRD_FR, channel: damper_stroke_fr, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
    # string pot at the RL MR damper mount, extension +
    - {column: MRD_RL, channel: damper_stroke_rl, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
    # string pot at the RR MR damper mount, extension +
    - {column: MRD_RR, channel: damper_stroke_rr, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
    # rack string pot; assumption: mounted so that it reads + for a right steer -> sign -1
    - {column: RACK, channel: steering_rack, unit: mm, scale: 1.0, offset: 0.0, sign: -1}
    # body accelerometer front_middle, x
    - {column: ACC_FM_X, channel: body_accel_front_middle_x, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer front_middle, y
    - {column: ACC_FM_Y, channel: body_accel_front_middle_y, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer front_middle, z
    - {column: ACC_FM_Z, channel: body_accel_front_middle_z, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_left, x
    - {column: ACC_RL_X, channel: body_accel_rear_left_x, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_left, y
    - {column: ACC_RL_Y, channel: body_accel_rear_left_y, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_left, z
    - {column: ACC_RL_Z, channel: body_accel_rear_left_z, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_middle, x
    - {column: ACC_RM_X, channel: body_accel_rear_middle_x, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_middle, y
    - {column: ACC_RM_Y, channel: body_accel_rear_middle_y, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # body accelerometer rear_middle, z
    - {column: ACC_RM_Z, channel: body_accel_rear_middle_z, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # FL upright accelerometer, vertical
    - {column: ACC_WFL_Z, channel: wheel_accel_fl, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # FR upright accelerometer, vertical
    - {column: ACC_WFR_Z, channel: wheel_accel_fr, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # RL upright accelerometer, vertical
    - {column: ACC_WRL_Z, channel: wheel_accel_rl, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # RR upright accelerometer, vertical
    - {column: ACC_WRR_Z, channel: wheel_accel_rr, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # roof gyroscope roll rate
    - {column: GYRO_ROLL, channel: gyro_roll_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # roof gyroscope pitch rate
    - {column: GYRO_PITCH, channel: gyro_pitch_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # roof gyroscope yaw rate
    - {column: GYRO_YAW, channel: gyro_yaw_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # laser displacement sensor: body height above ground
    - {column: LASER_H, channel: body_height, unit: mm, scale: 1.0, offset: 0.0, sign: 1}
    # optical sensor at the CVT secondary
    - {column: CVT_SEC, channel: cvt_secondary_speed, unit: rpm, scale: 1.0, offset: 0.0, sign: 1}
    # VBox absolute speed
    - {column: VBOX_V, channel: vbox_speed, unit: km/h, scale: 1.0, offset: 0.0, sign: 1}
    # IMU roll angle
    - {column: IMU_ROLL, channel: imu_roll, unit: deg, scale: 1.0, offset: 0.0, sign: 1}
    # IMU pitch angle
    - {column: IMU_PITCH, channel: imu_pitch, unit: deg, scale: 1.0, offset: 0.0, sign: 1}
    # IMU yaw angle
    - {column: IMU_YAW, channel: imu_yaw, unit: deg, scale: 1.0, offset: 0.0, sign: 1}
    # IMU roll rate
    - {column: IMU_P, channel: imu_roll_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # IMU pitch rate
    - {column: IMU_Q, channel: imu_pitch_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # IMU yaw rate
    - {column: IMU_R, channel: imu_yaw_rate, unit: deg/s, scale: 1.0, offset: 0.0, sign: 1}
    # IMU specific force x
    - {column: IMU_AX, channel: imu_accel_x, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # IMU specific force y
    - {column: IMU_AY, channel: imu_accel_y, unit: g, scale: 1.0, offset: 0.0, sign: 1}
    # IMU specific force z
    - {column: IMU_AZ, channel: imu_accel_z, unit: g, scale: 1.0, offset: 0.0, sign: 1}
  ignore: []
