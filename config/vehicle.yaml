# Vehicle parameters of the Baja (SI units). Read by the vehicle simulator node
# (--ros-args --params-file config/vehicle.yaml) and by the offline code through
# baja_control.params.load_params. Sources: see baja_sim/vehicle_params.py, where
# every key is declared with its unit, range and seed reference or assumption.
/**/vehicle_simulator:
  ros__parameters:
    mass:
      sprung_mass_kg: 251.71          # kg, seed Table 4-1
      cg_from_front_pivot_m: 0.6096   # m, seed Table 4-1
      cg_height_m: 0.3851             # m, seed Table 4-1
      roll_inertia_kgm2: 53.75        # kg m^2, seed eq. 54
      pitch_inertia_kgm2: 90.58       # kg m^2, seed eq. 55
      yaw_inertia_kgm2: 69.16         # kg m^2, seed eq. 56
      unsprung_mass_front_kg: 12.0    # kg, assumption (300 kg total, Ch. 4.2.4)
      unsprung_mass_rear_kg: 12.0     # kg, assumption
      wheel_spin_inertia_kgm2: 0.35   # kg m^2, assumption (21x7-10 wheel, ~6 kg)
    spring:
      piston_diameter_m: 0.0449       # m, seed eq. 57-58
      precharge_front_pa: 600000.0    # Pa, seed Ch. 4.2.3.2
      precharge_rear_pa: 500000.0     # Pa, seed Ch. 4.2.3.2
      stroke_m: 0.18                  # m, seed Ch. 4.2.3.2
      bump_stop_onset_m: 0.16         # m, seed Ch. 4.2.3.2
      gas_column_rear_m: 0.1977       # m, fitted: 1330 N at 0.08 m (seed Ch. 4.2.3.3), n = 1
      gas_column_front_m: 0.1977      # m, assumption: as the rear
      polytropic_exponent: 1.0        # 1, quasi-static curve as in the seed's ADAMS model
      rebound_stop_stiffness_n_per_m: 500000.0  # N/m, assumption ("sharp rise")
      bump_stop_stiffness_n_per_m: 200000.0     # N/m, assumption (beyond 0.16 m)
    mr_damper:
      max_current_a: 2.0              # A, seed Ch. 3.1
      continuous_current_a: 1.0       # A, seed Ch. 3.1
      coil_resistance_cold_ohm: 5.0   # ohm, seed Ch. 3.1
      coil_resistance_hot_ohm: 7.0    # ohm, seed Ch. 3.1
      supply_voltage_v: 12.0          # V, seed Ch. 3.1
      response_time_s: 0.015          # s, seed Ch. 3.1
      ambient_temperature_c: 25.0     # degC, assumption: ambient at which 5 ohm holds
      hot_temperature_c: 71.0         # degC, seed Ch. 3.1: maximum operating temperature
      thermal_time_constant_s: 30.0   # s, assumption: coil thermal time constant (0.92 kg damper)
      force_limits_n: [-2600.0, 2300.0]  # N, seed Ch. 5.3.3.2: force saturation (compression, tension)
    tyre:
      property_file: baja_razr.tir    # seed Appendix B
      damping_ramp_deflection_m: 0.004  # m, assumption: vertical damping ramped in (cubic step, Adams IMPACT-like)
      offset_fade_speed_mps: 1.0      # m/s, assumption: PAC89 zero-slip offsets fade out towards standstill
      normal_force_along_road_normal: false  # modelling choice (see the measurement below)
      vertical_damping_from: damping_ratio  # modelling choice: damping_ratio | property_file (the .tir's 3.1 N s/mm: zeta 1.5-1.7 on wheel hop)
      vertical_damping_ratio: 0.07    # 1, assumption within the drop test (Ch. 4.2.4: "several oscillations"; pneumatic tyres 0.05-0.1)
      large_slip_guard: true          # modelling choice: the PAC89 slip held at the peak (its Fx reverses beyond ~110 % slip)
      relaxation: true                # modelling choice: first-order lag of slip angle and slip ratio, the .tir's lateral
                                      # stiffness at work: sigma_y = cornering stiffness / LATERAL_STIFFNESS at the static load
                                      # (sigma_x as sigma_y, assumption: the .tir gives no longitudinal stiffness)
    geometry:
      wheelbase_m: 1.514              # m, measured rig: the pitch-inertia test's spring lever arm L_force = sqrt(I_O w^2 / k) = 1.514 m
                                      # from every run of Appendix A Table A-2 (1.5140-1.5145 m), the car pivoted at the front axle
                                      # (pivot R of the tilt test) and sprung at the rear axle (inference: Fig. 4-7 is missing)
      front_axle_from_front_pivot_m: 0.0  # m, assumption: pivot R on the front axle line
      track_front_m: 1.35             # m, seed Ch. 4.4.2
      track_rear_m: 1.35              # m, assumption: as the front
    installation:                     # installation ratio = lever x cos(inclination)
      unit_lever_ratio_front: 0.64    # 1, assumption: 30 % static sag -> ratio 0.580
      unit_inclination_front_deg: 25.0
      unit_lever_ratio_rear: 0.495    # 1, assumption: 30 % static sag -> ratio 0.429 (22 mm MR droop; seed ~24 mm, Ch. 5.3.1)
      unit_inclination_rear_deg: 30.0
      mr_lever_ratio_front: 0.247     # 1, assumption: 0.4 x unit ratio (73 mm vs 180 mm stroke)
      mr_inclination_front_deg: 20.0
      mr_lever_ratio_rear: 0.1825
      mr_inclination_rear_deg: 20.0
    suspension:                       # equivalent swing arms of the double wishbones (all 0: prismatic)
      roll_centre_height_front_m: 0.0   # m, static, above ground; Baja 0-0.30 (to be identified)
      roll_centre_height_rear_m: 0.0    # m
      camber_gain_front_deg_per_m: 0.0  # deg/m = 1 / swing-arm length; Baja 8-40 (to be identified)
      camber_gain_rear_deg_per_m: 0.0   # deg/m
      unit_ratio_gradient_front_per_m: 0.0  # 1/m, d(installation ratio)/d(travel), 0: constant
      unit_ratio_gradient_rear_per_m: 0.0   # 1/m
      mr_ratio_gradient_front_per_m: 0.0    # 1/m
      mr_ratio_gradient_rear_per_m: 0.0     # 1/m
      mr_stroke_m: 0.073              # m, seed Ch. 3.1 (enforced by stops with hard_points)
      mr_stop_stiffness_n_per_m: 200000.0  # N/m, assumption: as the unit's bump stop
      mr_stop_range_m: 0.01           # m, assumption: 10 mm elastomer bumper
      kinematics_model: swing_arm     # modelling choice: swing_arm (the equivalent swing arms above) | hard_points (below; the MR
                                      # ratio then comes from the points for the plant, from installation.* for the controller: see
                                      # docs/calibrate.md, "Hard points and the controller's ratio")
    hard_points_front:                # [x, y, z] m, left corner: x forward of the axle line, y left of the
                                      # centre line, z above level ground at the design position;
                                      # assumption: Baja-class layout (seed Ch. 4.1 gives no points), see
                                      # baja_sim/vehicle_params.py; the upper pivot 31 mm below the ball joint:
                                      # instant centre 1.24 m inboard (inside the track), roll centre ~0.17 m
      lower_inner_m: [0.0, 0.2, 0.203]      # wishbone pivot axes along x
      lower_outer_m: [0.0, 0.6, 0.17]
      upper_inner_m: [0.0, 0.25, 0.33]
      upper_outer_m: [0.0, 0.58, 0.36]
      tie_inner_m: [-0.07, 0.24, 0.2678]    # rack centred
      tie_outer_m: [-0.07, 0.6, 0.25]
      wheel_centre_m: [0.0, 0.675, 0.257]   # seed Ch. 4.4.2 track 1.35 m, Appendix B radius
      unit_body_m: [0.0, 0.2862, 0.7547]
      unit_arm_m: [0.0, 0.47, 0.3605]
      unit_on_upper: true             # seed Ch. 4.3: front unit on the upper wishbone
      mr_body_m: [0.0, 0.2287, 0.4026]      # the 73 mm MR stroke spans the unit's whole 180 mm
      mr_arm_m: [0.0, 0.306, 0.1942]
      mr_on_upper: false              # assumption
      unit_extended_length_m: 0.5     # m, assumption (180 mm stroke)
      mr_extended_length_m: 0.25      # m, seed Ch. 3.1
    hard_points_rear:                 # as the front; the unit on the lower wishbone (seed Ch. 4.3)
      lower_inner_m: [0.0, 0.2, 0.203]
      lower_outer_m: [0.0, 0.6, 0.17]
      upper_inner_m: [0.0, 0.25, 0.33]
      upper_outer_m: [0.0, 0.58, 0.36]
      tie_inner_m: [-0.07, 0.24, 0.2678]    # toe link
      tie_outer_m: [-0.07, 0.6, 0.25]
      wheel_centre_m: [0.0, 0.675, 0.257]
      unit_body_m: [0.0, 0.1995, 0.5618]
      unit_arm_m: [0.0, 0.417, 0.1851]
      unit_on_upper: false
      mr_body_m: [0.0, 0.2007, 0.4054]
      mr_arm_m: [0.0, 0.278, 0.1966]
      mr_on_upper: false
      unit_extended_length_m: 0.5
      mr_extended_length_m: 0.25
    passive_damper:                   # axial force [N] vs stroke velocity [m/s], tension positive
      velocities_mps: [-1.0, -0.5, -0.25, -0.1, -0.02, 0.0, 0.02, 0.1, 0.25, 0.5, 1.0]
      forces_front_n: [-1000.0, -650.0, -420.0, -250.0, -60.0, 0.0, 60.0, 400.0, 750.0, 1250.0, 2000.0]
      forces_rear_n: [-1000.0, -650.0, -420.0, -250.0, -60.0, 0.0, 60.0, 400.0, 750.0, 1250.0, 2000.0]
      # CALIBRATION: the curve shape is assumed (Fig. 4-19 is not in the text), its scale is
      # the one free number, set so the passive baseline (c_fac = 1) on the measured Belgian
      # block at 25 km/h gives the seed's BS 6841 Wb RMS at the CoM (measured 2.1, seed sim
      # 2.047 m/s^2). Sweep (20 s, 25 km/h): scale 1.0 -> 1.80, 1.25 -> ~2.1, 1.5 -> 2.38 m/s^2.
      # That sweep, and the figures below, are on the road spec belgian_block:mirror,rigid_disc
      # (mirror-repeated patch, rigid-disc contact); the default road (PSD continuation,
      # tandem-cam contact) gives lower figures at the same scale. `baja calibrate` fits the
      # scale with the other unknown parameters (config/calibration/parameters.yaml).
      # Result with 1.25 (front wheels spinning on their axles by Kane, rolling resistance on
      # the wheel, tyre damping ramped in over 4 mm): Wb = 2.19 m/s^2 at 25 km/h. Lowering
      # c_fac lowers Wb to a minimum near 0.05-0.075 and it rises again at 0 (the seed's trend,
      # Ch. 5.2.2.1), but the minimum is 0.36-0.39 m/s^2, not the seed's 0.95.
      # Wheel RMS after the seed's 20 Hz low-pass of measured data (Ch. 4.5), key
      # wheel_rms_lp20hz: 27.1 / 28.0 / 31.1 / 31.1 at 25 km/h (seed measured 18.7 / 25.4 /
      # 27.9 / 27.6, seed sim RR 31.25).
      # Unfiltered wheel RMS is 90-100 m/s^2: the ASAM Belgian block (21 mm RMS) exceeds the
      # tyre's 7-11 mm static deflection (an independent quarter car shows the same), so the
      # wheels hop. Separation (deflection <= 0) 9 / 10 / 26 / 25 %; contact loss (Fz < 10 N)
      # 39 / 36 / 58 / 55 %: the rest is the tyre damping on the rising cobble edges pulling
      # the load to zero while the tyre is still deflected by more than the 4 mm ramp.
      # Normal force along the envelope normal instead of vertical (tyre.normal_force_along_
      # road_normal): Wb 2.16, wheels 26.5 / 27.9 / 30.8 / 30.7, separation 9 / 10 / 26 / 25 %:
      # 1.4 % on Wb, under 0.6 m/s^2 on the wheels, so it stays off (vertical).
      curve_scale: 1.25               # 1, CALIBRATED (see above)
      c_fac: 1.0                      # 1, seed Ch. 5.1 passive damping factor
    steering:
      steering_arm_m: 0.07            # m, the tie-rod arm of hard_points_front (tie_outer_m 70 mm behind the ball joints; Baja 50-100 mm)
      ackermann_fraction: 0.5         # 1, assumption
      rack_limit_m: 0.045             # m, assumption
    drive:                            # rear axle, no differential (seed Ch. 4.1)
      mode: prescribed_speed          # modelling choice: prescribed_speed (the seed's input) | torque
      engine_power_w: 7500.0          # W, seed Ch. 4.1
      driveline_efficiency: 0.85      # 1, assumption: belt CVT + gears
      max_axle_torque_nm: 440.0       # N m, assumption: ~19 N m x CVT low ~3.9 x hub ~7 x 0.85
      axle_inertia_kgm2: 1.7          # kg m^2, assumption: two wheels + reflected driveline
      speed_gain_n_per_mps: 600.0     # N s/m, assumption: driver's P gain (0.5 s speed response)
      speed_integral_gain_n_per_m: 300.0  # N/m, assumption: driver's I gain (2 s reset)
    mr_plant:
      current_time_constant_s: 0.005  # s, assumption: 3 tau = 15 ms response (seed Ch. 3.1)
      bouc_wen_table: table_3_7       # seed Table 3-7
    sensors:                          # base_link positions relative to the sprung CoM [m]
      accel_front_middle_m: [0.85, 0.0, 0.05]
      accel_rear_left_m: [-0.8, 0.35, 0.1]
      accel_rear_middle_m: [-0.8, 0.0, 0.1]
      gyro_m: [0.0, 0.0, 0.75]
      imu_m: [-0.6, 0.0, 0.2]
    integration:
      step_s: 0.001                   # s, RK4 fixed step (<= 1 ms)
      slip_speed_floor_mps: 3.0       # m/s, slip definitions floor
