# Control parameters of the Baja (SI units), ROS 2 parameter-file layout.
# Read by the system-controller and damper-controller nodes (--ros-args --params-file
# config/control.yaml) and offline through baja_control.params.load_params. Every key is
# declared with unit, range and source in baja_control/control/params.py,
# baja_control/damper_controller/params.py and baja_sim/sensors/params.py; the comment
# above each value repeats its [unit] and source. "study" is the dissertation "Controllable
# suspension design using magnetorheological fluid" (University of Pretoria); chapter, table
# and equation numbers are its own.

/**/system_controller:
  ros__parameters:
    # [s] study Ch. 4.4.1: 100 Hz sampling
    period_s: 0.01
    law:
      # [-] study Ch. 2.4.1 (eq. 1-8), Ch. 5.4 (decision strategy)
      law: skyhook
      # [N s/m] study Ch. 5.2.2.1: skyhook G = 1200 N s/m at c_fac = 0 is the ride optimum
      gain_nspm: 1200.0
      # [1] study eq. 8: a = 1 pure skyhook, a = 0 pure groundhook
      bias: 1.0
      # [-] study eq. 60: conditions on the damper's own relative velocity (used by the study for handling); eq. 7 uses the vertical relative velocity
      use_damper_velocity: false
      # [N s/m] assumption: 2-state high damping, about the study's RD-8041-1 force range (1.7 kN) over 0.5 m/s (Ch. 3.1); study Ch. 2.4.1.3 gives no value
      on_damping_nspm: 3000.0
      # [N s/m] assumption: 2-state low damping = MR off (0 A), study Ch. 2.4.1.3
      off_damping_nspm: 0.0
    share:
      # [-] study eq. 59: F_MR,z = F_SA,z - F_d,z, floored at 0
      subtract_passive: true
      # [-] study Ch. 5.3.2: an MR damper cannot deliver an active force; a share whose sign opposes the (estimated) damper velocity is set to 0
      dissipative_only: true
    decision:
      # [N s/m] study Ch. 5.4: ride mode with MR dampers 'off' (7.5 % passive); a low skyhook gain is allowed
      ride_gain_nspm: 0.0
      # [N s/m] study Ch. 5.3.2: handling gains studied 4000 and 8000 N s/m
      handling_gain_nspm: 4000.0
      # [-] study eq. 60 (handling variant of the conditions)
      handling_uses_damper_velocity: true
      # [m/s^2] assumption: about 0.4 g; the study's lane change reaches 0.91 g (Ch. 5.3.2), the Belgian paving run stays straight
      lateral_accel_on_mps2: 4.0
      # [m/s^2] assumption: hysteresis, about 60 % of the on threshold
      lateral_accel_off_mps2: 2.5
      # [rad/s] assumption: 20 deg/s; the study's lane change reaches 62 deg/s (Ch. 5.3.2)
      yaw_rate_on_radps: 0.35
      # [rad/s] assumption: hysteresis
      yaw_rate_off_radps: 0.2
      # [m/s] assumption: the study's lane change rack input (20 mm, 1.8 s period) peaks at 0.070 m/s (Ch. 5.3.2); a steering rate anticipates a_y and yaw
      rack_rate_on_mps: 0.05
      # [m/s] assumption: hysteresis
      rack_rate_off_mps: 0.02
      # [Hz] assumption: low-pass of the indicators so road noise (>> 2 Hz on the Belgian paving) does not trigger handling; manoeuvres are below 1 Hz
      indicator_cutoff_hz: 2.0
      # [s] assumption: stay in handling this long after the indicators settle
      exit_hold_s: 0.5
      # [s] assumption: bounds the switching rate to 2 switches/s
      min_dwell_s: 0.5
    estimator:
      # [Hz] assumption: corner of the 2nd-order high-pass around the integration, well below the body modes (1-3 Hz; phase lead 15 deg at 1.5 Hz); removes bias and tilt
      body_velocity_highpass_hz: 0.2
      # [Hz] assumption: complementary filter crossover between the integrated wheel accelerometer (above) and body velocity minus string-pot relative velocity (below); wheel hop is near 10 Hz, and a 0.1 m/s^2 bias costs only 8 mm/s
      wheel_crossover_hz: 2.0
      # [Hz] study Ch. 4.4.1: measured data low-pass filtered at 20 Hz; at or above half the sample rate the derivative is not filtered again
      derivative_cutoff_hz: 20.0
      # [s] the 20 Hz 2nd-order Butterworth's low-frequency group delay sqrt(2)/(2 pi 20 Hz) = 11 ms (study Ch. 4.4.1 filter), compensated by extrapolating with the measured accelerations; 0 = off
      delay_compensation_s: 0.011
      # [m/s^2] standard gravity
      gravity_mps2: 9.80665

