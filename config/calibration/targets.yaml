# Targets of `baja calibrate`: the MEASURED figures of the car and the dissertation's passive
# ride study (Ch. 5.2.2.1: Wb over c_fac and its optimum, without control). Every controlled
# result (skyhook, groundhook, hybrid in ride; the lane change and the slalom with control;
# the trend checks, the lane change's yaw rates among them) is held out: it is the
# validation, `baja report seed --vehicle`. sigma = the tolerance a
# residual is divided by, with why. Not usable as targets: the bump test (seed Ch. 4.5.1)
# states only how far the ADAMS model was from the measurement (pitch rate within 13-16 %,
# damper deflection 0.3-19.7 %), not the measured peaks themselves (Fig. 4-32..4-35 missing).
targets:
  - {name: ride_wb, experiment: ride, metric: weighted_rms_wb_lp20hz, value: 2.1, sigma: 0.1, unit: m/s^2, source: "seed Ch. 5.2.1: measured BS 6841 Wb at the CoM, Belgian paving 23-26 km/h, 20 Hz low-pass (Ch. 4.5); sigma: our Wb moves +-4 % over that speed range"}
  - {name: wheel_front, experiment: ride, metric: "wheel_rms_lp20hz_axle[0]", value: 22.05, sigma: 3.0, unit: m/s^2, source: "seed Ch. 5.2.1 measured FL 18.7 / FR 25.4, 20 Hz low-pass: their mean (per axle: the model's road is the ASAM Belgian block, not the seed's Gerotek track, so its left/right difference cannot be the measured one); sigma: half the measured front left/right difference (6.7 m/s^2 on a symmetric car)"}
  - {name: wheel_rear, experiment: ride, metric: "wheel_rms_lp20hz_axle[1]", value: 27.75, sigma: 3.0, unit: m/s^2, source: "seed Ch. 5.2.1 measured RL 27.9 / RR 27.6: their mean; sigma as wheel_front"}
  - {name: slalom_ay, experiment: slalom, metric: lateral_accel_max_g, value: 0.85, sigma: 0.05, unit: g, source: "seed Ch. 5.3.1 measured maximum ('approximately 0.85 g')"}
  - {name: slalom_ax, experiment: slalom, metric: longitudinal_accel_max_g, value: 0.3, sigma: 0.05, unit: g, source: "seed Ch. 5.3.1 measured maximum (the measured speed varied; ours is constant)"}
  - {name: slalom_yaw_rate, experiment: slalom, metric: yaw_rate_max_deg_s, value: 75.0, sigma: 7.5, unit: deg/s, source: "seed Ch. 5.3.1 measured ('approximately 75 deg/s'); sigma 10 %"}
  - {name: slalom_contact_loss_RL, experiment: slalom, metric: "rebound_stop_pct[2]", value: 23.0, sigma: 5.0, unit: "%", source: "seed Ch. 5.3.1: 'contact loss' estimated from the measured rear MR damper extension staying at its maximum (about 0.024 m, the unit on its rebound stop) 'for long durations' (Ch. 4.5.2: 'indicated by extension of the rear dampers that remain constant when the piston reaches the rebound stops'): our rebound_stop_pct, the time share the unit is fully extended (with the gas preload it tops out when the corner's sprung load falls below the preload at the wheel, before the tyre leaves the road)"}
  - {name: slalom_contact_loss_RR, experiment: slalom, metric: "rebound_stop_pct[3]", value: 10.0, sigma: 5.0, unit: "%", source: "seed Ch. 5.3.1: estimated as RL"}
  - {name: slalom_rebound_FL, experiment: slalom, metric: "rebound_stop_pct[0]", value: 0.0, sigma: 5.0, unit: "%", source: "seed Ch. 4.5.2: the measured data show no front contact loss ('loss of contact of the front wheels, which is not present in the measured data'); only the rear dampers plateau (Ch. 5.3.1); sigma as the rear"}
  - {name: slalom_rebound_FR, experiment: slalom, metric: "rebound_stop_pct[1]", value: 0.0, sigma: 5.0, unit: "%", source: "seed Ch. 4.5.2, as slalom_rebound_FL"}
  - {name: rear_mr_droop, experiment: static, metric: rear_mr_droop_m, value: 0.024, sigma: 0.002, unit: m, source: "seed Ch. 5.3.1 / Fig. 5-14: rear MR damper extension at the rebound stop 'approximately 0.024 m' from rest"}
  - {name: total_mass, experiment: static, metric: total_mass_kg, value: 300.0, sigma: 5.0, unit: kg, source: "seed Ch. 4.2.4: about 300 kg (0.7358 kN per tyre)"}
  - {name: passive_20_wb, experiment: "ride@0.2", metric: weighted_rms_wb, value: 1.028, sigma: 0.05, unit: m/s^2, source: "Ch. 5.2.2.1 / Fig. 5-35: the passive ride study, Wb at the CoM with 20 % of the baseline damping (simulated, unfiltered); sigma 5 %: that model met the measured baseline within 2.5 % (2.047 vs 2.1) on the measured track, ours runs the ASAM block"}
  - {name: passive_7_5_wb, experiment: "ride@0.075", metric: weighted_rms_wb, value: 0.9533, sigma: 0.05, unit: m/s^2, source: "Ch. 5.2.2.1: the passive optimum, Wb 0.9533 m/s^2 at 7.5 % damping (simulated); sigma as passive_20_wb"}
  - {name: passive_optimum_c_fac, experiment: passive_optimum, metric: c_fac, value: 0.075, sigma: 0.025, unit: "1", source: "Ch. 5.2.2.1: 'an optimal point occurring at approximately 7.5 %' (below it wheel hop raises Wb again); sigma one step of the study's grid (2.5 %)"}
