# SYNTHETIC sample: the perturbed vehicle the sample was generated with (rear passive damper x 1.6)
/**/vehicle_simulator:
  ros__parameters:
    mass:
      sprung_mass_kg: 251.71
      cg_from_front_pivot_m: 0.6096
      cg_height_m: 0.3851
      roll_inertia_kgm2: 53.75
      pitch_inertia_kgm2: 90.58
      yaw_inertia_kgm2: 69.16
      unsprung_mass_front_kg: 12.0
      unsprung_mass_rear_kg: 12.0
      wheel_spin_inertia_kgm2: 0.35
    mr_damper:
      max_current_a: 2.0
      continuous_current_a: 1.0
      coil_resistance_cold_ohm: 5.0
      coil_resistance_hot_ohm: 7.0
      supply_voltage_v: 12.0
      response_time_s: 0.015
      ambient_temperature_c: 25.0
      hot_temperature_c: 71.0
      thermal_time_constant_s: 30.0
      force_limits_n:
      - -2600.0
      - 2300.0
    geometry:
      wheelbase_m: 1.514
      front_axle_from_front_pivot_m: 0.0
      track_front_m: 1.35
      track_rear_m: 1.35
    installation:
      unit_lever_ratio_front: 0.64
      unit_inclination_front_deg: 25.0
      unit_lever_ratio_rear: 0.495
      unit_inclination_rear_deg: 30.0
      mr_lever_ratio_front: 0.247
      mr_inclination_front_deg: 20.0
      mr_lever_ratio_rear: 0.1825
      mr_inclination_rear_deg: 20.0
    passive_damper:
      velocities_mps:
      - -1.0
      - -0.5
      - -0.25
      - -0.1
      - -0.02
      - 0.0
      - 0.02
      - 0.1
      - 0.25
      - 0.5
      - 1.0
      forces_front_n:
      - -1000.0
      - -650.0
      - -420.0
      - -250.0
      - -60.0
      - 0.0
      - 60.0
      - 400.0
      - 750.0
      - 1250.0
      - 2000.0
      forces_rear_n:
      - -1600.0
      - -1040.0
      - -672.0
      - -400.0
      - -96.0
      - 0.0
      - 96.0
      - 640.0
      - 1200.0
      - 2000.0
      - 3200.0
      curve_scale: 1.25
      c_fac: 1.0
    sensors:
      accel_front_middle_m:
      - 0.85
      - 0.0
      - 0.05
      accel_rear_left_m:
      - -0.8
      - 0.35
      - 0.1
      accel_rear_middle_m:
      - -0.8
      - 0.0
      - 0.1
      gyro_m:
      - 0.0
      - 0.0
      - 0.75
      imu_m:
      - -0.6
      - 0.0
      - 0.2
    spring:
      piston_diameter_m: 0.0449
      precharge_front_pa: 600000.0
      precharge_rear_pa: 500000.0
      stroke_m: 0.18
      bump_stop_onset_m: 0.16
      gas_column_rear_m: 0.1977
      gas_column_front_m: 0.1977
      polytropic_exponent: 1.0
      rebound_stop_stiffness_n_per_m: 500000.0
      bump_stop_stiffness_n_per_m: 200000.0
    tyre:
      property_file: baja_razr.tir
      damping_ramp_deflection_m: 0.004
      offset_fade_speed_mps: 1.0
      vertical_damping_from: damping_ratio
      vertical_damping_ratio: 0.07
      large_slip_guard: true
      relaxation: true
      normal_force_along_road_normal: false
    suspension:
      roll_centre_height_front_m: 0.0
      roll_centre_height_rear_m: 0.0
      camber_gain_front_deg_per_m: 0.0
      camber_gain_rear_deg_per_m: 0.0
      unit_ratio_gradient_front_per_m: 0.0
      unit_ratio_gradient_rear_per_m: 0.0
      mr_ratio_gradient_front_per_m: 0.0
      mr_ratio_gradient_rear_per_m: 0.0
      mr_stroke_m: 0.073
      mr_stop_stiffness_n_per_m: 200000.0
      mr_stop_range_m: 0.01
      kinematics_model: swing_arm
    hard_points_front:
      lower_inner_m:
      - 0.0
      - 0.2
      - 0.203
      lower_outer_m:
      - 0.0
      - 0.6
      - 0.17
      upper_inner_m:
      - 0.0
      - 0.25
      - 0.33
      upper_outer_m:
      - 0.0
      - 0.58
      - 0.36
      tie_inner_m:
      - -0.07
      - 0.24
      - 0.2678
      tie_outer_m:
      - -0.07
      - 0.6
      - 0.25
      wheel_centre_m:
      - 0.0
      - 0.675
      - 0.257
      unit_body_m:
      - 0.0
      - 0.2862
      - 0.7547
      unit_arm_m:
      - 0.0
      - 0.47
      - 0.3605
      unit_on_upper: true
      mr_body_m:
      - 0.0
      - 0.2287
      - 0.4026
      mr_arm_m:
      - 0.0
      - 0.306
      - 0.1942
      mr_on_upper: false
      unit_extended_length_m: 0.5
      mr_extended_length_m: 0.25
    hard_points_rear:
      lower_inner_m:
      - 0.0
      - 0.2
      - 0.203
      lower_outer_m:
      - 0.0
      - 0.6
      - 0.17
      upper_inner_m:
      - 0.0
      - 0.25
      - 0.33
      upper_outer_m:
      - 0.0
      - 0.58
      - 0.36
      tie_inner_m:
      - -0.07
      - 0.24
      - 0.2678
      tie_outer_m:
      - -0.07
      - 0.6
      - 0.25
      wheel_centre_m:
      - 0.0
      - 0.675
      - 0.257
      unit_body_m:
      - 0.0
      - 0.1995
      - 0.5618
      unit_arm_m:
      - 0.0
      - 0.417
      - 0.1851
      unit_on_upper: false
      mr_body_m:
      - 0.0
      - 0.2007
      - 0.4054
      mr_arm_m:
      - 0.0
      - 0.278
      - 0.1966
      mr_on_upper: false
      unit_extended_length_m: 0.5
      mr_extended_length_m: 0.25
    steering:
      steering_arm_m: 0.07
      ackermann_fraction: 0.5
      rack_limit_m: 0.045
    drive:
      mode: prescribed_speed
      engine_power_w: 7500.0
      driveline_efficiency: 0.85
      max_axle_torque_nm: 440.0
      axle_inertia_kgm2: 1.7
      speed_gain_n_per_mps: 600.0
      speed_integral_gain_n_per_m: 300.0
    mr_plant:
      current_time_constant_s: 0.005
      bouc_wen_table: table_3_7
    integration:
      step_s: 0.001
      slip_speed_floor_mps: 3.0