/**/damper_controller:
  ros__parameters:
    # [s] study Ch. 4.4.1: 100 Hz
    period_s: 0.01
    watchdog:
      # [-] assumption: 0 A = soft (the 0 A passive force, study Ch. 5.4 ride mode) or a fixed 'handling' current (study Ch. 5.4: constant current for handling)
      fail_safe_mode: soft
      # [A] assumption: a constant current giving about the study's 20 % passive-equivalent handling damping (Ch. 5.4); within the 1 A continuous rating
      handling_current_a: 0.5
      # [s] assumption: 3 missed 100 Hz demands (study Ch. 4.4.1) plus margin; must exceed period_s (a demand is one period old when the next is due) plus the sensor-to-demand latency
      stale_timeout_s: 0.035
      # [N] assumption: plausibility bound, not a capacity: the laws' axial demand legitimately exceeds the damper's 2.65 kN (study Ch. 3.1; the current then saturates at I_max) because the MR installation ratio is small (0.17 rear: a 1.4 kN vertical skyhook demand is 8.2 kN axial); 8000 N s/m (the highest gain studied, study Ch. 5.3.2) x 2 m/s / 0.17 is 94 kN, so a larger demand means a fault upstream
      max_abs_force_n: 100000.0
      # [m/s] assumption: far beyond the 1.005 m/s peak of the study's damper tests (Ch. 4.2.3.3)
      max_abs_velocity_mps: 5.0
      # [N] study Ch. 5.2.3: a zero demand switches the current off; demands below this are zero
      zero_demand_n: 1.0
      # [s] assumption: the damper driver publishes damper/feedback at 10 Hz or faster; two of its periods: older feedback no longer limits the coils (the model's limits alone then)
      feedback_max_age_s: 0.2

/**/sensor_emulator:
  ros__parameters:
    # [Hz] study Ch. 4.4.1: 100 Hz
    sample_rate_hz: 100.0
    # [Hz] study Ch. 4.4.1: data low-pass filtered at 20 Hz
    lowpass_hz: 20.0
    # [1] assumption: 2nd-order Butterworth (the study gives only the cut-off); 0 = none
    lowpass_order: 2
    # [1] assumption: random seed of noise and biases
    seed: 1
    body_accel:
      # [m/s^2] assumption: MEMS +-8 g accelerometer, 50 mg bias, 5 mg rms noise in 20 Hz
      noise_std: 0.05
      # [m/s^2] assumption: MEMS +-8 g accelerometer, 50 mg bias, 5 mg rms noise in 20 Hz
      bias_std: 0.05
      # [m/s^2] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.0025
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    wheel_accel:
      # [m/s^2] assumption: +-50 g accelerometer on the upright
      noise_std: 0.2
      # [m/s^2] assumption: +-50 g accelerometer on the upright
      bias_std: 0.2
      # [m/s^2] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.01
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    string_pot:
      # [m] assumption: string pot, 0.2 mm noise; an offset is irrelevant to a derivative
      noise_std: 0.0002
      # [m] assumption: string pot, 0.2 mm noise; an offset is irrelevant to a derivative
      bias_std: 0.0
      # [m] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 1.0e-05
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    rack_pot:
      # [m] assumption: string pot at the steering rack
      noise_std: 0.0001
      # [m] assumption: string pot at the steering rack
      bias_std: 0.0
      # [m] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 1.0e-05
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    gyro:
      # [rad/s] assumption: MEMS gyro, 0.3 deg/s bias
      noise_std: 0.003
      # [rad/s] assumption: MEMS gyro, 0.3 deg/s bias
      bias_std: 0.005
      # [rad/s] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.0001
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    imu_angle:
      # [rad] assumption: IMU attitude, 0.3 deg bias
      noise_std: 0.002
      # [rad] assumption: IMU attitude, 0.3 deg bias
      bias_std: 0.005
      # [rad] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.0001
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    imu_rate:
      # [rad/s] assumption: IMU rates
      noise_std: 0.003
      # [rad/s] assumption: IMU rates
      bias_std: 0.005
      # [rad/s] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.0001
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    imu_accel:
      # [m/s^2] assumption: IMU accelerometer
      noise_std: 0.05
      # [m/s^2] assumption: IMU accelerometer
      bias_std: 0.05
      # [m/s^2] assumption: 16-bit eDAQ conversion over the sensor range (study Ch. 4.4.1)
      quantum: 0.0025
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    vbox:
      # [m/s] assumption: GPS speed over ground of the 0.1 km/h accuracy class, unbiased
      noise_std: 0.03
      # [m/s] assumption: GPS speed over ground of the 0.1 km/h accuracy class, unbiased
      bias_std: 0.0
      # [m/s] assumption: the VBox's 0.01 km/h speed resolution
      quantum: 0.002777777777777778
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
    cvt_speed:
      # [rad/s] assumption: optical pulse pick-up, ~5 rpm rms noise, no offset
      noise_std: 0.5
      # [rad/s] assumption: optical pulse pick-up, ~5 rpm rms noise, no offset
      bias_std: 0.0
      # [rad/s] assumption: 1 rpm resolution of the logged speed
      quantum: 0.10471975511965977
      # [1] assumption: same-sample acquisition; set > 0 to study latency
      latency_samples: 0
      # [1] assumption: the hub-reduction gearbox's fixed ratio, CVT secondary / rear axle speed (study Ch. 4.5 uses it, gives no value; Baja gearboxes 7-10:1)
      reduction_ratio: 8.0
