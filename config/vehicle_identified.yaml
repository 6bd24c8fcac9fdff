# The model it was fitted on: 20 s rides on belgian_block:stones, seed 0; hard points, tyre zeta 0.07, slip relaxation, large-slip guard (set below, so the car loads as fitted whatever the base's modelling choices).
# Search: DE popsize 2 (32 per generation) x 12 generations, least-squares polish 4 evaluations. Its ensemble: config/vehicle_identified.ensemble.json. Validation: baja report study --vehicle config/vehicle_identified.yaml
# Identified by `baja calibrate --popsize 2 --maxiter 12 --polish-nfev 4` against the measured figures and the passive ride study of the dissertation, among buildable and drivable cars (chi^2 92.986 over 15 targets; base 172.677).
# Load after config/vehicle.yaml (later files win), or: baja report study --vehicle THIS_FILE.
# 'undetermined' = the measured figures do not fix the value (it stays a stated assumption).
# Derived fitted keys: passive_damper.rear_scale -> identified 1 1 in [0.5, 2] (weak, 1-sigma 0.315 = 0.73 x prior; good fits 1..1); passive_damper.rebound_ratio -> identified 2.0681 1 in [1, 4] (weak, 1-sigma 0.646 = 0.75 x prior; good fits 2.068..2.068); spring.front_gas_column_ratio -> identified 1.2419 1 in [0.8, 2.5] (weak, 1-sigma 0.358 = 0.73 x prior; good fits 1.242..1.327)
/vehicle_simulator:
  ros__parameters:
    mass:
      unsprung_mass_front_kg: 7.5919047  # identified 7.5919 kg in [7, 18] (weak, 1-sigma 1.39 = 0.44 x prior; good fits 7.042..8.142)
      unsprung_mass_rear_kg: 14.351041  # identified 14.351 kg in [8, 20] (weak, 1-sigma 1.7 = 0.49 x prior; good fits 14.35..14.35)
    passive_damper:
      forces_front_n: [-929.23422, -604.00224, -390.27837, -232.30855, -55.754053, 0.0, 64.569297, 430.46198, 807.11621, 1345.1937, 2152.3099]  # follows from: passive_damper.rear_scale, passive_damper.rebound_ratio
      forces_rear_n: [-929.23422, -604.00224, -390.27837, -232.30855, -55.754053, 0.0, 64.569297, 430.46198, 807.11621, 1345.1937, 2152.3099]  # follows from: passive_damper.rear_scale, passive_damper.rebound_ratio
      curve_scale: 1.25  # identified 1.25 1 in [0.5, 3] (determined, 1-sigma 0.235 = 0.33 x prior; good fits 1.25..1.25)
    spring:
      gas_column_front_m: 0.24551513  # follows from: spring.front_gas_column_ratio
    suspension:
      kinematics_model: hard_points  # the model the fit ran on
    tyre:
      relaxation: true  # the model the fit ran on
      vertical_damping_ratio: 0.07  # identified 0.07 1 in [0.05, 0.1] (undetermined, 1-sigma 0.0139 = 0.96 x prior; good fits 0.07..0.07505)
    hard_points_front:
      upper_inner_m: [0.0, 0.25, 0.31865909]  # [2] identified 0.31866 m in [0.3, 0.37] (undetermined, 1-sigma 0.0202 = 1.00 x prior; good fits 0.3187..0.3187)
      unit_arm_m: [0.0, 0.49363043, 0.3605]  # [1] identified 0.49363 m in [0.4, 0.54] (weak, 1-sigma 0.0267 = 0.66 x prior; good fits 0.4936..0.5006)
      mr_arm_m: [0.0, 0.306, 0.1942]  # [1] identified 0.306 m in [0.27, 0.34] (undetermined, 1-sigma 0.0202 = 1.00 x prior; good fits 0.2792..0.306)
    hard_points_rear:
      upper_inner_m: [0.0, 0.25, 0.33217745]  # [2] identified 0.33218 m in [0.3, 0.37] (undetermined, 1-sigma 0.0202 = 1.00 x prior; good fits 0.3322..0.3322)
      unit_arm_m: [0.0, 0.417, 0.1851]  # [1] identified 0.417 m in [0.34, 0.5] (determined, 1-sigma 0.0183 = 0.40 x prior; good fits 0.409..0.417)
      mr_arm_m: [0.0, 0.278, 0.1966]  # [1] identified 0.278 m in [0.24, 0.32] (weak, 1-sigma 0.0175 = 0.76 x prior; good fits 0.278..0.278)
